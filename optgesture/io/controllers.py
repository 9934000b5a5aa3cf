"""The robot's joint trajectory controllers of a trajectory document: one per arm.

Robots like the PR2 and Baxter run one controller per arm, each taking a FollowJointTrajectory
goal for its own joints only. A trajectory document lists, per end-effector, its arm's
``joints``, its ``controller`` and that controller's ``action`` (from the robot config's
``end_effectors[*].controller`` and ``.action``). A document written before those keys existed
takes them from its robot config (as :func:`~optgesture.io.provenance.resolve` finds it, else
the bundled config of ``robot.name``).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from optgesture.errors import OptGestureError, TrajectoryFormatError, UnknownNameError
from optgesture.io.provenance import resolve
from optgesture.io.samples import SOURCE
from optgesture.robot.config import find_robot_config, load_robot_config

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Controller:
    """One joint trajectory controller.

    Attributes:
        name: the controller's name (``r_arm_controller``); names the exported files.
        joints: the joints it moves, in the arm's order.
        action: its ``control_msgs/FollowJointTrajectory`` action
            (``/r_arm_controller/follow_joint_trajectory``).

    """

    name: str
    joints: tuple[str, ...]
    action: str


def default_action(controller: str) -> str:
    """The usual action of a controller: ``/<controller>/follow_joint_trajectory``."""
    return f"/{controller}/follow_joint_trajectory"


def _from_config(doc: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The end-effectors of the document's robot config, as document entries."""
    robot = doc.get("robot") if isinstance(doc.get("robot"), Mapping) else {}
    where = resolve(dict(doc)).config or robot.get("name")
    if not where:
        raise TrajectoryFormatError(
            f"{SOURCE}: end_effectors[*].joints is missing and robot.name is not given"
        )
    try:
        cfg = load_robot_config(find_robot_config(str(where)))
    except OptGestureError as exc:
        raise TrajectoryFormatError(
            f"{SOURCE}: end_effectors[*].joints is missing and the robot config cannot be "
            f"read ({exc})"
        ) from None
    logger.info("controllers taken from the robot config %s", where)
    return [
        {"name": e.name, "joints": list(e.joints), "controller": e.controller, "action": e.action}
        for e in cfg.end_effectors
    ]


def controllers(doc: Mapping[str, Any]) -> list[Controller]:
    """The controllers of a trajectory document, in the order of its end-effectors.

    Only the document's joints are kept (an arm whose joints are all absent is left out).

    Raises:
        TrajectoryFormatError: the end-effectors are malformed, or two share a controller
            name, or no controller moves any of the document's joints.

    """
    effectors = doc.get("end_effectors")
    if not isinstance(effectors, list) or not effectors:
        raise TrajectoryFormatError(f"{SOURCE}: no end_effectors to take the controllers from")
    if not all(isinstance(e, Mapping) and "joints" in e for e in effectors):
        effectors = _from_config(doc)
    names = list(doc.get("joint_names") or [])
    out: list[Controller] = []
    for i, ee in enumerate(effectors):
        joints = ee.get("joints")
        if not isinstance(joints, list) or not all(isinstance(j, str) for j in joints):
            raise TrajectoryFormatError(f"{SOURCE}: end_effectors[{i}].joints must be names")
        name = ee.get("controller") or ee.get("name")
        if not isinstance(name, str) or not name:
            raise TrajectoryFormatError(f"{SOURCE}: end_effectors[{i}] has no controller name")
        kept = tuple(j for j in joints if j in names)
        if kept:
            out.append(Controller(name, kept, ee.get("action") or default_action(name)))
    seen = [c.name for c in out]
    if len(set(seen)) != len(seen):
        raise TrajectoryFormatError(f"{SOURCE}: end_effectors share a controller name: {seen}")
    if not out:
        raise TrajectoryFormatError(f"{SOURCE}: no controller moves the trajectory's joints")
    return out


def controller(doc: Mapping[str, Any], name: str) -> Controller:
    """The controller called ``name``.

    Raises:
        UnknownNameError: no controller has that name (the valid names are listed).

    """
    found = controllers(doc)
    for c in found:
        if c.name == name:
            return c
    raise UnknownNameError("controller", name, "the trajectory's robot", [c.name for c in found])
