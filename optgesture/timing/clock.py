"""A joint path timed by a clock and an envelope, within velocity and acceleration limits.

The path ``q(s)`` is the spline through the knots (:func:`optgesture.timing.path.joint_spline`,
``s`` in ``[0, 1]``). Its *clock* is the time a motion at unit gain spends on it: ``w(s) ds``
the time on ``ds`` (for the two-thirds power law, the hand's arc length over its speed
``kappa^(-1/3)``; for a point-to-point phase, the hand's arc length), so the clock's share run
by ``s`` is ``u(s) = int_0^s w / int_0^1 w``. An envelope ``nu`` (:mod:`optgesture.timing.
minjerk`) says how much of the clock has run at each share of the duration ``T``:
``q(t) = q(S(nu(t / T)))``, with ``S`` the inverse of ``u`` (a quintic spline, so the
accelerations are continuous).

Velocities scale with ``1 / T`` and accelerations with ``1 / T^2``, so the shortest ``T`` within
the limits is closed form on the dense samples (:meth:`ClockedPath.shortest`).

The clamped spline stops in ``s`` at its ends (``q'(0) = 0``), where the clock's rate would
vanish and ``S`` would not be smooth; the rate is kept above :data:`FLOOR` of its median, so
the hands ease out of a stop with the spline's own start (within the envelope's ramp).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.interpolate import make_interp_spline

from optgesture.timing.minjerk import envelope

#: The clock's rate is kept above this share of its median (the clamped spline's ends) [-].
FLOOR = 0.05
#: Samples of the dense limit check per unit of the envelope [-].
CHECK_SAMPLES = 2000


@dataclass(frozen=True, eq=False)
class ClockedPath:
    """A joint path with its clock.

    Attributes:
        spline: ``q(s)``, a scipy spline (``spline(s, nu)``: the ``nu``-th derivative).
        inverse: ``S(u)``, the path parameter at each share of the clock (quintic spline).
        length: the clock's total, ``int_0^1 w ds`` [s at unit gain].
        ramp: the envelope's ramp (None: minimum jerk).

    """

    spline: Any
    inverse: Any
    length: float
    ramp: float | None

    def state(self, tau: np.ndarray, duration: float) -> tuple[np.ndarray, ...]:
        """Positions, velocities and accelerations at shares ``tau`` of ``duration``.

        Args:
            tau: (M,) shares of the duration, in ``[0, 1]`` [-].
            duration: the motion's duration, > 0 [s].

        Returns:
            (M, nv) positions [rad], velocities [rad/s], accelerations [rad/s^2].

        """
        nu = envelope(tau, self.ramp)
        d1, d2 = envelope(tau, self.ramp, 1) / duration, envelope(tau, self.ramp, 2) / duration**2
        s = np.clip(self.inverse(nu), 0.0, 1.0)
        s1, s2 = self.inverse(nu, 1), self.inverse(nu, 2)
        sd, sdd = s1 * d1, s2 * d1**2 + s1 * d2
        q1, q2 = self.spline(s, 1), self.spline(s, 2)
        return self.spline(s), q1 * sd[:, None], q2 * (sd**2)[:, None] + q1 * sdd[:, None]

    def shortest(self, velocity_limits: np.ndarray, acceleration_limits: np.ndarray) -> float:
        """The shortest duration that keeps the limits on the dense samples [s].

        Args:
            velocity_limits: (nv,) [rad/s].
            acceleration_limits: (nv,) [rad/s^2].

        """
        tau = np.linspace(0.0, 1.0, CHECK_SAMPLES + 1)
        _, v, a = self.state(tau, 1.0)
        vel = float(np.max(np.abs(v) / velocity_limits))
        acc = float(np.max(np.abs(a) / acceleration_limits))
        return max(vel, np.sqrt(acc))

    def knot_shares(self, params: np.ndarray) -> np.ndarray:
        """The share of the clock run at each path parameter (the knots') [-]."""
        grid = np.linspace(0.0, 1.0, 4097)
        target = np.asarray(params, float)
        u = np.interp(target, self.inverse(grid), grid)
        for _ in range(3):  # Newton on S(u) = s (S' > 0: the clock's rate is kept positive)
            u = np.clip(u - (self.inverse(u) - target) / self.inverse(u, 1), 0.0, 1.0)
        return u


def clocked(spline: Any, params: np.ndarray, rate: np.ndarray, ramp: float | None) -> ClockedPath:
    """The path with the clock of the given rate.

    Args:
        spline: ``q(s)`` over ``[0, 1]``.
        params: (N,) uniform path parameters from 0 to 1, N >= 6.
        rate: (N,) the clock's rate ``w`` at ``params``, >= 0, not all zero.
        ramp: the envelope's ramp (None: minimum jerk).

    """
    w = np.asarray(rate, float)
    w = np.sqrt(w**2 + (FLOOR * float(np.median(w))) ** 2 + 1e-300)
    steps = 0.5 * (w[1:] + w[:-1]) * np.diff(params)
    u = np.concatenate(([0.0], np.cumsum(steps)))
    length = float(u[-1])
    u /= length
    u[-1] = 1.0
    return ClockedPath(spline, make_interp_spline(u, params, k=5), length, ramp)
