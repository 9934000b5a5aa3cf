"""optimize(): the joint path through the goals, its bounds, failures, determinism."""

import numpy as np
import pytest

from optgesture.errors import SolveError
from optgesture.nlp.solve import Features, optimize
from optgesture.spec.optimization import OptimizationSpec

from .utils import reachable_goals, tracking_errors


@pytest.mark.parametrize("mode", ["axis", "full"])
def test_reaches_reachable_goals(pr2, mode):
    goals = reachable_goals(pr2, 6)
    # converged tightly (no early stop): the formulation itself reaches reachable goals
    s = OptimizationSpec(
        orientation=mode,
        min_effector_distance=0.0,
        separation_margin=0.0,
        limit_margin=0.0,
        weights={"velocity": 1e-3, "acceleration": 1e-3},
        tolerance=1e-8,
        acceptable_tolerance=1e-8,
    )
    path = optimize(pr2, goals, s)
    assert path.stats.success and path.angles.shape == (6, pr2.nv)
    perr, aerr = tracking_errors(pr2, path.angles, goals, path.knot_of_tuple)
    assert perr.max() < 1e-3  # [m]
    if mode == "full":
        assert np.degrees(aerr.max()) < 1.0
    else:  # the approach axis only
        axes = [
            T.rotation @ pr2.approach_axes[e]
            for k in path.knot_of_tuple
            for e, T in enumerate(pr2.frame_poses(path.angles[k]))
        ]
        want = -goals.normals.reshape(-1, 3)
        ang = np.degrees(np.arccos(np.clip(np.sum(np.array(axes) * want, 1), -1, 1)))
        assert ang.max() < 1.0


def test_more_knots_than_tuples(pr2):
    goals = reachable_goals(pr2, 4, seed=3)
    path = optimize(pr2, goals, OptimizationSpec(knots=10, min_effector_distance=0.0))
    assert path.angles.shape == (10, pr2.nv)
    assert list(path.knot_of_tuple) == [0, 3, 6, 9]
    perr, _ = tracking_errors(pr2, path.angles, goals, path.knot_of_tuple)
    assert perr.max() < 1e-3


def test_bounds_and_separation_hold_at_knots(pr2):
    goals = reachable_goals(pr2, 5, seed=1, spread=0.4)
    s = OptimizationSpec(min_effector_distance=0.35, separation_margin=0.0, limit_margin=0.1)
    path = optimize(pr2, goals, s)
    X = path.angles
    assert np.all(X >= pr2.lower + 0.1 - 1e-7) and np.all(X <= pr2.upper - 0.1 + 1e-7)
    for a in X:
        left, right = (T.translation for T in pr2.frame_poses(a))
        assert np.linalg.norm(left - right) >= 0.35 - 1e-6


def test_step_limit(pr2):
    goals = reachable_goals(pr2, 5, seed=2, spread=0.5)
    limit = np.full(pr2.nv, 0.05)
    path = optimize(pr2, goals, OptimizationSpec(min_effector_distance=0.0), Features(limit))
    assert np.abs(np.diff(path.angles, axis=0)).max() <= 0.05 + 1e-7


def test_failure_raises_with_stats(pr2):
    goals = reachable_goals(pr2, 4)
    with pytest.raises(SolveError) as info:
        optimize(pr2, goals, OptimizationSpec(max_iterations=2))
    assert info.value.stats.iterations == 2
    assert info.value.stats.status == "Maximum_Iterations_Exceeded"
    assert not info.value.stats.success


def test_fewer_knots_than_tuples(pr2):
    with pytest.raises(SolveError, match="fewer than the 4 goal tuples"):
        optimize(pr2, reachable_goals(pr2, 4), OptimizationSpec(knots=3))


def test_deterministic(pr2):
    goals = reachable_goals(pr2, 4, seed=5)
    a = optimize(pr2, goals, OptimizationSpec()).angles
    b = optimize(pr2, goals, OptimizationSpec()).angles
    assert np.array_equal(a, b)
