"""The batch index: one CSV row of metrics per problem.

Columns: ``name``, ``status`` (verified, unverified, failed, invalid, error, write_failed),
``message``, then the solve's figures (robot, object, iterations, times [s] (the wall time,
then its share per stage: :mod:`optgesture.stopwatch`), durations [s], errors [mm], [deg],
legibility, dimensionless jerk, the stroke's motion (:mod:`optgesture.timing.motion`)...) in
a fixed order, then any other metric sorted by name. A problem that did not solve leaves its
metric cells empty. Floats are written with Python's shortest round-trip ``repr``;
``pandas.read_csv`` reads the file as is.

A text cell that a spreadsheet would read as a formula (it starts with ``=``, ``+``, ``-``,
``@``, a tab or a carriage return: a problem or robot named ``=HYPERLINK(...)``) is written
with a leading apostrophe, OWASP's rule against CSV injection; so is one that starts with an
apostrophe, so that :func:`read_index` gives every text back as it was. Numbers are written
as they are.
"""

from __future__ import annotations

import csv
import io
import numbers
from pathlib import Path
from typing import Any

from optgesture.atomic import write_atomic
from optgesture.stopwatch import STAGES

FIRST = (
    "name",
    "status",
    "message",
    "robot",
    "object",
    "object_size_m",
    "n_targets",
    "iterations",
    "solves",
    "solve_time_s",
    "build_time_s",
    "solver_reused",
    "wall_time_s",
    *(f"{stage}_time_s" for stage in STAGES),  # where the wall time went
    "duration_s",
    "minimal_duration_s",
    "requested_duration_s",
    "duration_feasible",
    "position_error_max_mm",
    "position_error_mean_mm",
    "orientation_error_max_deg",
    "orientation_error_mean_deg",
    "fidelity",
    "boundary_f",
    "boundary_precision",
    "boundary_recall",
    "stroke_length_ratio",
    "identified_as",
    "true_rank",
    "true_rank_primitives",
    "identification_margin",
    "dimensionless_jerk",
    "stroke_sparc",
    "stroke_speed_peaks",
    "power_law_exponent",
    "power_law_r",
    "stroke_velocity_ratio",
    "stroke_acceleration_ratio",
    "min_effector_distance_m",
    "peak_velocity_ratio",
    "peak_acceleration_ratio",
    "peak_effort_ratio",
    "degraded",
    "failed_checks",
)
LEFT_OUT = ("traceback", "files")  # kept in row.json only
LAST = ("trajectory", "source", "digest")
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
"""What a spreadsheet reads as the start of a formula (OWASP, CSV injection)."""


def columns(rows: list[dict[str, Any]]) -> list[str]:
    """The index's columns for these rows."""
    keys = {k for r in rows for k in r if k not in LEFT_OUT}
    rest = sorted(keys - set(FIRST) - set(LAST))
    return [*FIRST, *rest, *LAST]


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, numbers.Number):
        return str(v)  # a negative number is no formula
    text = str(v)
    return "'" + text if text.startswith((*FORMULA_STARTS, "'")) else text


def index_text(rows: list[dict[str, Any]]) -> str:
    """The CSV text of an index."""
    cols = columns(rows)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    # csv quotes a cell with a "\n" (the line terminator), not one with a lone "\r", which
    # a reader takes for the end of the row: a row with one is quoted whole
    quoted = csv.writer(buf, lineterminator="\n", quoting=csv.QUOTE_ALL)
    w.writerow(cols)
    for r in rows:
        cells = [_cell(r.get(c)) for c in cols]
        (quoted if any("\r" in c for c in cells) else w).writerow(cells)
    return buf.getvalue()


def write_index(path: Path, rows: list[dict[str, Any]]) -> Path:
    """Write the index atomically."""
    return write_atomic(path, index_text(rows))


def read_index(path: Path) -> list[dict[str, str]]:
    """Read an index back (cells as text, as they were before the formula guard)."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    return [{k: v[1:] if v.startswith("'") else v for k, v in r.items()} for r in rows]
