"""A solve's files in its output folder: one current trajectory, never a stale one beside it.

``optgesture solve -o DIR`` writes ``DIR/trajectory.json`` when the result verified and
``DIR/trajectory.unverified.json`` when it did not. A folder that holds an earlier result of
the other kind is settled after the new file is written, so that a crash at any moment
leaves at least one trajectory, and the name of the other kind never shows an old result:

- a new verified result removes an earlier ``trajectory.unverified.json`` (an inspection file
  of an older run);
- a new unverified result renames an earlier ``trajectory.json`` to
  ``trajectory.previous.json``: it is the last trajectory that passed its verification (it may
  be what the robot runs), so a failed re-run does not destroy it, but it no longer looks
  like the folder's current result.

The plots (``--plots``) and the playback page (``optgesture view``'s default
``gesture.html``) describe one result: an earlier run's are removed when a new trajectory is
written (``solve --plots`` then writes the new result's).
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Callable
from pathlib import Path

from optgesture.atomic import write_atomic

log = logging.getLogger(__name__)

VERIFIED_FILE = "trajectory.json"
UNVERIFIED_FILE = "trajectory.unverified.json"
PREVIOUS_FILE = "trajectory.previous.json"
#: files that describe one result (the plots, the playback page)
PER_RESULT = ("joints.png", "paths.png", "viewer.png", "speed.png", "gesture.html")


def trajectory_name(verified: bool) -> str:
    """The file name of a result's trajectory."""
    return VERIFIED_FILE if verified else UNVERIFIED_FILE


def write_result(
    text: Callable[[Path], str], verified: bool, folder: Path
) -> tuple[Path, list[str]]:
    """Write a result's trajectory into a folder and settle an earlier result's files.

    Args:
        text: the trajectory file's text, given the path it is written to
            (:func:`optgesture.pipeline.document.to_dict_text`).
        verified: whether the result passed its verification.
        folder: the output folder (it exists).

    Returns:
        The trajectory written, and what was done to an earlier trajectory (one line, or
        none): ``moved the earlier trajectory.json to trajectory.previous.json``.

    Raises:
        OSError: the trajectory cannot be written (the earlier files are untouched), or an
            earlier file cannot be moved or removed (the new trajectory is written).

    """
    target = folder / trajectory_name(verified)
    write_atomic(target, text(target))
    notes = []
    if verified:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(folder / UNVERIFIED_FILE)
            notes.append(f"removed the earlier {UNVERIFIED_FILE}")
    else:
        with contextlib.suppress(FileNotFoundError):
            os.replace(folder / VERIFIED_FILE, folder / PREVIOUS_FILE)
            notes.append(f"moved the earlier {VERIFIED_FILE} to {PREVIOUS_FILE}")
    for name in PER_RESULT:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(folder / name)
            log.info("%s: removed the earlier %s", folder, name)
    return target, notes
