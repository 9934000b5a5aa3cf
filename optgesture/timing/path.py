"""Geometric path through joint-space knots, and its time parametrization for TOPP-RA.

The path ``q(s)`` through the knots is a C2 cubic spline (the default) or a shape-preserving
piecewise cubic (PCHIP, C1), with zero derivative at both ends, path parameter ``s`` in
``[0, 1]`` (chord length by default).

toppra is imported lazily: importing it pulls matplotlib in (about one second).
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from optgesture.errors import RetimingError

#: Consecutive knots closer than this fraction of the path length are merged [-].
MERGE_TOLERANCE = 1e-9
#: A path shorter than this (joint-space chord length) is treated as stationary [rad or m].
STATIONARY_LENGTH = 1e-12
#: Extra gridpoint at this fraction of the first/last grid interval from each end [-].
END_REFINEMENT = 1e-3
#: At most this many halvings of the end grid intervals [-].
MAX_HALVINGS = 30


@dataclass(frozen=True, eq=False)
class KnotPath:
    """A spline through de-duplicated knots, with the TOPP-RA grid aligned to the knots.

    Attributes:
        spline: toppra ``SplineInterpolator`` ``q(s)`` over ``[0, 1]``.
        unit_spline: the same spline divided by ``length`` (for TOPP-RA: O(1) coefficients).
        length: joint-space chord length of the path [rad or m].
        gridpoints: (N,) TOPP-RA gridpoints in ``[0, 1]``, containing every knot.
        knot_grid_index: (K,) index in ``gridpoints`` of each input knot (repeated knots share).

    """

    spline: Any
    unit_spline: Any
    length: float
    gridpoints: np.ndarray
    knot_grid_index: np.ndarray


@functools.cache
def toppra_modules() -> tuple[Any, Any, Any]:
    """Import toppra on first use.

    Returns:
        ``(toppra, toppra.algorithm, toppra.constraint)``.

    """
    import toppra
    import toppra.algorithm
    import toppra.constraint

    return toppra, toppra.algorithm, toppra.constraint


def knot_parameters(knots: np.ndarray, knot_params: np.ndarray | None) -> np.ndarray | None:
    """Public path parameter of each knot, normalized to ``[0, 1]``.

    Args:
        knots: (K, nv) joint-space knots [rad or m].
        knot_params: (K,) non-decreasing parameters, or None for chord length.

    Returns:
        (K,) parameters in ``[0, 1]`` (first exactly 0, last exactly 1), equal for merged
        knots; None if the path is stationary (all knots coincide).

    Raises:
        RetimingError: bad ``knot_params``, or distinct knots sharing a parameter.

    """
    chords = np.linalg.norm(np.diff(knots, axis=0), axis=1)
    length = float(chords.sum())
    if length <= STATIONARY_LENGTH:
        return None
    same = chords <= MERGE_TOLERANCE * length
    if knot_params is None:
        params = np.concatenate(([0.0], np.cumsum(np.where(same, 0.0, chords))))
    else:
        params = np.asarray(knot_params, dtype=float)
        if params.shape != (knots.shape[0],):
            raise RetimingError(
                f"knot_params must have shape ({knots.shape[0]},), got {params.shape}"
            )
        if not np.all(np.isfinite(params)):
            raise RetimingError("knot_params contain non-finite values")
        steps = np.diff(params)
        if np.any(steps < 0.0) or params[-1] <= params[0]:
            raise RetimingError("knot_params must be non-decreasing and not all equal")
        if np.any((steps == 0.0) & ~same):
            raise RetimingError("knot_params repeat a value for two distinct knots")
        params = params - params[0]
        for i in np.flatnonzero(same):  # merged knots share the first one's parameter
            params[i + 1] = params[i]
    params = params / params[-1]
    params[-1] = 1.0
    return params


INTERPOLATIONS = ("cubic", "pchip")


def joint_spline(ss: np.ndarray, knots: np.ndarray, kind: str) -> Any:
    """The scipy spline ``q(s)`` through distinct knots, ``q'(s) = 0`` at both ends.

    ``pchip``: piecewise cubic Hermite with Fritsch-Carlson slopes (and zero end slopes, which
    keep their conditions), C1. Between two knots each joint stays within the two knots'
    values, so knots inside the joint limits give a path inside them, and the hands do not
    swing out between knots. ``cubic``: the C2 clamped cubic spline, which can overshoot.

    Args:
        ss: (K,) increasing path parameters of the knots, K >= 2.
        knots: (K, nv) knots [rad or m].
        kind: ``cubic`` or ``pchip``.

    Returns:
        A scipy piecewise polynomial (``spline(s, nu)`` gives the ``nu``-th derivative).

    """
    from scipy.interpolate import CubicHermiteSpline, CubicSpline, PchipInterpolator

    if kind == "pchip" and len(ss) > 2:
        slopes = PchipInterpolator(ss, knots, axis=0)(ss, 1)
        slopes[0] = 0.0
        slopes[-1] = 0.0
        return CubicHermiteSpline(ss, knots, slopes, axis=0)
    return CubicSpline(ss, knots, bc_type="clamped", axis=0)


def _interpolator(ss: np.ndarray, knots: np.ndarray, kind: str) -> Any:
    """A toppra geometric path through knots: :func:`joint_spline` (shape-preserving or C2)."""
    toppra, _, _ = toppra_modules()
    path = toppra.SplineInterpolator(ss, knots, bc_type="clamped")
    if kind == "pchip" and len(ss) > 2:
        spline = joint_spline(ss, knots, kind)
        path.cspl, path.cspld, path.cspldd = spline, spline.derivative(), spline.derivative(2)
    return path


def build_path(
    knots: np.ndarray,
    params: np.ndarray,
    n_grid: int,
    ramp_fraction: float,
    interpolation: str = "cubic",
    refine_ends: bool = True,
) -> KnotPath:
    """Spline through the distinct knots and a knot-aligned, near-uniform TOPP-RA grid.

    Each knot interval gets ``max(2, ceil(length * n_grid))`` equal grid intervals. The first
    and last grid intervals are further split geometrically (halving) down to
    ``ramp_fraction / 4`` and then ``END_REFINEMENT`` of the end interval: the clamped spline has
    ``q'(s) = 0`` at the ends, so the rest-to-rest condition ``ds/dt = 0`` costs nothing in
    joint space, but with a coarse first interval toppra's constant ``d2s/dt2`` start would be
    slow (about 3 % longer trajectories), and a speed-up phase shorter than one grid interval
    (long path, high accelerations) would not be resolved.

    Args:
        knots: (K, nv) knots [rad or m].
        params: (K,) parameters from :func:`knot_parameters`.
        n_grid: target number of grid intervals over the whole path.
        ramp_fraction: estimated fraction of the path covered while speeding up from rest [-].
        interpolation: ``cubic`` (C2 spline) or ``pchip`` (shape-preserving, C1).
        refine_ends: split the end grid intervals as above; False keeps the near-uniform
            grid (the fallback where TOPP-RA fails on the refined ends).

    Returns:
        The :class:`KnotPath`.

    """
    distinct = np.concatenate(([True], np.diff(params) > 0.0))
    ss = params[distinct]
    spline = _interpolator(ss, knots[distinct], interpolation)
    length = float(np.linalg.norm(np.diff(knots, axis=0), axis=1).sum())
    unit = _interpolator(ss, knots[distinct] / length, interpolation)
    counts = np.maximum(2, np.ceil(np.diff(ss) * n_grid).astype(int))
    pieces = [np.linspace(a, b, m + 1)[1:] for a, b, m in zip(ss[:-1], ss[1:], counts, strict=True)]
    full = np.concatenate([np.zeros(1), *pieces])
    full[-1] = 1.0
    head = tail = np.zeros(0)
    if refine_ends:
        head = full[1] * _end_fractions(full[1], ramp_fraction)
        tail = 1.0 - (1.0 - full[-2]) * _end_fractions(1.0 - full[-2], ramp_fraction)[::-1]
    grid = np.concatenate((full[:1], head, full[1:-1], tail, full[-1:]))
    index = np.concatenate(([0], np.cumsum(counts)))  # index of each distinct knot in ``full``
    index[1:] += head.size
    index[-1] = grid.size - 1
    knot_grid_index = index[np.cumsum(distinct) - 1]
    return KnotPath(spline, unit, length, grid, knot_grid_index)


def _end_fractions(h: float, ramp_fraction: float) -> np.ndarray:
    """Increasing fractions of an end grid interval ``h`` where extra points go [-]."""
    n_halvings = 0
    if 0.0 < ramp_fraction < h:
        n_halvings = min(MAX_HALVINGS, math.ceil(math.log2(4.0 * h / ramp_fraction)))
    halvings = 0.5 ** np.arange(n_halvings, 0, -1)
    return np.concatenate(([END_REFINEMENT * 0.5**n_halvings], halvings))


def grid_times(gridpoints: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """Time at each gridpoint of a constant-path-acceleration parametrization.

    Same formula as toppra's ``ParametrizeConstAccel``: ``dt_i = 2 ds_i / (sd_i + sd_{i+1})``.

    Args:
        gridpoints: (N,) path positions [-].
        sd: (N,) path velocities at the gridpoints [1/s].

    Returns:
        (N,) times [s], starting at 0.

    """
    with np.errstate(divide="ignore", invalid="ignore"):
        dt = 2.0 * np.diff(gridpoints) / (sd[:-1] + sd[1:])
    if not np.all(np.isfinite(dt)):
        raise RetimingError("TOPP-RA returned a zero path velocity inside the path")
    return np.concatenate(([0.0], np.cumsum(dt)))


def joint_limit_constraints(vlim: np.ndarray, alim: np.ndarray) -> list[Any]:
    """Toppra joint velocity and acceleration constraints with symmetric limits.

    Copies of cached prototypes with the limits replaced: toppra's constructors format a
    per-joint description string, which costs about 1.5 ms per constraint for 14 joints.

    Args:
        vlim: (nv,) velocity limits [rad/s or m/s].
        alim: (nv,) acceleration limits [rad/s^2 or m/s^2].

    Returns:
        ``[JointVelocityConstraint, JointAccelerationConstraint]``.

    """
    proto_vel, proto_acc = _prototype_constraints(vlim.shape[0])
    vel = copy.copy(proto_vel)
    vel.vlim = np.stack((-vlim, vlim), axis=1)
    vel._format_string = f"    Velocity limit: {vlim.tolist()}\n"
    acc = copy.copy(proto_acc)
    acc.alim = np.stack((-alim, alim), axis=1)
    acc._format_string = f"    Acceleration limit: {alim.tolist()}\n"
    return [vel, acc]


@functools.cache
def _prototype_constraints(nv: int) -> tuple[Any, Any]:
    _, _, constraint = toppra_modules()
    ones = np.ones(nv)
    return constraint.JointVelocityConstraint(ones), constraint.JointAccelerationConstraint(ones)


def make_trajectory(spline: Any, gridpoints: np.ndarray, sd: np.ndarray) -> Any:
    """Build the time trajectory (a toppra ``ParametrizeConstAccel``, vectorized).

    Args:
        spline: the geometric path.
        gridpoints: (N,) path positions [-].
        sd: (N,) non-negative path velocities [1/s].

    Returns:
        Callable ``traj(t, order)`` with ``duration`` [s].

    """
    return _const_accel_class()(spline, gridpoints, np.maximum(sd, 0.0))


@functools.cache
def _const_accel_class() -> type:
    toppra_modules()
    from toppra.parametrizer import ParametrizeConstAccel

    class VectorizedConstAccel(ParametrizeConstAccel):
        """toppra's constant-acceleration parametrization with a vectorized ``_eval_params``.

        Same formulas as the parent (which loops in Python over the samples, ~7 us each).
        """

        def _eval_params(self, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
            ts = np.asarray(ts, dtype=float)
            idx = np.searchsorted(self._ts, ts, side="right") - 1
            idx = np.clip(idx, 0, len(self._us) - 1)
            dt = ts - self._ts[idx]
            us = self._us[idx]
            v0 = self._velocities[idx]
            ss = self._ss[idx] + dt * v0 + 0.5 * dt**2 * us
            return np.minimum(ss, self._ss[-1]), v0 + dt * us, us

    return VectorizedConstAccel
