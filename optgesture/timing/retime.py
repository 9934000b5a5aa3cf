"""Time-optimal (or fixed-duration) retiming of a joint path with TOPP-RA.

:func:`retime` checks its inputs, eases the joints that (nearly) never move apart
(:mod:`optgesture.timing.still`), keeps a path whose knots all coincide at rest, and has TOPP-RA
time the rest within the limits (:mod:`optgesture.timing.optimal`, which says how).
"""

from __future__ import annotations

import math

import numpy as np

from optgesture.errors import RetimingError
from optgesture.stopwatch import timed
from optgesture.timing.optimal import time_optimal
from optgesture.timing.path import INTERPOLATIONS, knot_parameters
from optgesture.timing.still import STILL, widen
from optgesture.timing.timed import TimedPath, stationary


@timed("retime")
def retime(  # 8 parameters: the knots, their limits and the options callers pass by keyword
    knots: np.ndarray,
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    duration: float | None = None,
    rate: float = 200.0,
    knot_params: np.ndarray | None = None,
    interpolation: str = "cubic",
    memo: dict | None = None,
) -> TimedPath:
    """Time a joint path through knots, rest to rest, under velocity/acceleration limits.

    Args:
        knots: (K, nv) joint positions the path passes through, K >= 2 [rad or m].
        velocity_limits: (nv,) symmetric joint velocity limits, > 0 [rad/s or m/s].
        acceleration_limits: (nv,) symmetric joint acceleration limits, > 0 [rad/s^2 or m/s^2].
        duration: total time [s]; None for the time-optimal trajectory.
        rate: sampling rate of the output [Hz].
        knot_params: (K,) non-decreasing path parameter of each knot (normalized to [0, 1]);
            None for chord length. Only knots that coincide may share a value.
        interpolation: ``cubic`` (C2 spline, may overshoot the knots a little) or ``pchip``
            (shape-preserving: each joint stays between neighbouring knots, C1).
        memo: a dict that keeps TOPP-RA's results between calls that share it (one
            trajectory's phases re-time the same path at the same limits), or None.

    Returns:
        The :class:`TimedPath`.

    Raises:
        RetimingError: invalid input, TOPP-RA failure, or limits still exceeded on the dense
            samples after ``MAX_ATTEMPTS`` rescalings.

    """
    if interpolation not in INTERPOLATIONS:
        raise RetimingError(
            f"unknown interpolation '{interpolation}'; valid ones are: {', '.join(INTERPOLATIONS)}"
        )
    q, vmax, amax = _validate(knots, velocity_limits, acceleration_limits, duration, rate)
    span = np.ptp(q, axis=0)
    moving = span > STILL * max(float(span.max()), 1.0)
    if moving.any() and not moving.all():  # TOPP-RA fails on joints that (nearly) never move
        options = (duration, rate, knot_params, interpolation, memo)
        part = retime(q[:, moving], vmax[moving], amax[moving], *options)
        return widen(part, q[0], q[-1], moving)
    requested = None if duration is None else float(duration)
    params = knot_parameters(q, knot_params)
    if params is None:
        return stationary(q, requested, rate)
    return time_optimal(q, params, vmax, amax, requested, rate, interpolation, memo)


def _validate(
    knots: np.ndarray,
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    duration: float | None,
    rate: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Check the inputs of :func:`retime`; return knots and limits as float arrays."""
    try:
        q = np.array(knots, dtype=float)
        vmax = np.array(velocity_limits, dtype=float)
        amax = np.array(acceleration_limits, dtype=float)
    except (TypeError, ValueError) as exc:
        raise RetimingError(f"knots and limits must be numeric arrays: {exc}") from None
    if q.ndim != 2 or q.shape[0] < 2 or q.shape[1] < 1:
        raise RetimingError(f"knots must have shape (K, nv) with K >= 2, got {q.shape}")
    nv = q.shape[1]
    for name, lim in (("velocity_limits", vmax), ("acceleration_limits", amax)):
        if lim.shape != (nv,):
            raise RetimingError(f"{name} must have shape ({nv},), got {lim.shape}")
        if not np.all(np.isfinite(lim)) or np.any(lim <= 0.0):
            raise RetimingError(f"{name} must be finite and > 0, got {lim.tolist()}")
    if not np.all(np.isfinite(q)):
        raise RetimingError("knots contain non-finite values")
    if duration is not None and not (math.isfinite(duration) and duration > 0.0):
        raise RetimingError(f"duration must be finite and > 0 [s], got {duration}")
    if not (math.isfinite(rate) and rate > 0.0):
        raise RetimingError(f"rate must be finite and > 0 [Hz], got {rate}")
    return q, vmax, amax
