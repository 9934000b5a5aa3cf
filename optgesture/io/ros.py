"""ROS export: a ``trajectory_msgs/JointTrajectory`` and a FollowJointTrajectory goal.

``export(doc, "ros", "out/gesture.yaml")`` writes two YAML files, each one YAML document in the
shape ``ros2 topic pub`` / ``ros2 action send_goal`` (ROS 2) and ``rostopic pub`` (ROS 1) parse
(the message fields at top level):

- ``out/gesture.yaml``: the ``trajectory_msgs/JointTrajectory``: ``header`` (``stamp``
  zero, meaning "start on receipt"; ``frame_id`` the robot's base frame; ROS 1 also ``seq``),
  ``joint_names``, ``points``, each with ``positions`` [rad], ``velocities`` [rad/s],
  ``accelerations`` [rad/s^2], ``effort: []`` and ``time_from_start``;
- ``out/gesture_goal.yaml`` (:func:`goal_path`): the ``control_msgs/FollowJointTrajectory``
  goal: ``trajectory`` (the same JointTrajectory), ``path_tolerance: []``,
  ``goal_tolerance: []`` (the controller's defaults) and ``goal_time_tolerance`` 0.2 s.

Durations are ``{sec, nanosec}`` (ROS 2 ``builtin_interfaces/Duration``) or, with ``ros=1``,
``{secs, nsecs}`` (ROS 1 ``duration``). The first line of each file is a YAML comment naming
the message, the ROS version and, for a goal, the action it is meant for
(``# control_msgs/FollowJointTrajectory goal, ROS 2, action /r_arm_controller/...``);
:mod:`optgesture.io.ros_player` sends the goal there.

The goal is a separate file, not a second YAML document, because the ROS 2 CLI reads one
document. Fields added in later control_msgs releases (``multi_dof_trajectory``,
``component_*_tolerance``) are left out, so older releases accept the goal too.

Positions of continuous joints are the unwrapped angles stored in the trajectory: they may
exceed pi. Floats are written to full precision; each file ends with the YAML end-of-document
marker ``...``, which :func:`~optgesture.io.ros_read.read_ros` requires, so a truncated file
is detected.
"""

from __future__ import annotations

import contextlib
import logging
import math
import re
from pathlib import Path
from typing import Any

import yaml

from optgesture.atomic import write_atomic
from optgesture.io.samples import Samples

logger = logging.getLogger(__name__)

GOAL_TIME_TOLERANCE = 0.2  # [s]
ROS_VERSIONS = (1, 2)
DURATION_KEYS = {1: ("secs", "nsecs"), 2: ("sec", "nanosec")}
ARG_MAX_STRLEN = 131072  # [bytes] Linux limit on one command-line argument (MAX_ARG_STRLEN)
NS_PER_S = 1_000_000_000
ACTION_COMMENT = re.compile(r"# [^\n]*, action (\S+)\n")


# LibYAML when PyYAML was built with it: several times faster on a 200 Hz trajectory.
_SafeDumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class _Dumper(_SafeDumper):  # type: ignore[misc, valid-type]
    """The safe dumper, without anchors and aliases (every list written out in full)."""

    def ignore_aliases(self, data: Any) -> bool:
        return True


def _dump(message: dict[str, Any]) -> str:
    return yaml.dump(
        message,
        Dumper=_Dumper,
        sort_keys=False,
        default_flow_style=None,  # lists of numbers in flow style: [0.1, 0.2]
        width=1 << 16,  # one line per list
        explicit_end=True,
    )


def _check_ros(ros: int) -> None:
    if ros not in ROS_VERSIONS:
        raise ValueError(f"ros must be 1 or 2, got {ros!r}")


def duration(t: float, ros: int = 2) -> dict[str, int]:
    """A ROS duration of t seconds, to the nearest nanosecond.

    ``sec = floor(t)``, ``nanosec = round((t - sec) * 1e9)``, carried into ``sec`` when it
    rounds to 1e9 (so ``0 <= nanosec < 1e9``).

    Args:
        t: the duration [s], finite.
        ros: 2 for a ``builtin_interfaces/Duration`` (``sec``, ``nanosec``), 1 for a ROS 1
            ``duration`` (``secs``, ``nsecs``).

    Returns:
        ``{"sec": int, "nanosec": int}`` (ROS 1: ``{"secs": int, "nsecs": int}``).

    """
    _check_ros(ros)
    sec = math.floor(t)
    nanosec = round((t - sec) * 1e9)
    if nanosec >= NS_PER_S:
        sec, nanosec = sec + 1, nanosec - NS_PER_S
    k_sec, k_ns = DURATION_KEYS[ros]
    return {k_sec: int(sec), k_ns: int(nanosec)}


