"""Checking a robot config against its URDF, and proposing its gesture space.

What ``optgesture robot check`` reports: the config loads (frames and joints exist, each arm is
a chain; errors name the file and the key), the arm joints' limits (position limits present,
velocity limits that are not URDF placeholders, effort limits and what holding the rest
posture takes of them), the collision geometry (meshes found, or the
config's proxies), the excluded collision pairs with their reasons, each arm's sampled
workspace, and a proposed gesture space where both hands reach with a margin, against the
configured one. The rest posture, where every gesture starts and ends, must keep the collision
margin.

It lives above the robot and its collision model, as it checks both: ``robot/`` never imports
``collision/``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from optgesture.collision.check import check_trajectory
from optgesture.collision.model import verification_model
from optgesture.collision.occupancy import body_occupancy
from optgesture.robot.dynamics import gravity_on_motors, joint_torques
from optgesture.robot.model import Robot, load_robot
from optgesture.robot.workspace import (
    GestureSpace,
    propose_gesture_space,
    sample_workspace,
    traces,
    within_margin,
)

PLACEHOLDER_VELOCITY = 100.0  # [rad/s] a URDF velocity limit above this is a placeholder
PLACEHOLDER_EFFORT = 10000.0  # [Nm] a URDF effort limit above this is a placeholder


@dataclass
class RobotCheck:
    """The findings of a robot check.

    Attributes:
        robot: the loaded robot.
        problems: what must change before the robot gestures well (one line each).
        notes: what is worth knowing (one line each).
        geometry: ``collision`` / ``visual`` (URDF meshes) or ``proxies`` (capsules).
        excluded: excluded collision pairs ``(link, link, reason)``.
        active_pairs: the number of link pairs checked.
        workspace: per hand, the sampled tool positions' bounding box ``(min, max)`` [m].
        proposed: the largest gesture space both hands reach with the margin, or None.
        configured_reached: whether the configured gesture space passes the same test.

    """

    robot: Robot
    problems: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    geometry: str = ""
    excluded: list[tuple[str, str, str]] = field(default_factory=list)
    active_pairs: int = 0
    workspace: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    proposed: GestureSpace | None = None
    configured_reached: bool = False

    @property
    def passed(self) -> bool:
        """True when no problem was found."""
        return not self.problems


def _limits(robot: Robot, check: RobotCheck) -> None:
    cfg = robot.config
    full = robot.full_model
    for j, name in enumerate(robot.joint_names):
        if not robot.continuous[j] and not (
            np.isfinite(robot.lower[j]) and np.isfinite(robot.upper[j])
        ):
            check.problems.append(f"joint {name}: no position limits in the URDF")
        jid = full.getJointId(name)
        urdf_v = float(full.velocityLimit[full.joints[jid].idx_v])
        if name in cfg.limits.velocity:
            continue
        if not urdf_v > 0:
            check.problems.append(
                f"joint {name}: the URDF's velocity limit is {urdf_v:g}; set "
                f"limits.velocity.{name} [rad/s]"
            )
        elif urdf_v > PLACEHOLDER_VELOCITY:
            check.problems.append(
                f"joint {name}: the URDF's velocity limit {urdf_v:g} rad/s is a placeholder; "
                f"set limits.velocity.{name} [rad/s]"
            )
    if not cfg.limits.acceleration:
        check.notes.append(
            f"every acceleration limit is limits.default_acceleration = "
            f"{cfg.limits.default_acceleration:g} rad/s^2 (URDFs carry none)"
        )


def _efforts(robot: Robot, check: RobotCheck) -> None:
    """Effort limits missing or placeholders (notes), and the rest posture's torques.

    Holding the rest posture over the limits is a problem: every gesture starts and ends there.
    """
    names, limits = robot.joint_names, robot.effort_limits
    given = robot.config.dynamics.effort_limits
    none = [n for n, e in zip(names, limits, strict=True) if not np.isfinite(e)]
    big = [
        n
        for n, e in zip(names, limits, strict=True)
        if np.isfinite(e) and e > PLACEHOLDER_EFFORT and n not in given
    ]
    for joints, what in ((none, "no effort limit"), (big, "placeholder effort limits")):
        if joints:
            check.notes.append(
                f"{what} in the URDF for {', '.join(joints)}: their torques are not judged; "
                "set dynamics.effort_limits.<joint> [Nm]"
            )
    zero = np.zeros((1, robot.nv))
    ratio = np.abs(joint_torques(robot, robot.rest[None], zero, zero)[0]) / limits
    j = int(np.argmax(ratio))
    on = gravity_on_motors(robot)
    how = "gravity on the motors" if on.any() else "gravity counterbalanced"
    if ratio[j] > 1:
        check.problems.append(
            f"rest: holding the rest posture takes {100 * ratio[j]:.0f}% of {names[j]}'s "
            f"effort limit {limits[j]:g} ({how}; gestures start and end there); if springs "
            "carry the arms' weight, set dynamics.gravity or dynamics.counterbalanced_joints"
        )
    elif on.any():
        check.notes.append(
            f"holding the rest posture takes {100 * ratio[j]:.0f}% of {names[j]}'s effort "
            f"limit ({how})"
        )


def _collisions(robot: Robot, check: RobotCheck) -> None:
    model = verification_model(robot)  # the pairs verification checks
    check.geometry = model.geometry.kind
    check.active_pairs = len(model.pairs)
    check.excluded = sorted((a, b, why) for (a, b), why in model.disabled.items())
    if check.geometry == "proxies":
        check.notes.append("collisions use the config's capsule proxies (no meshes found)")
    elif check.geometry == "visual":
        check.notes.append("the URDF has no collision geometry: the visual meshes are used")
    # every gesture starts and ends at rest: there, the arms must keep the margin (checked as
    # verification does by default: on meshes, or on the proxies that stand in for them)
    rest = check_trajectory(robot, [0.0], [robot.rest], level="mesh", model=model)
    closest = min(rest.minima.values(), key=lambda m: m.distance, default=None)
    if closest is not None and closest.distance < model.margin:
        a, b = closest.pair
        how = (
            f"{-1e3 * closest.distance:.1f} mm into each other"
            if closest.distance < 0
            else f"{1e3 * closest.distance:.1f} mm apart"
        )
        fix = "move the rest posture clear"
        if closest.distance < 0:
            fix += (
                f", or, if they touch by construction, add [{a}, {b}] to collision.disabled_pairs"
            )
        check.problems.append(
            f"rest: at the rest posture {a} and {b} are {how}, under collision.margin = "
            f"{1e3 * model.margin:g} mm (gestures start and end there); {fix}"
        )


def check_robot(path: str | Path, samples: int = 100000, margin: float = 0.02) -> RobotCheck:
    """Check a robot config (see the module's docstring).

    Args:
        path: a robot config file, or a bundled robot's name.
        samples: random configurations per arm for the workspace.
        margin: how far inside the workspace the gesture space must lie [m].

    Raises:
        RobotConfigError: the config does not load (file and key named).

    """
    robot = load_robot(path)
    check = RobotCheck(robot)
    _limits(robot, check)
    _efforts(robot, check)
    _collisions(robot, check)
    ws = sample_workspace(robot, samples)
    check.workspace = [(s.min(axis=0), s.max(axis=0)) for s in ws.samples]
    body = body_occupancy(robot, ws, margin)  # once: it takes up to a second
    inner = within_margin(ws, margin, body)
    check.proposed = propose_gesture_space(robot, inner)
    gs = robot.config.gesture_space
    check.configured_reached = traces(robot, inner, np.asarray(gs.centre), gs.size / 2)
    who = hands(robot)
    if check.proposed is None:
        check.problems.append(
            f"no gesture space of 4 cm or more is reached by {who} with a {margin * 1e3:.0f}"
            " mm margin"
        )
    if not check.configured_reached:
        check.problems.append(
            f"gesture_space (centre {list(gs.centre)}, size {gs.size:g} m) is not reached by "
            f"{who} with a {margin * 1e3:.0f} mm margin"
        )
    return check


def hands(robot: Robot) -> str:
    """``the hand``, ``both hands`` or ``every hand``: who must trace the gesture space."""
    return {1: "the hand", 2: "both hands"}.get(robot.n_effectors, "every hand")
