"""Smoothness of a timed joint trajectory: the dimensionless squared jerk."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from optgesture.timing.timed import TimedPath

#: [Hz] rate at which :func:`trajectory_jerk` samples a trajectory, whatever its output rate.
JERK_RATE = 100.0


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


def trajectory_jerk(timed: TimedPath, rate: float = JERK_RATE) -> float:
    """:func:`dimensionless_jerk` of a retimed trajectory, sampled at ``rate`` [Hz].

    TOPP-RA's trajectories hold the path acceleration constant between grid points, so the
    joint accelerations jump there and the jerk is a train of impulses: on samples ``h``
    apart, each jump adds about ``jump^2 / h`` to the integral. The measure therefore grows
    with the sampling rate (on the reference: 0.95e6, 1.6e6 and 2.9e6 at 100, 200 and 400 Hz).
    Sampling the continuous trajectory at one fixed rate makes the figure the same whatever
    ``timing.rate`` the output has, so problems compare.
    """
    n = max(4, math.ceil(timed.duration * rate - 1e-9) + 1)
    times = np.linspace(0.0, timed.duration, n)
    return dimensionless_jerk(times, timed.evaluate(times))
