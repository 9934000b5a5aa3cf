"""CSV export: a ``#`` comment block, a header line with units, one row per sample.

Layout, for nv joints ``j1 .. jn``: :data:`COMMENT_LINES` comment lines, a header line, then one
line per sample, ``,``-separated, newline-terminated (the file ends with a newline), 1 + 3 nv
columns::

    # optgesture trajectory export (CSV)
    # robot: pr2
    # rate: 20 [Hz]
    # joints: j1, ..., jn
    # continuous: j2 (unwrapped: may exceed pi)
    # units: t [s]; positions [rad]; velocities (_vel) [rad/s]; accelerations (_acc) [rad/s^2]
    # source: /path/to/trajectory.json
    t [s],j1 [rad],...,jn [rad],j1_vel [rad/s],...,jn_vel [rad/s],j1_acc [rad/s^2],...

``t`` [s], then the positions [rad] (continuous joints unwrapped: they may exceed pi), the
velocities [rad/s] and the accelerations [rad/s^2], each block in the trajectory's joint
order. ``rate`` is the sampling rate (the last interval may be shorter, to end on the last
sample); ``none`` in a field means unknown. Numbers are Python's shortest round-trip ``repr``
(``0.1``, ``1e-05``), so reading them back gives the same floats.

The block has a fixed number of lines, so
``numpy.loadtxt(path, delimiter=",", skiprows=8)`` (:data:`HEADER_LINES`) reads the numbers, and
``pandas.read_csv(path, comment="#")`` reads the table with its column names (pandas skips
``#`` lines; the column names hold no ``#``).
"""

from __future__ import annotations

import csv
import io
import logging
import math
from pathlib import Path
from typing import Any

import numpy as np

from optgesture.atomic import write_atomic
from optgesture.errors import TrajectoryFormatError
from optgesture.io.files import read_text
from optgesture.io.samples import Samples

logger = logging.getLogger(__name__)

SUFFIXES = (("", "[rad]"), ("_vel", "[rad/s]"), ("_acc", "[rad/s^2]"))
TIME_COLUMN = "t [s]"
COMMENT_LINES = 7
HEADER_LINES = COMMENT_LINES + 1  # with the column names
UNITS = "t [s]; positions [rad]; velocities (_vel) [rad/s]; accelerations (_acc) [rad/s^2]"


def header(joint_names: list[str]) -> list[str]:
    """The column names for some joints: ``t [s]``, positions, ``_vel``, ``_acc``, with units."""
    return [TIME_COLUMN] + [f"{n}{s} {u}" for s, u in SUFFIXES for n in joint_names]


def _one_line(value: Any) -> str:
    text = "none" if value is None else str(value)
    return " ".join(text.split())  # no newline can end the comment early


def comments(
    samples: Samples, robot: str | None, rate: float | None, source: str | Path | None
) -> list[str]:
    """The :data:`COMMENT_LINES` comment lines (without ``#``) for some samples."""
    continuous = [n for n, c in zip(samples.joint_names, samples.continuous, strict=True) if c]
    return [
        "optgesture trajectory export (CSV)",
        f"robot: {_one_line(robot)}",
        f"rate: {'none' if rate is None else f'{float(rate):g}'} [Hz]",
        f"joints: {', '.join(samples.joint_names)}",
        "continuous: "
        + (f"{', '.join(continuous)} (unwrapped: may exceed pi)" if continuous else "none"),
        f"units: {UNITS}",
        f"source: {_one_line(source)}",
    ]


def write_csv(
    samples: Samples,
    path: str | Path,
    *,
    robot: str | None = None,
    rate: float | None = None,
    source: str | Path | None = None,
) -> Path:
    """Write the samples as CSV, atomically.

    Args:
        samples: the samples to write.
        path: the CSV file.
        robot: the robot's name, for the header; None writes ``none``.
        rate: the sampling rate [Hz], for the header; None writes ``none``.
        source: the trajectory file, for the header; None writes ``none``.

    Returns:
        ``path``.

    """
    buf = io.StringIO()
    lines = comments(samples, robot, rate, source)
    buf.writelines(f"# {line}\n" for line in lines)
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header(samples.joint_names))
    table = np.column_stack(
        [samples.times, samples.positions, samples.velocities, samples.accelerations]
    )
    writer.writerows(table.tolist())  # Python floats: str() is the round-trip repr
    out = write_atomic(path, buf.getvalue())
    logger.info("wrote %s (%d rows)", out, len(samples.times))
    return out


