"""``effort``: the joints' torques along the trajectory against their effort limits.

The torques are :func:`optgesture.robot.dynamics.joint_torques` (Pinocchio's RNEA on the arm
model), with gravity on the motors or counterbalanced as the robot config says.
"""

from __future__ import annotations

import numpy as np

from optgesture.robot.dynamics import gravity_on_motors, joint_torques
from optgesture.robot.model import Robot
from optgesture.verify.limits import LIMIT_RTOL
from optgesture.verify.names import CheckName
from optgesture.verify.report import Check


def effort_check(
    robot: Robot,
    times: np.ndarray,
    angles: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
) -> Check:
    """The ``effort`` check: the peak share of its effort limit any joint's torque reaches.

    Joints without a positive effort limit (:attr:`Robot.effort_limits` inf) are not judged:
    the detail lists them as unchecked.

    Args:
        robot: the robot.
        times: (T,) sample times [s].
        angles: (T, nv) joint angles [rad].
        velocities: (T, nv) [rad/s].
        accelerations: (T, nv) [rad/s^2].

    Returns:
        The check; its value is the peak ratio |tau| / limit (over 1 fails).

    """
    names = robot.joint_names
    limits = robot.effort_limits
    checked = np.isfinite(limits)
    unchecked = [n for n, c in zip(names, checked, strict=True) if not c]
    on = gravity_on_motors(robot)
    what = "gravity on the motors" if on.any() else "gravity counterbalanced"
    if on.any() and not on.all():
        springs = [n for n, m in zip(names, on, strict=True) if not m]
        what += "; counterbalanced: " + ", ".join(springs)
    none = f"; unchecked (no effort limit): {', '.join(unchecked)}" if unchecked else ""
    if not checked.any():
        detail = f"no joint has an effort limit ({what}){none}"
        return Check(CheckName.EFFORT, True, 0.0, 1.0, detail)
    tau = joint_torques(robot, angles, velocities, accelerations)
    ratio = np.abs(tau[:, checked]) / limits[checked]
    t, c = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = float(ratio[t, c])
    j = int(np.flatnonzero(checked)[c])
    kind = robot.model.joints[robot.model.getJointId(names[j])].shortname()
    unit = "N" if kind.startswith("JointModelP") else "Nm"  # a prismatic joint's force
    detail = (
        f"peak {abs(tau[t, j]):.4g} {unit} on {names[j]} at t = {times[t]:.3f} s is "
        f"{100 * worst:.1f}% of its limit {limits[j]:.4g} ({what}){none}"
    )
    return Check(CheckName.EFFORT, worst <= 1 + LIMIT_RTOL, worst, 1.0, detail)
