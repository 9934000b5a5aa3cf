"""The samples themselves: finite, on a fine time grid, within the joint limits, consistent.

Judged on the trajectory as exported (times, positions, velocities, accelerations), never on
the optimizer's values.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from optgesture.verify.names import CheckName
from optgesture.verify.report import Check

if TYPE_CHECKING:  # (not imported: io reads the tolerances without Pinocchio)
    from optgesture.robot.model import Robot
    from optgesture.verify.sampled import Sampled

#: Relative tolerance on the velocity, acceleration and effort limits [-].
LIMIT_RTOL = 1e-6
#: [rad] tolerance on the position limits.
POSITION_ATOL = 1e-9
#: [Hz] the sparsest time grid a controller is given: samples at most 1 / MIN_RATE apart.
MIN_RATE = 100.0
#: Largest finite-difference velocity error, as a share of the fastest joint's limit [-].
CONSISTENCY = 0.02


def finite_check(trajectory: Sampled) -> Check:
    """``finite``: every sample finite, and the arrays' shapes agree (T >= 2)."""
    T = np.asarray(trajectory.times, float)
    Q, V, A = (
        np.asarray(x, float)
        for x in (trajectory.positions, trajectory.velocities, trajectory.accelerations)
    )
    finite = bool(np.all(np.isfinite(Q)) and np.all(np.isfinite(V)) and np.all(np.isfinite(A)))
    shapes_ok = Q.ndim == 2 and Q.shape == V.shape == A.shape and Q.shape[0] == T.shape[0] >= 2
    detail = "all samples finite" if finite else "the trajectory has NaN or infinite samples"
    return Check(CheckName.FINITE, finite and shapes_ok, float(finite), 1.0, detail)


def ratio_check(
    name: CheckName, values: np.ndarray, limits: np.ndarray, names: Sequence[str], unit: str
) -> Check:
    """The peak share of its limit any joint reaches (over ``1 + LIMIT_RTOL`` fails)."""
    ratio = np.abs(values) / limits[None, :]
    worst = float(ratio.max()) if ratio.size else 0.0
    t, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    detail = (
        f"peak {abs(values[t, j]):.4g} {unit} on {names[int(j)]} is {100 * worst:.1f}% of its "
        f"limit {limits[j]:.4g}"
    )
    return Check(name, worst <= 1 + LIMIT_RTOL, worst, 1.0, detail)


def limit_checks(robot: Robot, trajectory: Sampled, min_rate: float = MIN_RATE) -> list[Check]:
    """The time grid, the position, velocity and acceleration limits, and consistency.

    Args:
        robot: the robot (its limits).
        trajectory: finite samples (see :func:`finite_check`).
        min_rate: the sparsest allowed time grid [Hz].

    Returns:
        ``time_grid``, ``position_limits``, ``velocity_limits``, ``acceleration_limits`` and
        ``consistency`` (the positions integrate the velocities), in that order.

    """
    names = robot.joint_names
    T = np.asarray(trajectory.times, float)
    Q, V, A = (
        np.asarray(x, float)
        for x in (trajectory.positions, trajectory.velocities, trajectory.accelerations)
    )
    dt = np.diff(T)
    mono = bool(dt.size == 0 or dt.min() > 0)
    checks = [
        Check(
            CheckName.TIME_GRID,
            mono and (dt.max() <= 1.0 / min_rate + 1e-12),
            float(dt.max()),
            1.0 / min_rate,
            f"largest time step {1e3 * dt.max():.2f} ms ({min_rate:g} Hz or denser)",
        )
    ]
    lo_v = np.where(np.isfinite(robot.lower), Q - robot.lower - (-POSITION_ATOL), np.inf)
    hi_v = np.where(np.isfinite(robot.upper), robot.upper + POSITION_ATOL - Q, np.inf)
    worst = float(min(lo_v.min(), hi_v.min()))
    jt = np.unravel_index(int(np.argmin(np.minimum(lo_v, hi_v))), Q.shape)
    checks.append(
        Check(
            CheckName.POSITION_LIMITS,
            worst >= 0,
            worst,
            0.0,
            f"closest approach to a limit {worst:.3g} rad on {names[jt[1]]}",
        )
    )
    checks.append(ratio_check(CheckName.VELOCITY_LIMITS, V, robot.velocity_limits, names, "rad/s"))
    checks.append(
        ratio_check(CheckName.ACCELERATION_LIMITS, A, robot.acceleration_limits, names, "rad/s^2")
    )
    checks.append(consistency_check(robot, dt, Q, V))
    return checks


def consistency_check(robot: Robot, dt: np.ndarray, Q: np.ndarray, V: np.ndarray) -> Check:
    """``consistency``: the positions integrate the velocities (finite differences, [rad/s])."""
    mid_v = 0.5 * (V[1:] + V[:-1])
    fd = np.diff(Q, axis=0) / dt[:, None]
    incons = float(np.abs(fd - mid_v).max()) if fd.size else 0.0
    vscale = float(robot.velocity_limits.max())
    return Check(
        CheckName.CONSISTENCY,
        incons <= CONSISTENCY * vscale,
        incons,
        CONSISTENCY * vscale,
        f"finite-difference velocity differs by at most {incons:.3g} rad/s",
    )
