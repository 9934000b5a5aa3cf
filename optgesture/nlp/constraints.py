"""The constraint terms of the gesture NLP, each a named block of the constraint vector.

:data:`CONSTRAINTS` lists them in the vector's order: the hands' separation, the joint steps
between knots, the linearized collision slots. Each block is present in every structure (of
zero rows where the structure has none), so a solve gives the bounds of those it sets by name
(:meth:`optgesture.nlp.problem.Transcription.constraint_bounds`).
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca
import numpy as np

from optgesture.nlp.terms import ConstraintTerm, Context


def separation(ctx: Context) -> ConstraintTerm:
    """Every pair of hands at least ``min_distance`` apart: ``|p_a - p_b|^2 - d^2 >= 0``.

    At the knots, and with ``midpoints`` half-way between them (angles averaged: the spline
    through the knots passes close to that mid-point, and verification re-checks densely).
    The block is (pairs, points): the pairs of each point in turn.
    """
    n, dmin = ctx.structure.n_effectors, ctx.params["min_distance"]
    points = list(ctx.knot_hands)
    if n > 1 and ctx.structure.midpoints:
        points += ctx.mid_hands
    rows = []
    for out in points:
        for a in range(n):
            for b in range(a + 1, n):
                d = out[2 * a] - out[2 * b]
                rows.append(ca.dot(d, d) - dmin**2)
    shape = (n * (n - 1) // 2, len(points))
    return ConstraintTerm("separation", shape, ca.vertcat(*rows), 0.0, np.inf)


def steps(ctx: Context) -> ConstraintTerm:
    """Each joint's step between consecutive knots, (nv, K-1), bounded by each solve.

    The step limits time the stroke; zero rows without ``step_limits``.
    """
    X, nv, K = ctx.angles, ctx.robot.nv, ctx.structure.knots
    if not ctx.structure.step_limits:
        return ConstraintTerm("steps", (nv, 0), ca.SX.zeros(0, 1), None, None)
    return ConstraintTerm("steps", (nv, K - 1), ca.vec(X[:, 1:] - X[:, :-1]), None, None)


def collision(ctx: Context) -> ConstraintTerm:
    """The linearized collision slots, (S, K-1): ``a . theta_k + b . theta_k+1 >= lower``.

    ``a, b`` are parameters, ``lower`` is given by each solve (an unused slot: -inf).
    """
    X, nv, K = ctx.angles, ctx.robot.nv, ctx.structure.knots
    S = ctx.structure.collision_slots
    P_col = ctx.params["collision"]
    rows = [
        ca.dot(P_col[:nv, k * S + j], X[:, k]) + ca.dot(P_col[nv:, k * S + j], X[:, k + 1])
        for k in range(K - 1)
        for j in range(S)
    ]
    return ConstraintTerm("collision", (S, K - 1), ca.vertcat(*rows), None, np.inf)


#: The constraint terms in the order of the constraint vector.
CONSTRAINTS: tuple[Callable[[Context], ConstraintTerm], ...] = (separation, steps, collision)
