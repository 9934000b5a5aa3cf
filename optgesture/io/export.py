"""Export a trajectory to other formats: ROS messages, CSV, BML.

``export(doc, fmt, path)`` writes a trajectory document (what
:func:`~optgesture.io.trajectory.read_trajectory` returns) as:

- ``"ros"``: a ``trajectory_msgs/JointTrajectory`` YAML file at ``path`` and a
  ``control_msgs/FollowJointTrajectory`` goal YAML file ``<stem>_goal.yaml`` next to it, in
  ROS 2 or ROS 1 conventions (:mod:`optgesture.io.ros`; ``docs/ros2.md`` shows how to send
  it, :mod:`optgesture.io.ros_player` sends it);
- ``"csv"``: a ``#`` comment block (robot, rate, units, joints, source), then
  ``t [s],<joints> [rad],<joints>_vel [rad/s],<joints>_acc [rad/s^2]``, one row per sample
  (:mod:`optgesture.io.csv_table`);
- ``"bml"``: a BML 1.0 block with one gesture, its sync points and, with speech, the
  utterance (:mod:`optgesture.io.bml`).

:func:`export_per_controller` writes one ``"ros"`` or ``"csv"`` file per arm controller
(:mod:`optgesture.io.controllers`). Every file is written atomically (temporary file, then
rename). The readers :func:`read_ros`, :func:`read_csv` and :func:`read_bml` read them back.

Positions of continuous joints are written as stored: unwrapped angles that may exceed pi.

A verified trajectory is re-checked before anything is written (:mod:`optgesture.io.integrity`):
its content hash, its URDF (found from the file's portable reference, compared with its
sha256), and its positions and velocities against that URDF's joint limits. A file that fails
is refused, nothing written.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from optgesture.errors import IntegrityError, UnknownNameError, VerificationError
from optgesture.io.bml import sync_points, write_bml
from optgesture.io.bml_read import read_bml
from optgesture.io.controllers import controller as find_controller
from optgesture.io.controllers import controllers
from optgesture.io.csv_table import read_csv, write_csv
from optgesture.io.integrity import recheck
from optgesture.io.ros import ROS_VERSIONS, goal_path, write_ros
from optgesture.io.ros_read import read_ros
from optgesture.io.samples import Samples, from_document, resample

logger = logging.getLogger(__name__)

EXPORT_FORMATS = ("ros", "csv", "bml")
OVERRIDES = {
    "allow_unverified": "exports it for inspection, never for a robot",
    "allow_urdf_mismatch": "exports it all the same, its limits re-checked on the installed URDF",
}
"""What each option that lets a refused trajectory through does (for messages)."""

__all__ = [
    "EXPORT_FORMATS",
    "ROS_VERSIONS",
    "controller_path",
    "export",
    "export_per_controller",
    "goal_path",
    "read_bml",
    "read_csv",
    "read_ros",
    "sync_points",
]


def export(  # 10 parameters: the CLI's export options by keyword; 70 lines, 46 its docstring
    doc: Mapping[str, Any],
    fmt: str,
    path: str | Path,
    *,
    rate: float | None = None,
    joints: Sequence[str] | None = None,
    trajectory: str | Path | None = None,
    allow_unverified: bool = False,
    allow_urdf_mismatch: bool = False,
    ros: int = 2,
    controller: str | None = None,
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
            (``optgesture:trajectory``); ``"csv"``: the source named in the header; None
            leaves the reference out. Ignored by ``"ros"``.
        allow_unverified: export a trajectory that failed its verification, or that no
            longer matches it (to inspect it; never to run it on a robot); by default it is
            refused.
        allow_urdf_mismatch: export a verified trajectory although the URDF installed here
            differs from the one it was made with (its sha256); the joint limits are still
            re-checked, against the installed URDF.
        ros: ``"ros"``: the ROS version whose message conventions to follow (1: durations
            ``secs``/``nsecs`` and a header ``seq``; 2: ``sec``/``nanosec``).
        controller: ``"ros"`` and ``"csv"``: write only this arm controller's joints
            (:func:`~optgesture.io.controllers.controllers`); the goal names its action.
            Not with ``joints``.

    Returns:
        ``path``.

    Raises:
        UnknownNameError: ``fmt`` is not an export format, a joint in ``joints`` is not a
            joint of the trajectory, or ``controller`` is not one of its controllers.
        TrajectoryFormatError: ``doc`` is not a valid trajectory document.
        ValueError: ``rate`` is not a finite positive number, ``ros`` is not 1 or 2, or
            both ``joints`` and ``controller`` are given.
        VerificationError: the trajectory failed its verification (``verified`` is not true)
            and ``allow_unverified`` is False; nothing is written. Its ``report`` lists
            the failed checks' names.
        IntegrityError: (a VerificationError) a verified trajectory failed a re-check: its
            content hash, its URDF (missing or different), or the URDF's joint position or
            velocity limits; nothing is written. ``report`` names the failed re-checks,
            ``override`` the option that lets it through.

    """
    _refuse_unverified(doc, fmt, allow_unverified)
    path = Path(path)
    _check_exportable(doc, fmt, ros, allow_unverified, allow_urdf_mismatch)
    if fmt == "bml":
        if rate is not None or joints is not None or controller is not None:
            logger.debug("bml export: rate, joints and controller do not apply")
        return write_bml(doc, path, trajectory=trajectory)
    samples, action = _samples(doc, rate, joints, controller)
    if fmt == "ros":
        return write_ros(samples, path, ros=ros, action=action)
    return _write_csv(doc, samples, path, rate, trajectory)


