"""A joint path timed by a clock and an envelope, within velocity and acceleration limits.

The path ``q(s)`` is the spline through the knots (:func:`optgesture.timing.path.joint_spline`,
``s`` in ``[0, 1]``, clamped as TOPP-RA's: ``q'(s) = 0`` at the ends). Its *clock* is the time
a motion at unit gain spends on it: ``w(s) ds`` the time on ``ds`` (for the two-thirds power
law, the hand's arc length over its speed ``kappa^(-1/3)``; for a point-to-point phase, the
joints' arc length in their limits), so the clock's share run by ``s`` is
``u(s) = int_0^s w / int_0^1 w``. An envelope ``nu`` (:mod:`optgesture.timing.minjerk`) says
how much of the clock has run at each share of the duration ``T``: ``q(t) = Q(nu(t / T))``,
with ``Q(u) = q(s(u))`` the same path by its clock, a quintic spline through it (at least
:data:`SAMPLES_PER_INTERVAL` points per knot interval, and every knot), so the accelerations
are continuous.

The clamped spline stops in ``s`` at its ends, where ``w`` vanishes; by its clock the path does
not (``Q'`` is the tangent, in clock units), so the envelope alone stops it. The path is
sampled densely near the ends (cosine spacing), where ``s(u)`` goes as ``sqrt(u)``.

Velocities scale with ``1 / T`` and accelerations with ``1 / T^2``, so the shortest ``T`` within
the limits is closed form on the dense samples (:meth:`ClockedPath.shortest`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline, make_lsq_spline

from optgesture.timing.minjerk import envelope, inverse

#: Dense samples of a path per knot interval, and the fewest of a path [-].
SAMPLES_PER_INTERVAL, MIN_SAMPLES = 32, 257
#: Spans of the clocked path's quintic per knot interval, and the fewest of a path [-].
SPANS_PER_INTERVAL, MIN_SPANS = 8, 64
#: Samples of the dense limit check, uniform in time, besides the path's dense samples [-].
CHECK_SAMPLES = 2000
#: The highest samples round which the check is refined [-].
REFINED = 8


def dense_parameters(knots: np.ndarray) -> np.ndarray:
    """Path parameters for the dense samples of a path: cosine-spaced, and every knot.

    Args:
        knots: (K,) increasing knot parameters from 0 to 1, K >= 2.

    """
    n = max(MIN_SAMPLES, SAMPLES_PER_INTERVAL * (len(knots) - 1) + 1)
    x = np.linspace(0.0, 1.0, n)
    cosine = 0.5 - 0.5 * np.cos(np.pi * x)
    # a knot a hair from a sample would make the finite differences there noise
    spacing = 0.5 * np.pi * np.sin(np.pi * x) / (n - 1)
    apart = np.min(np.abs(cosine[:, None] - knots[None, :]), axis=1) > 0.25 * spacing
    grid = np.union1d(cosine[apart], knots)
    grid[0], grid[-1] = 0.0, 1.0
    return grid


@dataclass(frozen=True, eq=False)
class ClockedPath:
    """A joint path by its clock.

    Attributes:
        path: ``Q(u)``, the joint path at each share of its clock (a quintic spline;
            ``path(u, nu)`` its ``nu``-th derivative).
        length: the clock's total, ``int_0^1 w ds`` [s at unit gain].
        ramp: the envelope's ramp (None: minimum jerk).
        shares: the clock's share at each of the dense path samples [-].
        knots: (K,) the knots' path parameters (distinct) [-].
        knot_clock: (K,) the clock's share at each knot [-].

    """

    path: Any
    length: float
    ramp: float | None
    shares: np.ndarray
    knots: np.ndarray
    knot_clock: np.ndarray

    def state(self, tau: np.ndarray, duration: float) -> tuple[np.ndarray, ...]:
        """Positions, velocities and accelerations at shares ``tau`` of ``duration``.

        Args:
            tau: (M,) shares of the duration, in ``[0, 1]`` [-].
            duration: the motion's duration, > 0 [s].

        Returns:
            (M, nv) positions [rad], velocities [rad/s], accelerations [rad/s^2].

        """
        nu = np.clip(envelope(tau, self.ramp), 0.0, 1.0)
        d1, d2 = envelope(tau, self.ramp, 1) / duration, envelope(tau, self.ramp, 2) / duration**2
        q1, q2 = self.path(nu, 1), self.path(nu, 2)
        return self.path(nu), q1 * d1[:, None], q2 * (d1**2)[:, None] + q1 * d2[:, None]

    def shortest(self, velocity_limits: np.ndarray, acceleration_limits: np.ndarray) -> float:
        """The shortest duration that keeps the limits on the dense samples [s].

        Args:
            velocity_limits: (nv,) [rad/s].
            acceleration_limits: (nv,) [rad/s^2].

        """
        # uniform in time, and at the dense path samples (where the path's features are)
        tau = np.union1d(np.linspace(0.0, 1.0, CHECK_SAMPLES + 1), inverse(self.shares, self.ramp))
        vel, acc = self._ratios(tau, velocity_limits, acceleration_limits)
        # refine round the highest samples: a narrow peak between two of them
        step = float(np.max(np.diff(tau)))
        fine = []
        for ratios in (vel, acc):
            for i in np.argsort(ratios)[-REFINED:]:
                fine.append(np.linspace(tau[i] - step, tau[i] + step, 33))
        near = np.clip(np.concatenate(fine), 0.0, 1.0)
        vel2, acc2 = self._ratios(near, velocity_limits, acceleration_limits)
        return max(float(vel.max()), float(vel2.max()), np.sqrt(max(acc.max(), acc2.max())))

    def _ratios(
        self, tau: np.ndarray, velocity_limits: np.ndarray, acceleration_limits: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Each sample's highest velocity and acceleration share of the limits at T = 1 s."""
        _, v, a = self.state(tau, 1.0)
        return (
            np.max(np.abs(v) / velocity_limits, axis=1),
            np.max(np.abs(a) / acceleration_limits, axis=1),
        )

    def knot_shares(self, params: np.ndarray) -> np.ndarray:
        """The share of the clock run at knots' path parameters (merged knots repeated) [-]."""
        return np.interp(params, self.knots, self.knot_clock)