def _names_of(columns: list[str]) -> list[str]:
    if len(columns) < 4 or columns[0] != TIME_COLUMN or (len(columns) - 1) % 3:
        raise ValueError(
            f"header must be '{TIME_COLUMN}', then the joint positions, _vel and _acc columns "
            f"(1 + 3 nv columns), got {len(columns)} columns: {','.join(columns)[:60]!r}"
        )
    names = [c.removesuffix(" [rad]") for c in columns[1 : 1 + (len(columns) - 1) // 3]]
    if columns != header(names):
        raise ValueError(
            "header columns are not 't [s]',<joint> [rad],<joint>_vel [rad/s],<joint>_acc [rad/s^2]"
        )
    if len(set(names)) != len(names):
        raise ValueError("header has duplicate joint names")
    return names


def read_csv(path: str | Path) -> dict[str, Any]:
    """Read a CSV file written by export.

    Args:
        path: the CSV file.

    Returns:
        ``joint_names``, ``times`` (T,) [s] and ``positions``, ``velocities``,
        ``accelerations`` (T, nv) as numpy arrays, and ``meta``: the comment block's
        ``key: value`` fields (``robot``, ``rate``, ``joints``, ``continuous``, ``units``,
        ``source``) as strings.

    Raises:
        TrajectoryFormatError: unreadable, no final newline (truncated), a bad header, a row
            of the wrong length or with a non-finite or non-numeric value, or times not
            strictly increasing; the message is one line naming the file (and the line).

    """
    src = str(path)
    text = read_text(path)
    if not text.endswith("\n"):
        raise TrajectoryFormatError(
            f"{src}: truncated: {'empty file' if not text else 'no newline at the end'}"
        )
    lines = text.splitlines(keepends=True)
    n_comments = next((i for i, line in enumerate(lines) if not line.startswith("#")), len(lines))
    meta = {}
    for line in lines[1:n_comments]:
        key, sep, value = line[1:].strip().partition(": ")
        if sep:
            meta[key] = value
    try:
        rows = list(csv.reader(io.StringIO("".join(lines[n_comments:]))))
    except csv.Error as exc:
        raise TrajectoryFormatError(f"{src}: not valid CSV ({exc})") from None
    if not rows:
        raise TrajectoryFormatError(f"{src}: no header line after the comments")
    first = n_comments + 1  # the header's line number
    try:
        names = _names_of(rows[0])
    except ValueError as exc:
        raise TrajectoryFormatError(f"{src}: line {first}: {exc}") from None
    if len(rows) < 2:
        raise TrajectoryFormatError(f"{src}: no samples after the header")
    table = _table(rows, first, src)
    times = table[:, 0]
    if np.any(np.diff(times) <= 0):
        line = int(np.argmax(np.diff(times) <= 0)) + first + 2
        raise TrajectoryFormatError(f"{src}: line {line}: time does not increase")
    nv = len(names)
    return {
        "joint_names": names,
        "times": times.copy(),
        "positions": table[:, 1 : 1 + nv].copy(),
        "velocities": table[:, 1 + nv : 1 + 2 * nv].copy(),
        "accelerations": table[:, 1 + 2 * nv :].copy(),
        "meta": meta,
    }


def _table(rows: list[list[str]], first: int, src: str) -> np.ndarray:
    """(T, 1 + 3 nv) the rows after the header as numbers, each checked (``first``: its line).

    Raises:
        TrajectoryFormatError: a row of the wrong length, a value not a number or not finite.

    """
    table = np.empty((len(rows) - 1, len(rows[0])))
    for i, row in enumerate(rows[1:]):
        line = i + first + 1
        if len(row) != len(rows[0]):
            raise TrajectoryFormatError(
                f"{src}: line {line}: {len(row)} columns, expected {len(rows[0])} (truncated?)"
            )
        try:
            table[i] = [float(x) for x in row]
        except ValueError:
            raise TrajectoryFormatError(f"{src}: line {line}: a value is not a number") from None
        if not all(math.isfinite(x) for x in table[i]):
            raise TrajectoryFormatError(f"{src}: line {line}: non-finite value")
    return table