def _write_csv(
    doc: Mapping[str, Any],
    samples: Samples,
    path: Path,
    rate: float | None,
    trajectory: str | Path | None,
) -> Path:
    """Write the CSV table, its header naming the robot, the rate and the source."""
    robot = doc.get("robot") or {}
    timing = doc.get("timing") or {}
    return write_csv(
        samples,
        path,
        robot=robot.get("name") if isinstance(robot, Mapping) else None,
        rate=rate
        if rate is not None
        else (timing.get("rate") if isinstance(timing, Mapping) else None),
        source=trajectory,
    )


def _samples(
    doc: Mapping[str, Any],
    rate: float | None,
    joints: Sequence[str] | None,
    controller: str | None,
) -> tuple[Samples, str | None]:
    """The samples to write (those joints, or that controller's, at that rate) and the action.

    Raises:
        ValueError: both ``joints`` and ``controller`` are given.

    """
    action = None
    if controller is not None:
        if joints is not None:
            raise ValueError("give joints or controller, not both")
        found = find_controller(doc, controller)
        joints, action = list(found.joints), found.action
    samples = from_document(doc, joints)
    if rate is not None:
        samples = resample(samples, rate)
    return samples, action


def _refuse_unverified(doc: Mapping[str, Any], fmt: str, allow_unverified: bool) -> None:
    """Refuse an unknown format, and a trajectory that failed its verification unless allowed.

    Raises:
        UnknownNameError: ``fmt`` is not one of :data:`EXPORT_FORMATS`.
        VerificationError: ``verified`` is not true and ``allow_unverified`` is False.

    """
    if fmt not in EXPORT_FORMATS:
        raise UnknownNameError("export format", fmt, "valid formats are", EXPORT_FORMATS, verb="")
    if isinstance(doc, Mapping) and doc.get("verified") is not True and not allow_unverified:
        checks = (doc.get("verification") or {}).get("checks") or []
        failed = [c.get("name", "?") for c in checks if not c.get("passed", False)]
        why = f" (failed: {', '.join(failed)})" if failed else ""
        raise VerificationError(
            f"the trajectory did not pass its verification{why}: not exported "
            f"(allow_unverified=True {OVERRIDES['allow_unverified']})",
            failed,
        )


def _check_exportable(
    doc: Mapping[str, Any],
    fmt: str,
    ros: int,
    allow_unverified: bool,
    allow_urdf_mismatch: bool,
) -> None:
    """Refuse what :func:`export` cannot write, before anything is written.

    That is a bad ``ros``, a malformed document, or a verified trajectory that fails its
    re-check (unless ``allow_unverified``).
    """
    if ros not in ROS_VERSIONS:
        raise ValueError(f"ros must be 1 or 2, got {ros!r}")
    from_document(doc)  # a document that is not one is refused for that first
    if fmt == "bml":
        sync_points(doc)  # as is one BML cannot place
    if not allow_unverified:
        _recheck(doc, allow_urdf_mismatch)


def controller_path(path: str | Path, controller: str) -> Path:
    """The file of one controller's export: ``<stem>_<controller><suffix>`` next to ``path``."""
    path = Path(path)
    return path.with_name(f"{path.stem}_{controller}{path.suffix}")


def export_per_controller(
    doc: Mapping[str, Any], fmt: str, path: str | Path, **options: Any
) -> list[Path]:
    """Export one file per arm controller (:func:`controller_path` of ``path`` each).

    A robot with one joint trajectory controller per arm (PR2: ``l_arm_controller`` and
    ``r_arm_controller``; Baxter: ``left`` and ``right``) takes one goal per controller, for
    its joints only. If a write fails, the files already written are removed again.

    Args:
        doc: the trajectory document.
        fmt: ``"ros"`` or ``"csv"``.
        path: the base name; ``out/gesture.yaml`` gives ``out/gesture_r_arm_controller.yaml``.
        **options: :func:`export`'s options except ``joints`` and ``controller``.

    Returns:
        The files written (for ``"ros"``, the JointTrajectory files; the goals are their
        :func:`goal_path`), in the order of the document's end-effectors.

    Raises:
        UnknownNameError: ``fmt`` is not ``"ros"`` or ``"csv"``.
        Everything :func:`export` raises.

    """
    if fmt not in ("ros", "csv"):
        raise UnknownNameError(
            "per-controller format", fmt, "valid formats are", ("ros", "csv"), verb=""
        )
    written: list[Path] = []
    try:
        for c in controllers(doc):
            written.append(
                export(doc, fmt, controller_path(path, c.name), controller=c.name, **options)
            )
    except BaseException:
        for p in written:
            for f in (p, goal_path(p)) if fmt == "ros" else (p,):
                with contextlib.suppress(FileNotFoundError):
                    f.unlink()
        raise
    return written


def _recheck(doc: Mapping[str, Any], allow_urdf_mismatch: bool) -> None:
    """Raise :class:`IntegrityError` when a verified document fails a re-check."""
    failed = recheck(doc, allow_urdf_mismatch=allow_urdf_mismatch)
    if not failed:
        return
    names = [f.check for f in failed]
    reason = (
        f"the verified trajectory failed export's re-checks (failed: {', '.join(names)}): "
        + "; ".join(f.detail for f in failed)
    )
    strict = any(f.override == "allow_unverified" for f in failed)
    override = "allow_unverified" if strict else "allow_urdf_mismatch"
    raise IntegrityError(
        f"{reason}: not exported ({override}=True {OVERRIDES[override]})", names, reason, override
    )
