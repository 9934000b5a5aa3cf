"""Reading a ROS export back: a JointTrajectory file or a FollowJointTrajectory goal file.

The files are those :func:`optgesture.io.ros.write_ros` writes (their layout is described
there), in ROS 2's or ROS 1's duration convention; a file without the YAML end-of-document
marker is truncated.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from optgesture.errors import TrajectoryFormatError
from optgesture.io.files import read_text
from optgesture.io.ros import ACTION_COMMENT, DURATION_KEYS, NS_PER_S, duration, seconds

# LibYAML when PyYAML was built with it: several times faster on a 200 Hz trajectory.
_SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _numbers(value: Any, n: int, what: str) -> list[float]:
    if (
        not isinstance(value, list)
        or len(value) != n
        or not all(isinstance(x, int | float) and not isinstance(x, bool) for x in value)
    ):
        raise ValueError(f"{what} must be a list of {n} numbers")
    return value


def _duration_of(value: Any, what: str, ros: int) -> float:
    k_sec, k_ns = DURATION_KEYS[ros]
    if (
        not isinstance(value, dict)
        or set(value) != {k_sec, k_ns}
        or not all(isinstance(x, int) and not isinstance(x, bool) for x in value.values())
        or not 0 <= value[k_ns] < NS_PER_S
    ):
        raise ValueError(f"{what} must be {{{k_sec}: int, {k_ns}: 0..999999999}} (ROS {ros})")
    return seconds(value)


def _version_of(doc: Any) -> int:
    """The ROS version of a parsed file: 1 when its first point's duration has ``secs``."""
    with contextlib.suppress(AttributeError, IndexError, KeyError, TypeError):
        traj = doc["trajectory"] if "trajectory" in doc else doc
        return 1 if "secs" in traj["points"][0]["time_from_start"] else 2
    return 2


def _parse(doc: Any) -> dict[str, Any]:
    ros = _version_of(doc)
    out: dict[str, Any] = {"ros": ros}
    if isinstance(doc, dict) and "trajectory" in doc:  # a FollowJointTrajectory goal
        out["goal_time_tolerance"] = _duration_of(
            doc.get("goal_time_tolerance", duration(0.0, ros)), "goal_time_tolerance", ros
        )
        doc = doc["trajectory"]
    if not isinstance(doc, dict) or "points" not in doc or "joint_names" not in doc:
        raise ValueError("not a JointTrajectory (no joint_names and points)")
    names = doc["joint_names"]
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise ValueError("joint_names must be a non-empty list of names")
    points = doc["points"]
    if not isinstance(points, list) or not points:
        raise ValueError("points must be a non-empty list")
    header = doc.get("header", {})
    frame = header.get("frame_id", "") if isinstance(header, dict) else None
    if not isinstance(frame, str):
        raise ValueError("header.frame_id must be a string")
    nv, times = len(names), []
    arrays: dict[str, list[list[float]]] = {"positions": [], "velocities": [], "accelerations": []}
    for i, p in enumerate(points):
        if not isinstance(p, dict):
            raise ValueError(f"points[{i}] must be a mapping")
        for k, rows in arrays.items():
            rows.append(_numbers(p.get(k), nv, f"points[{i}].{k}"))
        times.append(_duration_of(p.get("time_from_start"), f"points[{i}].time_from_start", ros))
    t = np.array(times)
    if np.any(np.diff(t) <= 0):
        raise ValueError("time_from_start must increase strictly")
    out.update(joint_names=list(names), frame_id=frame, times=t)
    out.update({k: np.array(rows, dtype=float) for k, rows in arrays.items()})
    return out


def read_ros(path: str | Path) -> dict[str, Any]:
    """Read a JointTrajectory file or a FollowJointTrajectory goal file written by export.

    Args:
        path: the YAML file.

    Returns:
        ``joint_names``, ``frame_id``, ``times`` (T,) [s] and ``positions``, ``velocities``,
        ``accelerations`` (T, nv) as numpy arrays, ``ros`` (1 or 2: the file's duration
        convention), ``action`` (the action named in the first-line comment, or None); for a
        goal file also ``goal_time_tolerance`` [s].

    Raises:
        TrajectoryFormatError: unreadable, not YAML, truncated (no end-of-document marker), or
            not a JointTrajectory of consistent sizes; the message is one line naming the file.

    """
    src = str(path)
    text = read_text(path)
    if not text.rstrip().endswith("\n..."):  # checked first: a truncated file fails fast
        raise TrajectoryFormatError(
            f"{src}: truncated: no YAML end-of-document marker '...' at the end"
        )
    try:
        doc = yaml.load(text, Loader=_SafeLoader)  # a safe loader
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise TrajectoryFormatError(f"{src}: not valid YAML{where}") from None
    try:
        out = _parse(doc)
    except ValueError as exc:
        raise TrajectoryFormatError(f"{src}: {exc}") from None
    named = ACTION_COMMENT.match(text)
    out["action"] = named.group(1) if named else None
    return out
