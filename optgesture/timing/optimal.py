"""The time-optimal parametrization of a moving joint path by TOPP-RA, kept within its limits.

The optimizer's K knots are joined by a C2 cubic spline with zero end derivatives
(:mod:`optgesture.timing.path`). TOPP-RA (seidel solver, grid aligned to the knots) gives the
time-optimal rest-to-rest parametrization under joint velocity and acceleration limits, turned
into a trajectory by toppra's constant-path-acceleration parametrizer.

TOPP-RA enforces the limits only at its gridpoints; between them the trajectory overshoots a
little (median ~0.5 %, up to ~4 %, mostly accelerations near the path ends). The trajectory is
therefore sampled densely, and if a limit is exceeded there, TOPP-RA is rerun with all limits
multiplied by ``limit_scale < 1``, chosen from the measured overshoot
(``limit_scale /= overshoot``, with a margin of 2e-4 doubling on each further attempt).
Usually one rerun suffices.

A requested duration longer than the minimum is reached by uniform time scaling of the
time-optimal parametrization (``ds/dt`` divided by ``c = duration / minimal``): velocities
scale by ``1/c`` and accelerations by ``1/c^2``, so the limits keep holding, and the duration
is exact to rounding. (``toppra.algorithm.TOPPRAsd`` blends the fastest and slowest
profiles, which here is the same scaling, but its bisection stops at 1e-5 s.)
"""

from __future__ import annotations

import logging
import math
from typing import Any, NamedTuple

import numpy as np

from optgesture.errors import RetimingError
from optgesture.timing.path import (
    KnotPath,
    build_path,
    grid_times,
    joint_limit_constraints,
    make_trajectory,
    toppra_modules,
)
from optgesture.timing.timed import TimedPath, frozen, sample_times

logger = logging.getLogger(__name__)

#: Relative tolerance on the limits when checking the dense samples [-].
LIMIT_TOLERANCE = 1e-6
#: Relative tolerance below the minimal duration still called feasible [-].
DURATION_TOLERANCE = 1e-6
#: Number of TOPP-RA runs (with decreasing limit scale) before giving up.
MAX_ATTEMPTS = 6
#: Safety margin on the first limit rescaling; doubled on each further attempt [-].
RESCALE_MARGIN = 2e-4
#: TOPP-RA grid intervals: GRID_BASE + GRID_PER_KNOT * K (plus at least 2 per knot interval).
GRID_BASE = 40
GRID_PER_KNOT = 8


def time_optimal(  # 8 parameters: retime's, checked, the knots' parameters found
    q: np.ndarray,
    params: np.ndarray,
    vmax: np.ndarray,
    amax: np.ndarray,
    requested: float | None,
    rate: float,
    interpolation: str,
    memo: dict | None,
) -> TimedPath:
    """Time a moving path, rest to rest, by TOPP-RA at the limits (rescaled till kept).

    Args:
        q: (K, nv) knots, every joint moving [rad or m].
        params: (K,) the knots' path parameters, non-decreasing from 0 to 1 [-].
        vmax: (nv,) velocity limits [rad/s or m/s].
        amax: (nv,) acceleration limits [rad/s^2 or m/s^2].
        requested: the duration asked for [s], or None for the time-optimal one.
        rate: sampling rate of the output [Hz].
        interpolation: ``cubic`` or ``pchip`` (:data:`optgesture.timing.path.INTERPOLATIONS`).
        memo: TOPP-RA's results kept between calls (:func:`optgesture.timing.retime.retime`).

    Raises:
        RetimingError: TOPP-RA failure, or limits still exceeded on the dense samples after
            ``MAX_ATTEMPTS`` rescalings.

    """
    ramp, tau, vunit, aunit = _units(q, vmax, amax)
    n_distinct = int(np.count_nonzero(np.diff(params) > 0.0)) + 1
    path = build_path(q, params, _n_grid(n_distinct), ramp, interpolation)
    key: tuple[Any, ...] = (q.tobytes(), params.tobytes(), interpolation)
    key += (vunit.tobytes(), aunit.tobytes())
    scale, uniform_ends = 1.0, False
    for attempt in range(MAX_ATTEMPTS):
        try:
            sd = memo_velocities(memo, (*key, scale), path, vunit * scale, aunit * scale)
        except RetimingError as exc:
            if uniform_ends:
                raise
            # toppra's seidel solver can fail on the point a hair from a path end, where
            # q'(s) is ~1e-5 of q''(s): the near-uniform grid does without it
            logger.info("%s on the refined grid; again on the near-uniform one", exc)
            path = build_path(q, params, _n_grid(n_distinct), ramp, interpolation, False)
            uniform_ends, key = True, (*key, "uniform ends")
            sd = memo_velocities(memo, (*key, scale), path, vunit * scale, aunit * scale)
        timing = _timing(path, sd / tau, requested, rate, vmax, amax)
        ratio = timing.ratio
        logger.debug("attempt %d: limit scale %.6f, dense limit ratio %.6f", attempt, scale, ratio)
        if ratio <= 1.0 + LIMIT_TOLERANCE:
            break
        if attempt == MAX_ATTEMPTS - 1:
            raise RetimingError(
                f"limits exceeded by {100.0 * (ratio - 1.0):.3g} % on the dense samples after "
                f"{MAX_ATTEMPTS} TOPP-RA runs (limit scale {scale:.4f})"
            )
        scale *= (1.0 - RESCALE_MARGIN * 2.0**attempt) / ratio
    return _timed_path(path, timing, requested, scale)


