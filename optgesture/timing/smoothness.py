"""Smoothness of a timed joint trajectory: the dimensionless squared jerk."""

from __future__ import annotations

import numpy as np


def dimensionless_jerk(times: np.ndarray, positions: np.ndarray) -> float:
    """Dimensionless squared jerk of a sampled joint trajectory [-].

    ``D^3 / v_peak^2 * integral ||q'''(t)||^2 dt``, with D the duration and v_peak the peak
    joint-space speed ``max ||q'(t)||`` (Hogan and Sternad, 2009): it does not change when the
    trajectory is scaled in amplitude or in time, so gestures of any size and speed compare.
    Smaller is smoother; a minimum-jerk point-to-point motion scores 720 / 1.875^2 = 204.8
    (the log of this measure is a common smoothness score, LDLJ).

    Args:
        times: (T,) uniform sample times [s].
        positions: (T, nv) joint positions [rad].

    Returns:
        The dimensionless jerk, or 0.0 for a trajectory that does not move.

    """
    t = np.asarray(times, float)
    q = np.asarray(positions, float)
    if len(t) < 4:
        return 0.0
    dt = float(t[1] - t[0])
    qd = np.gradient(q, dt, axis=0)
    jerk = np.gradient(np.gradient(qd, dt, axis=0), dt, axis=0)
    v_peak = float(np.max(np.linalg.norm(qd, axis=1)))
    if v_peak <= 1e-12:
        return 0.0
    duration = float(t[-1] - t[0])
    integral = float(np.sum(np.sum(jerk**2, axis=1)) * dt)
    return duration**3 / v_peak**2 * integral