def clocked(
    spline: Any, grid: np.ndarray, rate: np.ndarray, ramp: float | None, knots: np.ndarray
) -> ClockedPath:
    """The path by the clock of the given rate.

    Args:
        spline: ``q(s)`` over ``[0, 1]``.
        grid: (N,) the dense path parameters (:func:`dense_parameters`).
        rate: (N,) the clock's rate ``w`` there, > 0 but at the ends.
        ramp: the envelope's ramp (None: minimum jerk).
        knots: (K,) the knots' path parameters (distinct, in ``grid``).

    """
    w = np.asarray(rate, float)
    w = np.maximum(w, 1e-12 * float(w.max()) + 1e-300)  # strictly increasing clock
    u = np.concatenate(([0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(grid))))
    length = float(u[-1])
    u /= length
    u[-1] = 1.0
    at_knots = np.interp(knots, grid, u)
    # a least-squares quintic through every dense sample by its clock: smooth whatever the
    # samples' spacing (close at the ends, where the clamped spline stops in s)
    spans = max(MIN_SPANS, SPANS_PER_INTERVAL * (len(knots) - 1))
    inner = np.linspace(0.0, 1.0, spans + 1)[1:-1]
    Q = spline(grid)
    fit = _lsq(u, Q, inner)
    if not np.isfinite(fit.c).all():  # a stretch of clock without samples: knots by the data
        fit = _lsq(u, Q, np.quantile(u, np.linspace(0.0, 1.0, spans + 1)[1:-1]))
    # through the knots exactly (the fit is a micro-radian off): a cubic through its misses
    miss = CubicSpline(at_knots, spline(knots) - fit(at_knots), axis=0)
    return ClockedPath(_Sum(fit, miss), length, ramp, u, np.asarray(knots, float), at_knots)


def _lsq(u: np.ndarray, Q: np.ndarray, inner: np.ndarray) -> Any:
    """The least-squares quintic through the samples ``Q`` at clock ``u``, inner knots given.

    Where the clock barely runs (a hand all but still), uniform knots can leave a span
    without samples (Schoenberg-Whitney fails) and the fit is NaN; its coefficients are then
    not finite, and the caller takes knots at the samples' quantiles instead.
    """
    t = np.concatenate((np.zeros(6), inner, np.ones(6)))
    try:
        return make_lsq_spline(u, Q, t, k=5, axis=0)
    except (ValueError, np.linalg.LinAlgError):
        return _NAN


class _NaN:
    """A fit that failed (its coefficients are NaN)."""

    c = np.array([np.nan])


_NAN = _NaN()


class _Sum:
    """Two splines added (``f(x, nu)``: the ``nu``-th derivative)."""

    def __init__(self, a: Any, b: Any) -> None:
        self.a, self.b = a, b

    def __call__(self, x: np.ndarray, nu: int = 0) -> np.ndarray:
        return self.a(x, nu) + self.b(x, nu)
