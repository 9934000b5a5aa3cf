"""One solve of one spec: the optimizer's terms made from the scene, then solve_once."""

import numpy as np
import pytest

import optgesture
from optgesture.pipeline.once import optimizer_terms, solve_once
from optgesture.pipeline.scene import prepare_scene
from optgesture.spec import spec_from_dict

from .utils import PROBLEMS, baseline_problem


def _ball(**sections):
    data = baseline_problem("pr2_ball")  # 32 samples, 16 tuples
    data.update(sections)
    return spec_from_dict(data, source="ball.yaml", base_dir=PROBLEMS)


def test_a_duration_bounds_each_joints_step_between_knots():
    terms = optimizer_terms(prepare_scene(_ball(timing={"duration": 3.0})))
    slow, _ = terms.comfort
    robot = optgesture.pipeline.resolve_robot(_ball())
    # 15 steps between the stroke's 16 knots in 3 s, at the comfort share of each joint's limit
    assert np.allclose(terms.step, robot.velocity_limits * slow * 3.0 / 15, rtol=1e-15)
    assert terms.drawn.shape == (16, 2) and terms.drawn.all()  # points: every tuple drawn
    assert optimizer_terms(prepare_scene(_ball())).step is None  # as fast as the limits allow


@pytest.mark.parametrize("phase_knots", [2, 3])
def test_the_phases_add_their_knots_and_guide(phase_knots):
    opt = {"phase_knots": phase_knots}
    terms = optimizer_terms(prepare_scene(_ball(optimization=opt)))
    assert terms.knots == 16 + 2 * (phase_knots + 1)  # the free knots and rest, each side
    assert terms.guide is not None
    plain = optimizer_terms(prepare_scene(_ball(timing={"phases": False})))
    assert plain.knots == 16 and plain.guide is None


def test_legibility_terms_only_when_asked():
    terms = optimizer_terms(prepare_scene(_ball()))
    assert terms.image is None and terms.sight is None
    terms = optimizer_terms(prepare_scene(_ball(legibility={"weight": 1.0, "visibility": True})))
    assert terms.image is not None and callable(terms.sight)


def test_solve_once_is_solve_without_degradation_and_ignores_a_misshapen_guess():
    loaded = spec_from_dict(
        {"robot": "pr2", "object": {"primitive": "sphere", "size": 0.3}, "sampling": {"n": 8}}
    )
    once = solve_once(loaded)
    assert once.verified and once.degradation == []
    assert np.array_equal(once.timed.positions, optgesture.solve(loaded).timed.positions)
    K, nv = once.path.angles.shape
    again = solve_once(loaded, initial=np.zeros((K + 1, nv)))  # not (K, nv): not used
    assert np.array_equal(again.timed.positions, once.timed.positions)
    assert again.path.stats.attempts[0].warm_start == "rest"
    warm = solve_once(loaded, initial=once.path.angles)  # its own solution: used
    assert warm.path.stats.attempts[0].warm_start == "given" and warm.verified
