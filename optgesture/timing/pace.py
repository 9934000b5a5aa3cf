"""A piece of the human profile's joint path and its clock: the hands' pace, or the joints'.

Along a stroke piece the clock is the hands' two-thirds power law (:func:`hands_rate`: their
speed ``kappa^(-1/3)``, the curvature clipped to :data:`CURVATURE_RANGE` over the stroke's size
and smoothed over :data:`SMOOTHING` of a knot interval), unless the joints would race to keep
it (:data:`JOINT_PACE`); its gain varies along the piece (:data:`GAIN`,
:mod:`optgesture.timing.gain`). A preparation or a retraction, or hands that stay, take the
joints' arc length in their limits.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.ndimage import gaussian_filter1d

from optgesture.timing.clock import ClockedPath, clocked, dense_parameters
from optgesture.timing.gain import hands_smoothness, soft_maximum, varying_gain
from optgesture.timing.path import joint_spline, knot_parameters

#: Exponent of the curvature in the hands' pace: v = k kappa^(-1/3) [-].
POWER_LAW = 1.0 / 3.0
#: The curvature is clipped to this range, times 1 / the stroke's size [-].
CURVATURE_RANGE = (1.0, 20.0)
#: Where the joints move faster than this share of their mean pace over the piece (against
#: the hands' power-law pace), the joints' pace sets the time (a smooth maximum, exponent
#: SOFT_MAX): along the PR2's traced box, whose forearms roll unevenly (0.35 rad on the first
#: of five equal steps of an edge, 0.03 on the third), the stroke 8.7 -> 8.1 s at comfort 0.5;
#: the ball's 6.3 -> 6.4 s, the ellipse's exponent -0.325 -> -0.304.
JOINT_PACE = 0.7
SOFT_MAX = 8.0
#: The varying gain's piece may take at most this many times the one tempo's [-].
GAIN_WORST = 2.0
#: Gaussian smoothing of the log curvature (a cubic spline's has kinks at the knots), its
#: sigma a share of a knot interval [-].
SMOOTHING = 0.3
#: Whether the gain varies along the stroke, as high as the limits allow locally
#: (:mod:`optgesture.timing.gain`), or is one tempo for the whole stroke.
GAIN = True

Hands = Callable[[np.ndarray], np.ndarray]


def hands_rate(
    spline, params: np.ndarray, knots_s: np.ndarray, hands: Hands, drawing: np.ndarray, size: float
) -> np.ndarray | None:
    """The power-law clock's rate at ``params``: mean over the drawing hands of |p'| kappa^(1/3).

    None when the hands do not move (the joints alone do: a wrist turning in place).
    """
    P = hands(spline(params))
    d1 = np.gradient(P, params, axis=0, edge_order=2)
    d2 = np.gradient(d1, params, axis=0, edge_order=2)
    speed = np.linalg.norm(d1, axis=2)
    if float(speed.max()) <= 1e-9:
        return None
    kappa = np.linalg.norm(np.cross(d1, d2), axis=2) / np.maximum(speed, 1e-12) ** 3
    lo, hi = CURVATURE_RANGE
    kappa = np.clip(np.nan_to_num(kappa, nan=hi / size), lo / size, hi / size)
    sigma = SMOOTHING * (len(params) - 1) / (len(knots_s) - 1)
    kappa = np.exp(gaussian_filter1d(np.log(kappa), sigma, axis=0, mode="nearest"))
    j = np.clip(np.searchsorted(knots_s, params, side="right") - 1, 0, len(knots_s) - 2)
    draws = drawing[j] & drawing[j + 1]  # a hand draws between two knots it draws at
    draws[~draws.any(axis=1)] = True
    return (speed * kappa**POWER_LAW * draws).sum(axis=1) / draws.sum(axis=1)


def piece_path(  # 8 parameters: the knots and their interpolation, the hands that set
    # the pace, the ramp, the limits
    X: np.ndarray,
    interpolation: str,
    hands: Hands,
    drawing: np.ndarray | None,
    size: float,
    ramp: float | None,
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
) -> tuple[ClockedPath | None, np.ndarray]:
    """A piece's clocked path and its knots' parameters; (None, zeros) if it does not move."""
    params = knot_parameters(X, None)
    if params is None:
        return None, np.zeros(len(X))
    distinct = np.concatenate(([True], np.diff(params) > 0.0))
    ss = params[distinct]
    spline = joint_spline(ss, X[distinct], interpolation)
    grid = dense_parameters(ss)
    joints = np.linalg.norm(spline(grid, 1) / velocity_limits, axis=1)  # in their limits
    w = None
    if drawing is not None:  # a stroke piece: the power law, unless the joints would race
        w = hands_rate(spline, grid, ss, hands, drawing[distinct], size)
        if w is not None:
            mean = float(np.trapezoid(w, grid)) / max(float(np.trapezoid(joints, grid)), 1e-300)
            w = soft_maximum(w, JOINT_PACE * mean * joints, SOFT_MAX)
            if GAIN:
                score = hands_smoothness(hands, drawing[distinct])
                path = varying_gain(
                    spline, grid, w, ramp, ss, velocity_limits, acceleration_limits, score
                )
                tempo = clocked(spline, grid, w, ramp, ss)
                # the varying gain saves time; where it costs far more (a clock all but
                # stopped on a stretch: the hoop's piece of 1e34 s), the one tempo is kept, at
                # its own limits as the varying gain's pieces are
                one = tempo.shortest(velocity_limits, acceleration_limits)
                if np.isfinite(path.length) and path.length <= GAIN_WORST * one:
                    return path, params
                return clocked(spline, grid, w * one / tempo.length, ramp, ss), params
    if w is None:  # a phase, or hands that stay (to 1 nm): the joints' arc length
        w = joints
    return clocked(spline, grid, w, ramp, ss), params


def extent(hands: Hands, X: np.ndarray) -> float:
    """The largest extent of a hand's positions at the knots ``X`` [m] (1 m if none)."""
    P = hands(X)
    size = float(np.linalg.norm(np.ptp(P, axis=0), axis=1).max())
    return size if size > 1e-6 else 1.0
