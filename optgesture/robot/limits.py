"""The arm joints' limits and rest posture, from the URDF and the robot config's overrides.

Position limits come from the URDF (none for a continuous joint), velocity limits from the URDF
or ``limits.velocity``, acceleration limits from ``limits.acceleration`` (URDFs carry none),
effort limits from the URDF or ``dynamics.effort_limits``; the rest posture from ``rest``.
The config's ``velocity_scale`` and ``acceleration_scale`` are applied by
:func:`optgesture.robot.model.build_robot`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from optgesture.errors import RobotConfigError, UnknownNameError
from optgesture.robot.config import RobotConfig


@dataclass(frozen=True, eq=False)
class JointLimits:
    """Per arm joint (the reduced model's velocity order), its limits, before scaling.

    Attributes:
        continuous: True for a continuous (unbounded) joint.
        lower: lower position limits [rad or m]; -inf for continuous joints.
        upper: upper position limits [rad or m]; +inf for continuous joints.
        velocity: velocity limits [rad/s or m/s], the config's overrides applied.
        acceleration: acceleration limits [rad/s^2 or m/s^2].
        effort: effort limits [Nm or N]; inf where none is positive (unchecked).

    """

    continuous: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    effort: np.ndarray


def joint_limits(cfg: RobotConfig, model: pin.Model, source: str) -> JointLimits:
    """The arm joints' limits from the reduced ``model`` and the config.

    Raises:
        RobotConfigError: a joint without a positive velocity limit in the URDF or the config
            (``limits.velocity``), or an effort limit for a joint that is not an arm joint.

    """
    names = tuple(model.names[1:])
    nv = model.nv
    continuous = np.zeros(nv, dtype=bool)
    lower = np.empty(nv)
    upper = np.empty(nv)
    vel = np.empty(nv)
    for j in range(1, model.njoints):
        jm = model.joints[j]
        iv = jm.idx_v
        continuous[iv] = jm.nq == 2
        lower[iv] = -np.inf if jm.nq == 2 else model.lowerPositionLimit[jm.idx_q]
        upper[iv] = np.inf if jm.nq == 2 else model.upperPositionLimit[jm.idx_q]
        vel[iv] = model.velocityLimit[iv]
    lim = cfg.limits
    for jn, v in lim.velocity.items():
        vel[names.index(jn)] = v
    bad = [names[i] for i in range(nv) if not (np.isfinite(vel[i]) and vel[i] > 0)]
    if bad:
        raise RobotConfigError(
            source, "limits.velocity", f"URDF has no positive velocity limit for {bad}; set one"
        )
    acc = np.full(nv, lim.default_acceleration)
    for jn, a in lim.acceleration.items():
        acc[names.index(jn)] = a
    effort = _effort_limits(cfg, model, names, source)
    return JointLimits(continuous, lower, upper, vel, acc, effort)


def rest_posture(
    cfg: RobotConfig, names: tuple[str, ...], limits: JointLimits, source: str
) -> np.ndarray:
    """(nv,) rest posture of the arm joints [rad or m]: the config's ``rest``, others at 0.

    Raises:
        RobotConfigError: a rest value outside its joint's limits (by over 1e-12).

    """
    lower, upper = limits.lower, limits.upper
    nv = len(names)
    rest = np.zeros(nv)
    for jn, value in cfg.rest.items():
        if jn in names:
            rest[names.index(jn)] = value
    if np.any(rest < lower - 1e-12) or np.any(rest > upper + 1e-12):
        out = [names[i] for i in range(nv) if not lower[i] - 1e-12 <= rest[i] <= upper[i] + 1e-12]
        raise RobotConfigError(source, f"rest.{out[0]}", "rest posture outside the joint limits")
    return np.clip(rest, lower, upper)


def _effort_limits(
    cfg: RobotConfig, model: pin.Model, names: tuple[str, ...], source: str
) -> np.ndarray:
    """(nv,) effort limits of the arm joints [Nm or N]: the URDF's, the config's overrides.

    A joint with no positive finite limit gets inf (unchecked).

    Raises:
        RobotConfigError: ``dynamics.effort_limits`` or ``dynamics.counterbalanced_joints``
            names a joint that is not an arm joint.

    """
    dyn = cfg.dynamics
    given = dyn.effort_limits
    keys = [f"effort_limits.{jn}" for jn in given]
    keys += [f"counterbalanced_joints[{i}]" for i in range(len(dyn.counterbalanced_joints))]
    for key, jn in zip(keys, [*given, *dyn.counterbalanced_joints], strict=True):
        if jn not in names:
            raise RobotConfigError(
                source,
                f"dynamics.{key}",
                str(UnknownNameError("arm joint", jn, f"robot {cfg.name}", list(names))),
            )
    effort = np.array(model.effortLimit, dtype=float)
    for jn, value in given.items():
        effort[names.index(jn)] = value
    return np.where(np.isfinite(effort) & (effort > 0), effort, np.inf)