def _units(
    q: np.ndarray, vmax: np.ndarray, amax: np.ndarray
) -> tuple[float, float, np.ndarray, np.ndarray]:
    """The path's ramp, TOPP-RA's time unit, and the limits in that unit.

    TOPP-RA runs on the path divided by its length, in a time unit tau [s] in which the path
    velocity is O(1): its solvers have absolute tolerances (1e-8 to 1e-5) and fail on tiny or
    huge coefficients (e.g. a 1e-5 rad path).

    Returns:
        The path fraction to reach full speed, roughly [-]; tau [s]; the (nv,) velocity and
        acceleration limits in path lengths per tau and per tau^2.

    """
    length = float(np.linalg.norm(np.diff(q, axis=0), axis=1).sum())
    ramp = float(np.min(vmax**2 / amax)) / length
    tau = max(length / float(np.linalg.norm(vmax)), math.sqrt(length / float(np.linalg.norm(amax))))
    return ramp, tau, vmax * (tau / length), amax * (tau**2 / length)


class _Timing(NamedTuple):
    """One TOPP-RA run's parametrization, sampled (see :func:`_timing`)."""

    sd: np.ndarray  # path velocities at the gridpoints [1/s]
    minimal: float  # the time-optimal duration [s]
    total: float  # the duration sampled: the requested one if reached [s]
    traj: Any  # toppra's ParametrizeConstAccel
    times: np.ndarray
    vel: np.ndarray
    acc: np.ndarray
    ratio: float  # the worst ratio of the dense samples to the limits [-]


def _timing(
    path: KnotPath,
    sd: np.ndarray,
    requested: float | None,
    rate: float,
    vmax: np.ndarray,
    amax: np.ndarray,
) -> _Timing:
    """The time-optimal parametrization ``sd`` [1/s], slowed to ``requested`` if within limits."""
    minimal = float(grid_times(path.gridpoints, sd)[-1])
    total = minimal
    traj = make_trajectory(path.spline, path.gridpoints, sd)
    times, vel, acc, ratio = _sample(traj, minimal, rate, vmax, amax)
    if ratio <= 1.0 + LIMIT_TOLERANCE and requested is not None and requested > minimal:
        total = requested
        sd = sd * (minimal / requested)  # uniform time scaling by requested / minimal
        traj = make_trajectory(path.spline, path.gridpoints, sd)
        times, vel, acc, ratio = _sample(traj, total, rate, vmax, amax)
    return _Timing(sd, minimal, total, traj, times, vel, acc, ratio)


def _timed_path(
    path: KnotPath, timing: _Timing, requested: float | None, scale: float
) -> TimedPath:
    """The :class:`TimedPath` of the run that kept the limits (at ``scale`` of them)."""
    total, minimal, traj = timing.total, timing.minimal, timing.traj
    feasible = requested is None or requested >= minimal * (1.0 - DURATION_TOLERANCE)
    if abs(traj.duration - total) > 1e-9 * max(1.0, total):
        raise RetimingError(f"internal: trajectory lasts {traj.duration} s, expected {total} s")
    knot_times = np.minimum(grid_times(path.gridpoints, timing.sd)[path.knot_grid_index], total)
    return TimedPath(
        times=frozen(timing.times),
        positions=frozen(traj(timing.times)),
        velocities=frozen(timing.vel),
        accelerations=frozen(timing.acc),
        knot_times=frozen(knot_times),
        duration=total,
        minimal_duration=minimal,
        requested_duration=requested,
        duration_feasible=bool(feasible),
        limit_scale=scale,
        trajectory=traj,
    )


def _n_grid(n_knots: int) -> int:
    """Target number of TOPP-RA grid intervals for a path with ``n_knots`` knots."""
    return GRID_BASE + GRID_PER_KNOT * n_knots


def memo_velocities(
    memo: dict | None, key: tuple, path: KnotPath, vlim: np.ndarray, alim: np.ndarray
) -> np.ndarray:
    """:func:`toppra_velocities`, kept in ``memo`` (if given) under ``key``.

    The phases time the stroke twice (its optimum, for the shares of a requested duration,
    then the stroke itself) and re-time every piece when one of them is rescaled: the same
    path at the same limits. The key is the knots, their parameters, the interpolation and
    the limits, byte for byte.
    """
    if memo is None:
        return toppra_velocities(path, vlim, alim)
    sd = memo.get(key)
    if sd is None:
        sd = memo[key] = toppra_velocities(path, vlim, alim)
        sd.flags.writeable = False  # shared by the calls of one memo
    return sd


def toppra_velocities(path: KnotPath, vlim: np.ndarray, alim: np.ndarray) -> np.ndarray:
    """Time-optimal rest-to-rest path velocities at the gridpoints [1/time unit]."""
    _, algorithm, _ = toppra_modules()
    instance = algorithm.TOPPRA(
        joint_limit_constraints(vlim, alim),
        path.unit_spline,
        gridpoints=path.gridpoints,
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    code = instance.problem_data.return_code
    if code != algorithm.ParameterizationReturnCode.Ok or sd is None:
        raise RetimingError(f"TOPP-RA failed: {code.value}")
    sd = np.asarray(sd, dtype=float)
    if not np.all(np.isfinite(sd)):
        raise RetimingError("TOPP-RA returned non-finite path velocities")
    return sd


def _sample(
    traj: Any, total: float, rate: float, vmax: np.ndarray, amax: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Sample velocities and accelerations; return them with the worst ratio to the limits."""
    times = sample_times(total, rate)
    vel = np.asarray(traj(times, 1))
    acc = np.asarray(traj(times, 2))
    ratio = max(float(np.max(np.abs(vel) / vmax)), float(np.max(np.abs(acc) / amax)))
    return times, vel, acc, ratio
