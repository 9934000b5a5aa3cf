"""Arm-arm collision avoidance: linearized Coal distances, and its effect on a real problem."""

import numpy as np
import pytest

import optgesture
from optgesture.collision import check_trajectory, collision_model
from optgesture.collision.linearize import check_gradient, linearize
from optgesture.nlp.bounds import collision_slots
from optgesture.spec import spec_from_dict

from .utils import baseline_problem


def test_gradient_matches_finite_differences(pr2):
    rng = np.random.default_rng(2)
    model = collision_model(pr2)
    for _ in range(4):
        a = pr2.clip(pr2.rest + rng.uniform(-0.6, 0.6, pr2.nv))
        g, fd = check_gradient(pr2, model, a)
        assert np.abs(g - fd).max() < 1e-6 * max(1.0, np.abs(fd).max())


def test_arm_body_gradient_matches_finite_differences(pr2):
    """A body link moves with no arm joint: only the arm's side of the Jacobian counts."""
    model = collision_model(pr2)
    a = pr2.rest.copy()
    lins = linearize(pr2, model, a[None], np.inf, groups=("arm-body",))
    lin = min((x for x in lins if np.abs(x.gradient).max() > 1e-3), key=lambda x: x.distance)

    def dist(q):
        out = linearize(pr2, model, q[None], np.inf, groups=("arm-body",))
        return next(x.distance for x in out if x.pair == lin.pair)

    fd = np.array([(dist(a + 1e-6 * e) - dist(a - 1e-6 * e)) / 2e-6 for e in np.eye(pr2.nv)])
    assert np.abs(lin.gradient - fd).max() < 1e-5


def test_linearize_reports_only_close_pairs(pr2):
    model = collision_model(pr2)
    far = linearize(pr2, model, pr2.rest[None], activation=0.0)
    near = linearize(pr2, model, pr2.rest[None], activation=np.inf)
    assert far == [] or all(x.distance < 0 for x in far)
    assert len(near) >= 1 and all(x.sample == 0 for x in near)


def test_slots_keep_the_tightest_rows():
    nv, K, S = 2, 3, 1
    X0 = np.zeros((K, nv))
    rows = [(0, np.array([1.0, 0]), np.zeros(2), 0.5), (0, np.array([1.0, 0]), np.zeros(2), 0.9)]
    P, lb = collision_slots(rows, S, K, nv, X0)
    assert lb.shape == (S, K - 1) and P.shape == (2 * nv, S * (K - 1))
    assert lb[0, 0] == 0.9 and np.isneginf(lb[0, 1])  # the row with less slack wins its segment
    assert P[0, 0] == 1.0


# problems whose arms interpenetrate (or sink into the body) when the optimizer ignores
# collisions, with the pair group that penetrates; drawn with the seed's sampling baselines
# (points, outline), whose targets bring the hands together (the traced strokes keep them apart)
CROSSING = [
    ("pr2_box_outline", "arm-arm"),
    ("pr2_small_ball", "arm-arm"),
    ("pr2_torus", "arm-arm"),
    ("pr2_box_close", "arm-body"),
]


def _solve(name: str, avoid: bool):
    data = baseline_problem(name)
    data.setdefault("optimization", {})["avoid_collisions"] = avoid
    data["degradation"] = {"enabled": False}  # the collision handling itself is under test
    return optgesture.solve(spec_from_dict(data, source=f"{name}.yaml"))


@pytest.mark.parametrize(("name", "group"), CROSSING)
def test_unaware_solve_penetrates_and_aware_does_not(name, group):
    """Both verdicts are re-checked here on the original meshes, independently of the
    pipeline's own verification."""
    unaware, aware = _solve(name, False), _solve(name, True)
    bad = check_trajectory(
        unaware.robot, unaware.timed.times, unaware.timed.positions, level="mesh"
    )
    good = check_trajectory(aware.robot, aware.timed.times, aware.timed.positions, level="mesh")
    assert not bad.passed and bad.minima[group].distance < 0
    assert good.passed and min(m.distance for m in good.minima.values()) > 0
    assert not unaware.verified and [c.name for c in unaware.report.failures] == ["collisions"]
    assert aware.verified, aware.report.summary()
    assert aware.path.stats.avoidance.iterations >= 1
    # tracking is not given up for it
    assert aware.report.metrics["position_error_max_free_mm"] <= 1.0
