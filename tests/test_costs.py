"""The NLP's cost terms on a tiny problem (3 knots, 2 tuples), against numpy and Pinocchio."""

import casadi as ca
import numpy as np
import pytest

from optgesture.nlp.costs import (
    COSTS,
    acceleration,
    orientation,
    rest,
    tracking,
    velocity,
)

from .utils import nlp_context

WEIGHTS = np.array([2.0, 3.0, 5.0, 7.0, 11.0])  # position, orientation, velocity, accel., rest


@pytest.fixture(scope="module")
def tiny(pr2):
    """The context, three postures near rest, goals, approach targets, the packed vector."""
    ctx, layout, P = nlp_context(pr2)
    rng = np.random.default_rng(0)
    X = np.array([pr2.clip(pr2.rest + rng.uniform(-0.3, 0.3, pr2.nv)) for _ in range(3)])
    goals = rng.uniform(-0.5, 0.5, (2, 2, 3))  # (M, n, 3)
    axes = rng.normal(size=(2, 2, 3))
    axes /= np.linalg.norm(axes, axis=2, keepdims=True)
    p = layout.pack(
        positions=goals.reshape(4, 3).T,
        orientations=axes.reshape(4, 3).T,
        weights=WEIGHTS,
        rest=pr2.rest,
        min_distance=0.1,
        collision=np.zeros((2 * pr2.nv, 0)),
    )
    return ctx, P, X, goals, axes, p


def value(tiny, term):
    ctx, P, X, *_, p = tiny
    return float(ca.Function("f", [ca.vec(ctx.angles), P], [term.expression()])(X.ravel(), p))


def test_tracking_is_the_mean_squared_distance_to_the_goals(pr2, tiny):
    ctx, _, X, goals, _, _ = tiny
    want = 0.0
    for m, k in enumerate((0, 2)):
        for e, T in enumerate(pr2.frame_poses(X[k])):
            want += np.sum((T.translation - goals[m, e]) ** 2)
    assert value(tiny, tracking(ctx)) == pytest.approx(2.0 * want / 4, rel=1e-12)


def test_orientation_is_one_minus_the_mean_cosine(pr2, tiny):
    ctx, _, X, _, axes, _ = tiny
    want = 0.0
    for m, k in enumerate((0, 2)):
        for e, T in enumerate(pr2.frame_poses(X[k])):
            want += 1.0 - (T.rotation @ pr2.approach_axes[e]) @ axes[m, e]
    assert value(tiny, orientation(ctx)) == pytest.approx(3.0 * want / 4, rel=1e-12)


def test_velocity_acceleration_and_rest_by_hand(pr2, tiny):
    ctx, _, X, *_ = tiny
    steps = np.sum(np.diff(X, axis=0) ** 2)
    second = np.sum((X[2] - 2 * X[1] + X[0]) ** 2)
    away = np.sum((X - pr2.rest) ** 2)
    assert value(tiny, velocity(ctx)) == pytest.approx(5.0 * steps / 2, rel=1e-12)
    assert value(tiny, acceleration(ctx)) == pytest.approx(7.0 * second / 1, rel=1e-12)
    assert value(tiny, rest(ctx)) == pytest.approx(11.0 * away / 3, rel=1e-12)


def test_the_terms_in_the_objectives_order(tiny):
    names = [t.name for t in (term(tiny[0]) for term in COSTS) if t is not None]
    assert names == ["tracking", "orientation", "velocity", "acceleration", "rest"]


def test_absent_terms_are_none(pr2):
    ctx, _, _ = nlp_context(pr2, knots=1, tuples=(0,), orientation="none")
    assert orientation(ctx) is None and velocity(ctx) is None and acceleration(ctx) is None
    names = [t.name for t in (term(ctx) for term in COSTS) if t is not None]
    assert names == ["tracking", "rest"]
    ctx, _, _ = nlp_context(pr2, knots=2, tuples=(0, 1))
    assert velocity(ctx) is not None and acceleration(ctx) is None
