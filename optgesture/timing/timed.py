"""A timed joint path: samples on a uniform grid, and the continuous trajectory behind them.

:class:`TimedPath` is what every timing profile returns (TOPP-RA's
:func:`optgesture.timing.retime.retime`, the human profile's
:func:`optgesture.timing.human.human_timing`, the phases joined by
:mod:`optgesture.timing.phases`); :func:`sample_times` is the grid they are sampled on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from optgesture.errors import RetimingError

#: The most samples a trajectory may be sampled at (14 joints: 110 MB a quantity) [-].
MAX_SAMPLES = 1_000_000


@dataclass(frozen=True, eq=False)
class TimedPath:
    """A timed joint trajectory sampled on a uniform grid.

    Attributes:
        times: (T,) sample times from 0 to ``duration`` inclusive, uniform, spacing
            ``<= 1/rate`` [s].
        positions: (T, nv) joint positions [rad or m].
        velocities: (T, nv) joint velocities [rad/s or m/s].
        accelerations: (T, nv) joint accelerations [rad/s^2 or m/s^2]; piecewise continuous.
        knot_times: (K,) time at which the path passes each input knot [s].
        duration: total time [s].
        minimal_duration: time-optimal duration under the (scaled) limits [s].
        requested_duration: the duration asked for [s], or None.
        duration_feasible: False if a requested duration was shorter than the minimum (by
            more than 1e-6 relative); the trajectory is then the time-optimal one.
        limit_scale: factor applied to the limits given to TOPP-RA so that the dense samples
            respect the true limits [-].
        trajectory: the continuous trajectory the samples come from (toppra
            ``ParametrizeConstAccel``), or None for a stationary path; see :meth:`evaluate`.

    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    knot_times: np.ndarray
    duration: float
    minimal_duration: float
    requested_duration: float | None
    duration_feasible: bool
    limit_scale: float
    trajectory: Any = field(default=None, repr=False)

    def evaluate(self, times: np.ndarray | float, order: int = 0) -> np.ndarray:
        """Evaluate the continuous trajectory at arbitrary times.

        Args:
            times: (M,) times, clipped to ``[0, duration]`` [s] (or a scalar).
            order: 0 positions [rad or m], 1 velocities [/s], 2 accelerations [/s^2].

        Returns:
            (M, nv) values, or (nv,) for a scalar time.

        """
        t = np.clip(np.asarray(times, dtype=float), 0.0, self.duration)
        if order not in (0, 1, 2):
            raise RetimingError(f"order must be 0, 1 or 2, got {order}")
        if self.trajectory is None:  # stationary path
            value = self.positions[0] if order == 0 else np.zeros_like(self.positions[0])
            return np.broadcast_to(value, t.shape + value.shape).copy()
        return np.asarray(self.trajectory(np.atleast_1d(t), order)).reshape(t.shape + (-1,))


def sample_count(total: float, rate: float, keys: str = "timing.duration x timing.rate") -> int:
    """The number of samples of a uniform grid over ``total`` seconds at ``rate``.

    Args:
        total: the duration [s].
        rate: the sample rate [Hz].
        keys: the spec keys the message names.

    Raises:
        RetimingError: more than :data:`MAX_SAMPLES` (a trajectory hours long would not fit in
            memory).

    """
    n = math.ceil(total * rate * (1.0 - 1e-12)) + 1
    if n > MAX_SAMPLES:
        raise RetimingError(
            f"{total:.4g} s at {rate:g} Hz would be {n} samples, more than {MAX_SAMPLES} ({keys})"
        )
    return n


def sample_times(total: float, rate: float) -> np.ndarray:
    """Uniform grid from 0 to ``total`` inclusive with spacing ``<= 1/rate`` [s]."""
    n = sample_count(total, rate)
    return np.linspace(0.0, total, max(n, 2 if total > 0.0 else 1))


def stationary(q: np.ndarray, requested: float | None, rate: float) -> TimedPath:
    """All knots coincide: stay at rest for the requested duration (or 0 s)."""
    total = 0.0 if requested is None else requested
    times = sample_times(total, rate)
    zeros = np.zeros((times.size, q.shape[1]))
    return TimedPath(
        times=frozen(times),
        positions=frozen(np.tile(q[0], (times.size, 1))),
        velocities=frozen(zeros),
        accelerations=frozen(zeros.copy()),
        knot_times=frozen(np.linspace(0.0, total, q.shape[0])),
        duration=total,
        minimal_duration=0.0,
        requested_duration=requested,
        duration_feasible=True,
        limit_scale=1.0,
    )


def frozen(array: np.ndarray) -> np.ndarray:
    """Make an output array read-only (TimedPath is immutable)."""
    out = np.ascontiguousarray(array, dtype=float)
    out.setflags(write=False)
    return out
