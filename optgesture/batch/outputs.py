"""A batch problem's output files: written atomically, their row last, undone if a write fails.

The layout and what counts as finished are described in :mod:`optgesture.batch.runner`.
"""

from __future__ import annotations

import contextlib
import json
import os
from pathlib import Path

from optgesture.atomic import write_atomic
from optgesture.batch.warm import KNOTS_FILE
from optgesture.batch.worker import UNVERIFIED_FILE, VERIFIED_FILE, Outcome

ROW_FILE = "row.json"
WRITE_FAILED = "write_failed"


def remove_partial(folder: Path) -> int:
    """Delete the temporary files a killed run left (``.<name>.<random>.tmp``); their count."""
    n = 0
    for tmp in [*folder.glob(".*.tmp"), *folder.glob("*/.*.tmp")]:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
            n += 1
    return n


def write_outcome(folder: Path, outcome: Outcome) -> None:
    """Write a job's files, then its row with their sizes (atomically, in that order).

    Raises:
        OSError: a file cannot be written (a full disk); the files written for this outcome
            and the problem's ``row.json`` are removed: it is not finished.

    """
    target = folder / outcome.row["name"]
    sizes: dict[str, int] = {}
    try:
        target.mkdir(parents=True, exist_ok=True)
        for name, text in outcome.files.items():
            sizes[name] = write_atomic(target / name, text).stat().st_size
        for stale in (VERIFIED_FILE, UNVERIFIED_FILE, KNOTS_FILE):  # an earlier run's
            if stale not in outcome.files:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(target / stale)
        row = {**outcome.row, "files": sizes}
        write_atomic(target / ROW_FILE, json.dumps(row, indent=1, default=str) + "\n")
    except OSError:
        for name in [*sizes, ROW_FILE]:
            with contextlib.suppress(OSError):
                os.unlink(target / name)
        raise


def reason(exc: OSError) -> str:
    """The OS error's reason, lower-cased, for the middle of a sentence."""
    text = exc.strerror or str(exc)
    return text[:1].lower() + text[1:]


def write_failed(outcome: Outcome, exc: OSError) -> Outcome:
    """The outcome of a problem whose files could not be written (its status ``write_failed``)."""
    row = {k: v for k, v in outcome.row.items() if k != "trajectory"}
    was = row.get("status")
    row.update(
        status=WRITE_FAILED, message=f"{was}, but its files cannot be written: {reason(exc)}"
    )
    return Outcome(row)
