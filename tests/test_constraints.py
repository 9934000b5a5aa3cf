"""The NLP's constraint blocks: the hands' separation, the joint steps, the collision slots."""

import casadi as ca
import numpy as np
import pytest

from optgesture.nlp.constraints import CONSTRAINTS, collision, separation, steps

from .utils import nlp_context


def _postures(robot, K, seed=0):
    rng = np.random.default_rng(seed)
    return np.array([robot.clip(robot.rest + rng.uniform(-0.3, 0.3, robot.nv)) for _ in range(K)])


def _rows(ctx, P, term, X, p):
    f = ca.Function("g", [ca.vec(ctx.angles), P], [term.expression])
    return np.asarray(f(X.ravel(), p)).ravel()


def _pack(robot, layout, slots=0, K=3, collision_params=None):
    return layout.pack(
        positions=np.zeros((3, 4)),
        orientations=np.zeros((3, 4)),
        weights=np.zeros(5),
        rest=robot.rest,
        min_distance=0.1,
        collision=np.zeros((2 * robot.nv, slots * (K - 1)))
        if collision_params is None
        else collision_params,
    )


def test_separation_at_the_knots_against_pinocchio(pr2):
    ctx, layout, P = nlp_context(pr2)
    X = _postures(pr2, 3)
    sep = separation(ctx)
    hands = [[T.translation for T in pr2.frame_poses(x)] for x in X]
    dist = [np.sum((a - b) ** 2) - 0.1**2 for a, b in hands]  # |p_left - p_right|^2 - d^2
    assert sep.shape == (1, 3) and (sep.lower, sep.upper) == (0.0, np.inf)
    got = _rows(ctx, P, sep, X, _pack(pr2, layout))
    assert np.allclose(got, dist, rtol=1e-12, atol=1e-15)


def test_separation_half_way_too_with_midpoints(pr2):
    ctx, layout, P = nlp_context(pr2, midpoints=True)
    X = _postures(pr2, 3, seed=1)
    sep = separation(ctx)
    assert sep.shape == (1, 5)
    mids = [0.5 * (X[0] + X[1]), 0.5 * (X[1] + X[2])]
    hands = [[T.translation for T in pr2.frame_poses(x)] for x in mids]
    want = [np.sum((a - b) ** 2) - 0.01 for a, b in hands]
    got = _rows(ctx, P, sep, X, _pack(pr2, layout))
    assert np.allclose(got[3:], want, rtol=1e-12, atol=1e-15)


def test_steps_are_the_joints_differences_knot_by_knot(pr2):
    ctx, layout, P = nlp_context(pr2, step_limits=True)
    X = _postures(pr2, 3, seed=2)
    term = steps(ctx)
    assert term.shape == (pr2.nv, 2) and term.lower is None and term.upper is None
    got = _rows(ctx, P, term, X, _pack(pr2, layout))
    assert np.allclose(got, np.diff(X, axis=0).ravel(), atol=1e-15)  # column k: X[k+1] - X[k]
    plain, _, _ = nlp_context(pr2)
    assert steps(plain).shape == (pr2.nv, 0) and steps(plain).expression.shape[0] == 0


def test_collision_slots_are_linear_in_the_segments_knots(pr2):
    S, K, nv = 2, 3, pr2.nv
    ctx, layout, P = nlp_context(pr2, collision_slots=S)
    X = _postures(pr2, K, seed=3)
    params = np.random.default_rng(4).normal(size=(2 * nv, S * (K - 1)))
    term = collision(ctx)
    assert term.shape == (S, K - 1) and term.lower is None and term.upper == np.inf
    got = _rows(ctx, P, term, X, _pack(pr2, layout, S, K, params))
    want = [
        params[:nv, k * S + j] @ X[k] + params[nv:, k * S + j] @ X[k + 1]
        for k in range(K - 1)
        for j in range(S)
    ]
    assert np.allclose(got, want, rtol=1e-12)


def test_the_blocks_in_the_vectors_order(pr2):
    ctx, _, _ = nlp_context(pr2)
    assert [term(ctx).name for term in CONSTRAINTS] == ["separation", "steps", "collision"]
    assert collision(ctx).shape == (0, 2)  # present, of zero rows


@pytest.mark.parametrize("knots", [2, 4])
def test_one_separation_row_per_knot_for_two_hands(pr2, knots):
    ctx, _, _ = nlp_context(pr2, knots=knots, tuples=(0, knots - 1))
    assert separation(ctx).shape == (1, knots)
