"""Joint torques along a trajectory (Pinocchio's RNEA); the effort check is verification's.

The arm model is the URDF's reduced to the arm joints (:func:`pinocchio.buildReducedModel`):
the links of the locked joints stay, welded at their locked values, so their mass and inertia
still load the arms. The robot config's ``dynamics.gravity`` says what carries the arms'
weight: the ``motors`` (the full inverse dynamics ``RNEA(q, qd, qdd)``) or a
``counterbalanced`` mechanism (springs: the motors supply ``RNEA(q, qd, qdd) - g(q)``, the
inertial and Coriolis torques only).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from optgesture.robot.model import Robot


def up_in_base(robot: Robot) -> np.ndarray:
    """(3,) the unit vertical, against the model's gravity, in the robot's base frame."""
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.q_from_angles(robot.rest))
    g = np.asarray(robot.model.gravity.linear, float)
    return data.oMf[robot.base_frame_id].rotation.T @ (-g / np.linalg.norm(g))


def gravity_on_motors(robot: Robot) -> np.ndarray:
    """(nv,) per arm joint, True where its motor supplies its gravity torque (config)."""
    dyn = robot.config.dynamics
    if dyn.gravity == "counterbalanced":
        return np.zeros(robot.nv, dtype=bool)
    return np.array([n not in dyn.counterbalanced_joints for n in robot.joint_names])


def joint_torques(
    robot: Robot,
    angles: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
    gravity: np.ndarray | bool | None = None,
) -> np.ndarray:
    """(T, nv) torques the arm motors supply along a trajectory [Nm or N].

    ``RNEA(q, qd, qdd)``, less the gravity torques ``g(q)`` of the joints whose gravity a
    mechanism carries.

    Args:
        robot: the robot (its reduced model: locked links included).
        angles: (T, nv) joint angles [rad].
        velocities: (T, nv) [rad/s].
        accelerations: (T, nv) [rad/s^2].
        gravity: per joint (nv,) or for all, whether its motor supplies its gravity torque;
            default: as the robot config says (:func:`gravity_on_motors`).

    """
    on = gravity_on_motors(robot) if gravity is None else np.broadcast_to(gravity, robot.nv)
    model = robot.model
    if not on.all():  # RNEA without gravity: the inertial and Coriolis torques
        model = model.copy()
        model.gravity = pin.Motion.Zero()
    data, gdata = model.createData(), robot.model.createData()
    Q = robot.configurations(angles)
    V, A = np.atleast_2d(velocities), np.atleast_2d(accelerations)
    tau = np.array([pin.rnea(model, data, q, v, a) for q, v, a in zip(Q, V, A, strict=True)])
    if on.any() and not on.all():  # some joints' gravity on their motors
        g = np.array([pin.computeGeneralizedGravity(robot.model, gdata, q) for q in Q])
        tau[:, on] += g[:, on]
    return tau
