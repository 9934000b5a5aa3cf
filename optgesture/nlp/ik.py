"""Per-waypoint inverse kinematics by damped least squares (Pinocchio, numeric).

Two uses: the warm start of the trajectory optimization, and the *baseline* planner that the
benchmark compares the optimizer against (IK at each tuple, warm-started from the previous
one, then TOPP-RA). Each arm is solved on its own chain; position and approach-axis errors are
driven to zero together, with joint limits enforced by clipping each step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from optgesture.robot.model import Robot


@dataclass(frozen=True)
class IKResult:
    """Joint angles at each waypoint and the residual errors.

    Attributes:
        angles: (M, nv) joint angles [rad].
        position_error: (M, n) final position errors [m].
        axis_error: (M, n) final approach-axis errors [rad].
        iterations: total DLS iterations.

    """

    angles: np.ndarray
    position_error: np.ndarray
    axis_error: np.ndarray
    iterations: int


def solve_ik(  # 8 parameters: the goals, a start, and the solver's four settings (defaults)
    robot: Robot,
    positions: np.ndarray,
    directions: np.ndarray | None,
    start: np.ndarray | None = None,
    orientation_weight: float = 0.3,
    damping: float = 1e-3,
    max_iterations: int = 60,
    tolerance: float = 1e-6,
) -> IKResult:
    """Inverse kinematics for a sequence of goal tuples, each warm-started from the previous.

    Args:
        robot: the robot.
        positions: goal positions (M, n, 3) [m] in the base frame.
        directions: desired approach directions (M, n, 3) in the base frame, or None for
            position-only IK.
        start: angles to start the first waypoint from (default: the rest posture).
        orientation_weight: weight of the axis rows against the position rows [m/rad].
        damping: damping factor lambda of the least squares.
        max_iterations: per waypoint and arm.
        tolerance: stop when the weighted error norm is below this.

    """
    model = robot.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, robot.q_from_angles(robot.rest))
    T_world_base = data.oMf[robot.base_frame_id].copy()
    R_wb, p_wb = T_world_base.rotation, T_world_base.translation
    M, n = positions.shape[:2]
    angles = (robot.rest if start is None else start).astype(float).copy()
    out = np.empty((M, robot.nv))
    perr = np.zeros((M, n))
    aerr = np.zeros((M, n))
    total = 0
    settings = _Settings(orientation_weight, damping, max_iterations, tolerance)
    for m in range(M):
        for e in range(n):
            fid, axis = robot.effector_frame_ids[e], robot.approach_axes[e]
            target = R_wb @ positions[m, e] + p_wb
            want = None if directions is None else R_wb @ directions[m, e]
            total += _solve_arm(robot, data, e, target, want, angles, settings)
            pin.framesForwardKinematics(model, data, robot.q_from_angles(angles))
            T = data.oMf[fid]
            perr[m, e] = np.linalg.norm(target - T.translation)
            if want is not None:
                c = np.clip(np.dot(T.rotation @ axis, want), -1.0, 1.0)
                aerr[m, e] = np.arccos(c)
        out[m] = angles
    return IKResult(out, perr, aerr, total)


@dataclass(frozen=True)
class _Settings:
    """The damped least squares' settings (see :func:`solve_ik`)."""

    orientation_weight: float
    damping: float
    max_iterations: int
    tolerance: float


def _solve_arm(  # 7 parameters: the arm, its goal, the angles it moves in place, the settings
    robot: Robot,
    data: pin.Data,
    e: int,
    target: np.ndarray,
    want: np.ndarray | None,
    angles: np.ndarray,
    settings: _Settings,
) -> int:
    """Move arm ``e``'s joints in ``angles`` (in place) to its goal; the iterations taken."""
    model, idx, fid = robot.model, robot.effector_joints[e], robot.effector_frame_ids[e]
    axis, lo, hi = robot.approach_axes[e], robot.lower, robot.upper
    damping = settings.damping
    iterations = 0
    for _ in range(settings.max_iterations):
        iterations += 1
        q = robot.q_from_angles(angles)
        # computes the joint placements and updates data.oMf[fid] as well
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:, idx]
        T = data.oMf[fid]
        ep = target - T.translation
        if want is None:
            err, Jr = ep, J[:3]
        else:
            a = T.rotation @ axis
            eo = np.cross(a, want)
            if np.dot(a, want) < 0 and np.linalg.norm(eo) < 1e-6:
                eo = np.cross(a, np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else [0, 1, 0])
            err = np.concatenate([ep, settings.orientation_weight * eo])
            Jr = np.vstack([J[:3], settings.orientation_weight * J[3:]])
        if np.linalg.norm(err) < settings.tolerance:
            break
        H = Jr @ Jr.T + damping**2 * np.eye(Jr.shape[0])
        step = Jr.T @ np.linalg.solve(H, err)
        # joints at a limit that the step pushes outwards are frozen (an active set):
        # clipping them instead slows convergence to a crawl
        a_idx = angles[idx]
        blocked = ((a_idx <= lo[idx] + 1e-12) & (step < 0)) | (
            (a_idx >= hi[idx] - 1e-12) & (step > 0)
        )
        if blocked.any():
            Jr = Jr * ~blocked
            H = Jr @ Jr.T + damping**2 * np.eye(Jr.shape[0])
            step = Jr.T @ np.linalg.solve(H, err)
        big = np.abs(step).max()
        if big > 0.3:
            step *= 0.3 / big
        new = np.clip(angles[idx] + step, lo[idx], hi[idx])
        moved = np.abs(new - angles[idx]).max()
        angles[idx] = new
        if moved < 1e-7:  # converged to a least-squares compromise (or at limits)
            break
    return iterations
