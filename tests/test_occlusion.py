"""Keeping the hands in sight: linearized sight-line rows, and what they buy on the meshes."""

import numpy as np
import pytest

import optgesture
import optgesture.legibility.occlusion as occlusion
from optgesture.spec import spec_from_dict

from .utils import PROBLEMS, baseline_problem

SIDE = [0.9, 1.5, 0.9]  # a viewer on the PR2's left: the right hand is behind the left arm


def _solve(visibility: bool):
    data = baseline_problem("pr2_ball")
    data["audience"] = {"viewers": [{"position": SIDE}]}
    data["legibility"] = {"visibility": visibility}
    # one free knot per phase and no phase guide, as the feature was measured: with the
    # default two knots along the guide, the right hand is in sight 76% -> 83%, not 77% -> 98%
    opt = data.setdefault("optimization", {})
    opt["phase_knots"] = 1
    opt.setdefault("weights", {})["phase_path"] = 0.0
    data["degradation"] = {"enabled": False}
    return optgesture.solve(spec_from_dict(data, source="pr2_ball.yaml", base_dir=PROBLEMS))


@pytest.fixture(scope="module")
def both():
    return _solve(False), _solve(True)


def test_clearance_gradient_matches_finite_differences(both):
    off, _ = both
    X = off.path.angles
    kt = off.path.knot_of_tuple
    _, worst, hidden = occlusion.sight_rows(
        off.robot, off.audience, X, np.arange(kt[0], kt[-1] + 1)
    )
    assert hidden > 0 and worst < 0  # the side viewer cannot see the right hand at some knots
    checked = 0
    for k in range(kt[0], kt[-1] + 1):
        d0, grad = occlusion.clearance(off.robot, off.audience, X[k], 0, 1)
        if not -0.05 < d0 < occlusion.CLEARANCE:
            continue
        fd = np.array(
            [
                (
                    occlusion.clearance(off.robot, off.audience, X[k] + 1e-6 * u, 0, 1)[0]
                    - occlusion.clearance(off.robot, off.audience, X[k] - 1e-6 * u, 0, 1)[0]
                )
                / 2e-6
                for u in np.eye(off.robot.nv)
            ]
        )
        assert np.abs(grad - fd).max() < 1e-5 * max(1.0, np.abs(fd).max()), k
        checked += 1
    assert checked >= 2


def test_visibility_keeps_the_far_hand_in_sight(both):
    """Measured on the meshes at 50 Hz by the metrics (independent of the rows, which use the
    convex proxies at the knots): the right hand goes from 77% to 98% of the stroke in sight."""
    off, on = both
    assert off.verified and on.verified, on.report.summary()
    assert on.report.metrics["visible_right"] > off.report.metrics["visible_right"] + 0.1
    assert on.report.metrics["visible_left"] >= off.report.metrics["visible_left"] - 1e-9
    assert on.path.stats.avoidance.sight_min_clearance > -2e-3
    assert on.report.metrics["position_error_max_free_mm"] <= 1.0