def seconds(d: dict[str, int]) -> float:
    """The seconds [s] of a ROS 2 or ROS 1 duration (to 1e-9 s)."""
    if "secs" in d:
        return d["secs"] + d["nsecs"] * 1e-9
    return d["sec"] + d["nanosec"] * 1e-9


def joint_trajectory(samples: Samples, ros: int = 2) -> dict[str, Any]:
    """The ``trajectory_msgs/JointTrajectory`` of some samples, as plain data (ROS 2 or 1)."""
    _check_ros(ros)
    points = [
        {
            "positions": q,
            "velocities": v,
            "accelerations": a,
            "effort": [],
            "time_from_start": duration(t, ros),
        }
        for t, q, v, a in zip(
            samples.times.tolist(),
            samples.positions.tolist(),
            samples.velocities.tolist(),
            samples.accelerations.tolist(),
            strict=True,
        )
    ]
    header: dict[str, Any] = {"seq": 0} if ros == 1 else {}
    header.update(stamp=duration(0.0, ros), frame_id=samples.base_frame)
    return {"header": header, "joint_names": list(samples.joint_names), "points": points}


def follow_joint_trajectory_goal(trajectory: dict[str, Any], ros: int = 2) -> dict[str, Any]:
    """The ``control_msgs/FollowJointTrajectory`` goal executing a JointTrajectory."""
    return {
        "trajectory": trajectory,
        "path_tolerance": [],
        "goal_tolerance": [],
        "goal_time_tolerance": duration(GOAL_TIME_TOLERANCE, ros),
    }


def goal_path(path: str | Path) -> Path:
    """Where :func:`write_ros` puts the goal of ``path``: ``<stem>_goal.yaml`` next to it."""
    path = Path(path)
    return path.with_name(f"{path.stem}_goal.yaml")


def _comment(what: str, ros: int, action: str | None) -> str:
    return f"# {what}, ROS {ros}" + (f", action {action}" if action else "") + "\n"


def write_ros(
    samples: Samples, path: str | Path, *, ros: int = 2, action: str | None = None
) -> Path:
    """Write the JointTrajectory file and, next to it, its FollowJointTrajectory goal.

    Both files are written atomically, the goal first; if the JointTrajectory write fails, the
    new goal is removed again, so a failed export leaves no new file behind.

    Args:
        samples: the samples to write.
        path: the JointTrajectory file; the goal goes to :func:`goal_path` of it.
        ros: the ROS version whose message conventions to follow (1 or 2).
        action: the FollowJointTrajectory action the goal is for (named in the goal file's
            first-line comment); None names none.

    Returns:
        ``path``.

    Raises:
        ValueError: ``ros`` is not 1 or 2.

    """
    path = Path(path)
    trajectory = joint_trajectory(samples, ros)
    goal_text = _comment("control_msgs/FollowJointTrajectory goal", ros, action) + _dump(
        follow_joint_trajectory_goal(trajectory, ros)
    )
    size = len(goal_text.encode("utf-8"))
    if size > ARG_MAX_STRLEN:
        logger.warning(
            "the goal file is %.0f KiB, more than one command-line argument can hold (%d KiB): "
            "send it with python -m optgesture.io.ros_player (no such limit), or export it per "
            "arm (--per-arm) or at a lower --rate",
            size / 1024,
            ARG_MAX_STRLEN // 1024,
        )
    goal = write_atomic(goal_path(path), goal_text)
    try:
        write_atomic(
            path, _comment("trajectory_msgs/JointTrajectory", ros, None) + _dump(trajectory)
        )
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            goal.unlink()
        raise
    logger.info("wrote %s and %s (%d points)", path, goal, len(samples.times))
    return path
