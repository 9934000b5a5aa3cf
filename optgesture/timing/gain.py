"""The power law's gain, varying slowly along a stroke: as high as the limits allow locally.

At one gain ``k`` for a whole stroke (``v = k kappa^(-1/3)``), ``k`` is set by the stroke's
tightest spot, where a joint reaches its velocity or acceleration limit, and every other
spot moves slower than it could: the PR2's ball took 1.75x TOPP-RA's time-optimal stroke at
the same limits, where a smooth rest-to-rest profile needs about 1.2x a bang-bang one.
People change their gain between the segments of a drawing (the isochrony of segments,
Viviani and Flash 1995) and keep the power law within each; so does this.

The stroke piece's clock (:mod:`optgesture.timing.clock`: ``w(s) ds`` the time on ``ds`` at
unit gain) is multiplied by ``1 / k(s)``. Each dense sample of the clocked path, reached at
the share ``tau`` of the duration, needs the duration
``T(u) = max_j max(|Q'_j nu'| / v_j, sqrt(|Q''_j nu'^2 + Q'_j nu''| / a_j))`` to keep the
limits (``nu`` the envelope, its ramps included); the closed-form scale takes the largest.
Where ``T(u)`` is high, more of the clock goes there: the clock is multiplied by a smooth
maximum of ``T`` (in ``log T``, a running maximum over :data:`WIDTH` of the clock, then a
Gaussian of sigma :data:`SIGMA`), at most :data:`RANGE` apart over the piece, repeated
:data:`ITERATIONS` times as the clocked path changes with its clock. A smooth function of
the clock, the gain keeps the accelerations continuous; the power law holds where it is
nearly constant. On the PR2 at comfort 0.5 (of its former 3 / 4 rad/s^2) the ball's stroke
took 6.41 -> 4.73 s (TOPP-RA 3.65 s), the traced box 8.10 -> 6.66 s, the torus 13.1 ->
10.9 s; at comfort 1, 4.53 -> 3.34 s (TOPP-RA 2.58 s).

A varying gain speeds the hands up and slows them down along a stroke, which a spectral
arc length reads as several movements: the variation is taken to the first power of
:data:`BLENDS` whose hands' SPARC (:func:`optgesture.timing.smoothness.sparc`) stays at least
:data:`MIN_SPARC`, or the one tempo's where that is lower (iCub's ball and the PR2's cone,
at -1.98 with one tempo, keep it).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.ndimage import gaussian_filter1d, maximum_filter1d

from optgesture.timing.clock import ClockedPath, clocked
from optgesture.timing.minjerk import inverse
from optgesture.timing.smoothness import SPARC_CUTOFF, sparc

#: Width of the running maximum of the local need, a share of the stroke piece's clock (0.05:
#: the ball 7.3 s, the clock bending too fast; 0.2: 5.2 s) [-].
WIDTH = 0.1
#: Passes of the gain (the clocked path changes with its clock) [-].
ITERATIONS = 6
#: The local need is floored at this share of its highest (the ends, at rest, need none) [-].
FLOOR = 0.1
#: The gain's highest over its lowest along a piece, at most [-].
RANGE = 2.0
#: Exponent of the smooth maximum that keeps the gain in its range [-].
SOFT = 8.0
#: The Gaussian's sigma after the running maximum, a share of the clock [-].
SIGMA = 0.025
#: The gain's variation is taken to the first of these powers whose hands' speed keeps a
#: SPARC of at least MIN_SPARC (issue 17's -2.0, and a margin for the metric's own
#: sampling of the drawn runs); 0 is one tempo [-].
BLENDS = (1.0, 0.75, 0.5, 0.25, 0.0)
MIN_SPARC = -1.95
#: Rate the guard samples the hands at [Hz]: 2.5x the Nyquist rate of SPARC's cutoff (the
#: hands' forward kinematics took half the gain's time at the metric's 200 Hz).
GUARD_RATE = 5.0 * SPARC_CUTOFF
#: The most samples the guard takes of a piece (a piece of hours, its clock all but stopped) [-].
GUARD_SAMPLES = 100_001
#: Uniform samples of the clock the local pace is smoothed on [-].
SAMPLES = 1001


def local_pace(
    path: ClockedPath, velocity_limits: np.ndarray, acceleration_limits: np.ndarray
) -> np.ndarray:
    """The duration each of the path's dense samples needs to keep the limits [s].

    Args:
        path: the clocked path (its envelope included).
        velocity_limits: (nv,) [rad/s].
        acceleration_limits: (nv,) [rad/s^2].

    Returns:
        (N,) at ``path.shares``: ``max_j max(|Q'_j nu'| / v_j, sqrt(|Q''_j nu'^2 + Q'_j nu''|
        / a_j))``, ``nu`` the envelope at the share of the duration that reaches the sample.

    """
    tau = inverse(path.shares, path.ramp)
    _, vel, acc = path.state(tau, 1.0)
    return np.maximum(
        np.max(np.abs(vel) / velocity_limits, axis=1),
        np.sqrt(np.max(np.abs(acc) / acceleration_limits, axis=1)),
    )


def smooth_maximum(pace: np.ndarray, shares: np.ndarray, width: float | None = None) -> np.ndarray:
    """A slowly varying bound of ``pace`` over the clock's ``shares`` (log domain) [-].

    Args:
        pace: (N,) positive values at ``shares``.
        shares: (N,) increasing shares of the clock from 0 to 1.
        width: the running maximum's width, a share of the clock [-] (None: :data:`WIDTH`).

    """
    width = WIDTH if width is None else width
    grid = np.linspace(0.0, 1.0, SAMPLES)
    lp = np.interp(grid, shares, np.log(np.maximum(pace, 1e-300)))
    size = max(1, int(round(width * (SAMPLES - 1))))
    lp = maximum_filter1d(lp, size=size, mode="nearest")
    lp = gaussian_filter1d(lp, SIGMA * (SAMPLES - 1), mode="nearest")
    return np.exp(np.interp(shares, grid, lp))


def soft_maximum(a: np.ndarray, b: np.ndarray | float, power: float) -> np.ndarray:
    """``(a^p + b^p)^(1/p)`` elementwise, scaled by the larger so that no power overflows."""
    top = np.maximum(np.maximum(a, b), 1e-300)
    return top * ((a / top) ** power + (b / top) ** power) ** (1.0 / power)


def _bounded(w: np.ndarray, rate: np.ndarray) -> np.ndarray:
    """The clock ``w``, its gain over the power law's ``rate`` at most :data:`RANGE` x its lowest.

    A smooth maximum of the clock and its bound (exponent :data:`SOFT`).
    """
    slow = w / np.maximum(rate, 1e-300)  # 1 / the gain
    bound = float(slow.max()) / RANGE
    return rate * soft_maximum(slow, bound, SOFT)


def hands_smoothness(
    hands: Callable[[np.ndarray], np.ndarray], drawing: np.ndarray
) -> Callable[[ClockedPath, float], float]:
    """The lowest SPARC of the drawing hands' speed along a clocked path of a duration [s].

    Args:
        hands: the hands' positions (N, n, 3) [m] at joint angles (N, nv).
        drawing: (K, n) whether each hand draws at each knot of the piece.

    """
    which = drawing.any(axis=0) if drawing.any() else np.ones(drawing.shape[1], bool)

    def score(path: ClockedPath, duration: float) -> float:
        if not np.isfinite(duration) or duration <= 0.0:
            return -np.inf  # no smoothness to speak of: the one tempo's is taken
        n = int(min(GUARD_SAMPLES, max(3, np.ceil(duration * GUARD_RATE) + 1)))
        P = hands(path.state(np.linspace(0.0, 1.0, n), duration)[0])[:, which]
        speed = np.linalg.norm(np.gradient(P, duration / (n - 1), axis=0), axis=2)
        return min(sparc(v, (n - 1) / duration) for v in speed.T)

    return score


def varying_gain(  # 8 parameters: clock.clocked's five, the limits and the smoothness guard
    spline: Any,
    grid: np.ndarray,
    rate: np.ndarray,
    ramp: float | None,
    knots: np.ndarray,
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    smoothness: Callable[[ClockedPath, float], float] | None = None,
) -> ClockedPath:
    """The path clocked by ``rate`` over a gain as high as the limits allow locally.

    Args:
        spline: ``q(s)`` over ``[0, 1]``.
        grid: (N,) the dense path parameters.
        rate: (N,) the clock's rate at unit gain there (the power law's).
        ramp: the envelope's ramp.
        knots: (K,) the knots' path parameters (distinct, in ``grid``).
        velocity_limits: (nv,) [rad/s].
        acceleration_limits: (nv,) [rad/s^2].
        smoothness: the SPARC of the hands' speed along a clocked path lasting a duration
            [s], or None: the gain varies fully.

    Returns:
        The clocked path, its clock's length the piece's shortest duration [s]: the gain's
        variation taken to the power of the first of :data:`BLENDS` whose SPARC is at least
        :data:`MIN_SPARC` (or the one tempo's, if lower).

    """
    rate = np.asarray(rate, float)
    w = rate
    path = clocked(spline, grid, w, ramp, knots)
    for _ in range(ITERATIONS):
        need = local_pace(path, velocity_limits, acceleration_limits)
        need = np.maximum(need, FLOOR * float(need.max()))
        w = _bounded(w * smooth_maximum(need, path.shares), rate)
        path = clocked(spline, grid, w, ramp, knots)
    slow = w / np.maximum(rate, 1e-300)
    floor = None
    for blend in BLENDS:
        path = clocked(spline, grid, rate * slow**blend, ramp, knots)
        shortest = path.shortest(velocity_limits, acceleration_limits)
        if smoothness is None or blend == 0.0:
            break
        if floor is None:  # the one tempo's, the least asked for
            tempo = clocked(spline, grid, rate, ramp, knots)
            floor = min(
                MIN_SPARC, smoothness(tempo, tempo.shortest(velocity_limits, acceleration_limits))
            )
        if smoothness(path, shortest) >= floor:
            break
    # the clock's length the piece's shortest duration: every piece at its own limits
    return clocked(spline, grid, rate * slow**blend * shortest / path.length, ramp, knots)
