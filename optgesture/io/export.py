"""Export a trajectory to other formats: ROS 2 messages, CSV, BML.

``export(doc, fmt, path)`` writes a trajectory document (what
:func:`~optgesture.io.trajectory.read_trajectory` returns) as:

- ``"ros"``: a ``trajectory_msgs/msg/JointTrajectory`` YAML file at ``path`` and a
  ``control_msgs/action/FollowJointTrajectory`` goal YAML file ``<stem>_goal.yaml`` next to it
  (:mod:`optgesture.io.ros`; ``docs/ros2.md`` shows how to send it);
- ``"csv"``: ``time,<joints>,<joints>_vel,<joints>_acc``, one row per sample
  (:mod:`optgesture.io.csv_table`);
- ``"bml"``: a BML 1.0 block with one gesture and its sync points (:mod:`optgesture.io.bml`).

Every file is written atomically (temporary file, then rename). The readers
:func:`read_ros`, :func:`read_csv` and :func:`read_bml` read the files back.

Positions of continuous joints are written as stored: unwrapped angles that may exceed pi.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from optgesture.errors import UnknownNameError, VerificationError
from optgesture.io.bml import read_bml, sync_points, write_bml
from optgesture.io.csv_table import read_csv, write_csv
from optgesture.io.ros import goal_path, read_ros, write_ros
from optgesture.io.samples import from_document, resample

logger = logging.getLogger(__name__)

EXPORT_FORMATS = ("ros", "csv", "bml")

__all__ = [
    "EXPORT_FORMATS",
    "export",
    "goal_path",
    "read_bml",
    "read_csv",
    "read_ros",
    "sync_points",
]


def export(
    doc: Mapping[str, Any],
    fmt: str,
    path: str | Path,
    *,
    rate: float | None = None,
    joints: Sequence[str] | None = None,
    trajectory: str | Path | None = None,
    allow_unverified: bool = False,
) -> Path:
    """Write a trajectory document in another format, atomically.

    Args:
        doc: the trajectory document (:func:`~optgesture.io.trajectory.read_trajectory`).
        fmt: one of :data:`EXPORT_FORMATS`.
        path: the file to write; its folder must exist. For ``"ros"`` the goal goes to
            :func:`goal_path` of it (``<stem>_goal.yaml``).
        rate: ``"ros"`` and ``"csv"``: resample at this rate [Hz] (cubic Hermite
            interpolation of the positions and velocities; the first and last samples kept
            exactly); None keeps every sample. Ignored by ``"bml"``.
        joints: ``"ros"`` and ``"csv"``: write only these joints, in this order (e.g. one
            arm, for a robot with one controller per arm); None writes all. Ignored by
            ``"bml"``.
        trajectory: ``"bml"``: the trajectory file the gesture refers to
            (``optgesture:trajectory``); None leaves the reference out. Ignored otherwise.
        allow_unverified: export a trajectory that failed its verification (to inspect it;
            never to run it on a robot); by default it is refused.

    Returns:
        ``path``.

    Raises:
        UnknownNameError: ``fmt`` is not an export format, or a joint in ``joints`` is not a
            joint of the trajectory.
        TrajectoryFormatError: ``doc`` is not a valid trajectory document.
        ValueError: ``rate`` is not a finite positive number.
        VerificationError: the trajectory failed its verification (``verified`` is not true)
            and ``allow_unverified`` is False; nothing is written. Its ``report`` lists
            the failed checks' names.

    """
    if fmt not in EXPORT_FORMATS:
        raise UnknownNameError("export format", fmt, "valid formats are", EXPORT_FORMATS, verb="")
    if isinstance(doc, Mapping) and doc.get("verified") is not True and not allow_unverified:
        checks = (doc.get("verification") or {}).get("checks") or []
        failed = [c.get("name", "?") for c in checks if not c.get("passed", False)]
        why = f" (failed: {', '.join(failed)})" if failed else ""
        raise VerificationError(
            f"the trajectory did not pass its verification{why}: not exported "
            "(allow_unverified=True exports it for inspection, never for a robot)",
            failed,
        )
    path = Path(path)
    if fmt == "bml":
        if rate is not None or joints is not None:
            logger.debug("bml export: rate and joints do not apply")
        return write_bml(doc, path, trajectory=trajectory)
    samples = from_document(doc, joints)
    if rate is not None:
        samples = resample(samples, rate)
    if fmt == "ros":
        return write_ros(samples, path)
    return write_csv(samples, path)
