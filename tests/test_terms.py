"""The NLP's terms: the contract, and terms checked against Pinocchio's forward kinematics."""

import casadi as ca
import numpy as np
import pytest

from optgesture.nlp.constraints import separation
from optgesture.nlp.costs import COSTS, orientation, tracking, velocity
from optgesture.nlp.structure import Structure, parameter_layout
from optgesture.nlp.terms import CostTerm, context


def _context(robot, knots=3, tuples=(0, 2), orientation="axis"):
    s = Structure(str(robot.config_path), knots, 2, tuples, orientation)
    layout = parameter_layout(s, robot.nv)
    P, params = layout.symbols("p")
    return context(robot, s, params), layout, P


def test_a_cost_term_is_a_weighted_mean():
    w, v = ca.SX.sym("w", 2), ca.SX.sym("v", 2)
    term = CostTerm("t", (w[0], w[1]), (v[0], v[1]), 4)
    f = ca.Function("f", [w, v], [term.expression()])
    assert float(f([2.0, 3.0], [5.0, 7.0])) == (2 * 5 + 3 * 7) / 4
    no_count = CostTerm("t", (w[0],), (v[0],))
    assert float(ca.Function("g", [w, v], [no_count.expression()])([2, 0], [5, 0])) == 10.0


def test_tracking_is_the_mean_squared_distance_to_the_goals(pr2):
    ctx, layout, P = _context(pr2)
    term = tracking(ctx)
    f = ca.Function("f", [ca.vec(ctx.angles), P], [term.expression()])
    rng = np.random.default_rng(0)
    X = np.array([pr2.clip(pr2.rest + rng.uniform(-0.3, 0.3, pr2.nv)) for _ in range(3)])
    goals = rng.uniform(-0.5, 0.5, (2, 2, 3))  # (M, n, 3)
    p = layout.pack(
        positions=goals.reshape(4, 3).T,
        orientations=np.zeros((3, 4)),
        weights=np.array([2.0, 0, 0, 0, 0]),
        rest=pr2.rest,
        min_distance=0.1,
        collision=np.zeros((2 * pr2.nv, 0)),
    )
    want = 0.0
    for m, k in enumerate((0, 2)):
        for e, T in enumerate(pr2.frame_poses(X[k])):
            want += np.sum((T.translation - goals[m, e]) ** 2)
    assert float(f(X.ravel(), p)) == pytest.approx(2.0 * want / 4, rel=1e-12)
    # the separation rows at the same knots: |p_left - p_right|^2 - d^2
    sep = separation(ctx)
    g = np.asarray(ca.Function("g", [ca.vec(ctx.angles), P], [sep.expression])(X.ravel(), p))
    hands = [[T.translation for T in pr2.frame_poses(x)] for x in X]
    dist = [np.sum((a - b) ** 2) - 0.1**2 for a, b in hands]
    assert sep.shape == (1, 3) and np.allclose(g.ravel(), dist, rtol=1e-12, atol=1e-15)


def test_absent_terms_are_none(pr2):
    ctx, _, _ = _context(pr2, knots=1, tuples=(0,), orientation="none")
    assert orientation(ctx) is None and velocity(ctx) is None
    names = [t.name for t in (term(ctx) for term in COSTS) if t is not None]
    assert names == ["tracking", "rest"]
