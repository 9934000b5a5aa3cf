"""The optimizer's terms made from a scene: the step bound, the phases' knots, legibility."""

import numpy as np
import pytest

import optgesture
from optgesture.pipeline.scene import prepare_scene
from optgesture.pipeline.terms import optimizer_terms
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
