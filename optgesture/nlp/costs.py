"""The cost terms of the gesture NLP, each a function of the shared symbols.

:data:`COSTS` lists them in the order the objective adds them: tracking, orientation,
velocity, acceleration, rest, image plane, phase guide. A term absent from a structure (the
orientation with ``orientation: none``, the image plane without viewers) is None.
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca
import numpy as np

from optgesture.nlp.terms import Context, CostTerm


def _orientation_error(R: ca.SX, target: ca.SX, axis: np.ndarray, mode: str) -> ca.SX:
    """Orientation cost of one goal: 1 - cos(axis angle) or 3 - trace(R_goal^T R)."""
    if mode == "axis":
        return 1.0 - ca.dot(R @ ca.DM(axis), target)
    tgt = ca.reshape(target, 3, 3)
    return 3.0 - ca.trace(tgt.T @ R)


def tracking(ctx: Context) -> CostTerm:
    """Each hand at its goal positions: the mean squared distance [m^2]."""
    n, P_pos = ctx.structure.n_effectors, ctx.params["positions"]
    err: ca.SX | float = 0
    for m, k in enumerate(ctx.structure.knot_of_tuple):
        for e in range(n):
            d = ctx.knot_hands[k][2 * e] - P_pos[:, m * n + e]
            err += ca.dot(d, d)
    return CostTerm("tracking", (ctx.weight("position"),), (err,), ctx.structure.n_tuples * n)


def orientation(ctx: Context) -> CostTerm | None:
    """Each hand's approach axis (or rotation) at its goals: the mean error (none: None)."""
    mode, n = ctx.structure.orientation, ctx.structure.n_effectors
    if mode == "none":
        return None
    P_ori = ctx.params["orientations"]
    err: ca.SX | float = 0
    for m, k in enumerate(ctx.structure.knot_of_tuple):
        for e in range(n):
            R = ctx.knot_hands[k][2 * e + 1]
            err += _orientation_error(R, P_ori[:, m * n + e], ctx.robot.approach_axes[e], mode)
    weight = ctx.weight("orientation")
    return CostTerm("orientation", (weight,), (err,), ctx.structure.n_tuples * n)


def velocity(ctx: Context) -> CostTerm | None:
    """The joints' steps between knots: their mean squared sum [rad^2] (one knot: None)."""
    K, X = ctx.structure.knots, ctx.angles
    if K <= 1:
        return None
    dX = X[:, 1:] - X[:, :-1]
    return CostTerm("velocity", (ctx.weight("velocity"),), (ca.sumsqr(dX),), K - 1)


def acceleration(ctx: Context) -> CostTerm | None:
    """The joints' second differences: their mean squared sum [rad^2] (two knots: None)."""
    K, X = ctx.structure.knots, ctx.angles
    if K <= 2:
        return None
    ddX = X[:, 2:] - 2 * X[:, 1:-1] + X[:, :-2]
    return CostTerm("acceleration", (ctx.weight("acceleration"),), (ca.sumsqr(ddX),), K - 2)


def rest(ctx: Context) -> CostTerm:
    """The knots' distance from the rest posture: the mean squared sum [rad^2]."""
    K, X = ctx.structure.knots, ctx.angles
    away = ca.sumsqr(X - ca.repmat(ctx.params["rest"], 1, K))
    return CostTerm("rest", (ctx.weight("rest"),), (away,), K)


def image_plane(ctx: Context) -> CostTerm | None:
    """The viewers' image planes: goal and mid-knot chord errors across the lines of sight.

    :mod:`optgesture.legibility.cost`; the projectors and the chord points are parameters.
    """
    s = ctx.structure
    if not s.image_plane:
        return None
    K, n, p = s.knots, s.n_effectors, ctx.params
    n_goals = s.n_tuples * n
    img: ca.SX | float = 0
    chord: ca.SX | float = 0
    for m, k in enumerate(s.knot_of_tuple):
        for e in range(n):
            d = ctx.knot_hands[k][2 * e] - p["positions"][:, m * n + e]
            Q = ca.reshape(p["image_goal_projectors"][:, m * n + e], 3, 3)
            img += ca.dot(d, Q @ d) / n_goals
    for k in range(K - 1 if s.image_chords else 0):
        for e in range(n):
            d = ctx.mid_hands[k][2 * e] - p["image_mid_targets"][:, k * n + e]
            Q = ca.reshape(p["image_mid_projectors"][:, k * n + e], 3, 3)
            chord += ca.dot(d, Q @ d) / ((K - 1) * n)
    w = p["image_weights"]
    return CostTerm("image_plane", (w[0], w[1]), (img, chord))


def phase_guide(ctx: Context) -> CostTerm | None:
    """The phases' guide: the mean squared distance to its points [m^2] (no guide: None).

    Each free phase knot, and the hand half-way between consecutive knots, is pulled to its
    point (:class:`optgesture.nlp.transitions.PhaseGuide`); not the chords that join the stroke.
    """
    s, X = ctx.structure, ctx.angles
    if not s.phase_guide:
        return None
    n, G = s.n_effectors, 2 * s.phase_guide
    points = ctx.params["guide_points"]
    guide: ca.SX | float = 0
    last = s.knot_of_tuple[-1]
    for phase in range(2):
        for j in range(G):
            if phase == 0:  # chord (0, 1), knot 1, chord (1, 2), ..., knot P
                k, at_knot = j // 2, j % 2 == 1
            else:  # knot last + 1, chord (last + 1, last + 2), ..., chord to rest
                k, at_knot = last + (j + 1) // 2, j % 2 == 0
            out = ctx.knot_hands[k + 1] if at_knot else ctx.fk(0.5 * (X[:, k] + X[:, k + 1]))
            for e in range(n):
                d = out[2 * e] - points[:, (phase * G + j) * n + e]
                guide += ca.dot(d, d)
    return CostTerm("phase_guide", (ctx.params["guide_weight"],), (guide,), 2 * G * n)


#: The cost terms in the order the objective adds them.
COSTS: tuple[Callable[[Context], CostTerm | None], ...] = (
    tracking,
    orientation,
    velocity,
    acceleration,
    rest,
    image_plane,
    phase_guide,
)
