"""The image-plane (legibility) term of the optimizer, and what it buys on a real problem."""

import numpy as np
import pytest

import optgesture
from optgesture.legibility.cost import image_term, projectors
from optgesture.legibility.viewers import make_audience
from optgesture.spec import spec_from_dict
from optgesture.spec.audience import AudienceSpec

from .utils import baseline_problem


def test_chord_points_interpolate_the_targets():
    aud = make_audience(AudienceSpec(), "s", np.zeros(3), 0.3, np.array([1.5, 0, 0]))
    P = np.arange(3 * 2 * 3, dtype=float).reshape(3, 2, 3) / 10
    term = image_term(aud, P, np.array([0, 2, 4]), 5, 1.0, 2.0)
    assert term.mid_targets.shape == (4, 2, 3)
    assert np.allclose(term.mid_targets[0], P[0] + 0.25 * (P[1] - P[0]))
    assert np.allclose(term.mid_targets[3], P[1] + 0.75 * (P[2] - P[1]))
    assert np.allclose(term.goal_matrices, term.goal_projectors)
    depth = image_term(aud, P, np.array([0, 2, 4]), 5, 1.0, depth_only=True)
    assert np.allclose(depth.goal_matrices, depth.goal_projectors - np.eye(3))


def _solve(name: str, weight: float):
    data = baseline_problem(name)  # the points: mirror partners on the midline
    data["legibility"] = {"weight": weight}
    return optgesture.solve(spec_from_dict(data, source=f"{name}.yaml"))


@pytest.fixture(scope="module")
def small_ball():
    return _solve("pr2_small_ball", 0.0), _solve("pr2_small_ball", 0.9)


def test_legibility_weight_improves_the_viewers_drawing(small_ball):
    """The mirror partners on the small ball's midline cannot both be reached: with the
    legibility weight the hands give way along the line of sight, and the drawing the viewer
    sees is closer to the ball (measured: fidelity 0.0706 -> 0.0352)."""
    off, on = small_ball
    assert off.verified and on.verified, on.report.summary()
    assert on.report.metrics["fidelity"] < 0.7 * off.report.metrics["fidelity"]


def _image_errors(result) -> np.ndarray:
    """(M, n) image-plane errors at the target times [mm], recomputed from the trajectory."""
    goals, t = result.goals, result.timed.times
    times = np.array(sorted({x["time"] for x in result.report.targets}))
    A = np.column_stack([np.interp(times, t, q) for q in result.timed.positions.T])
    E = result.robot.effector_positions(A) - goals.positions
    Q = projectors(result.audience, goals.positions).reshape(*E.shape, 3)
    return 1e3 * np.sqrt(np.einsum("mni,mnij,mnj->mn", E, Q, E))


def test_constrained_hands_give_way_in_depth(small_ball):
    """Recomputed independently of the verification: the constrained goals' errors across
    the line of sight shrink with the weight on; the free goals stay reached."""
    off, on = small_ball
    con = np.array(
        [
            [t["constrained"] for t in on.report.targets if t["tuple"] == m]
            for m in range(on.goals.n_tuples)
        ]
    )
    assert con.any()
    e_off, e_on = _image_errors(off), _image_errors(on)
    assert e_on[con].sum() < 0.5 * e_off[con].sum()
    reported = np.array([t["image_error_mm"] for t in on.report.targets]).reshape(e_on.shape)
    assert np.allclose(reported, e_on, atol=0.5)  # the verification's own figure
    assert on.report.metrics["position_error_max_free_mm"] <= 5.0  # measured 1.9 mm, in depth
