"""The NLP built from its terms: its vectors as long as their layouts, its blocks by name."""

import casadi as ca
import numpy as np
import pytest

from optgesture.nlp.layout import LayoutError
from optgesture.nlp.problem import build, goal_blocks, guide_blocks, image_blocks
from optgesture.nlp.structure import Structure, parameter_layout


@pytest.mark.parametrize("image, guide, slots", [(False, 0, 0), (True, 2, 4)])
def test_the_built_nlp_has_the_layouts_sizes(pr2, image, guide, slots):
    """The solver's parameter and constraint vectors are exactly as long as the layouts."""
    robot = pr2
    s = Structure(
        str(robot.config_path),
        8,
        2,
        (3, 4),
        "axis",
        step_limits=True,
        collision_slots=slots,
        image_plane=image,
        image_chords=image,
        phase_guide=guide,
    )
    tr = build(robot, s)
    assert tr.parameters == parameter_layout(s, robot.nv)
    assert tr.solver.size_in("p") == (tr.parameters.size, 1)
    assert tr.solver.size_in("lbg") == (tr.constraints.size, 1)
    assert tr.constraints.names == ("separation", "steps", "collision")
    assert tr.constraints.block("separation").shape == (1, 8)  # one pair at 8 knots
    assert tr.constraints.block("steps").shape == (robot.nv, 7)
    assert tr.constraints.block("collision").shape == (slots, 7)
    assert ("image_weights" in tr.parameters.names) is image
    assert ("guide_points" in tr.parameters.names) is bool(guide)
    lbg, ubg = tr.constraint_bounds(
        {"steps": -np.ones((robot.nv, 7)), "collision": np.zeros((slots, 7))},
        {"steps": np.ones((robot.nv, 7))},
    )
    sep = tr.constraints.slice("separation")
    assert np.all(lbg[sep] == 0) and np.all(np.isposinf(ubg[sep]))
    with pytest.raises(LayoutError, match="constraint block steps not given"):
        tr.constraint_bounds({"collision": np.zeros((slots, 7))}, {})


def _transcription(pr2, orientation):
    """A stand-in with the structure and the parameter layout (goal_blocks reads no more)."""
    s = Structure(str(pr2.config_path), 3, 2, (0, 2), orientation)

    class Tr:
        structure = s
        parameters = parameter_layout(s, pr2.nv)

    return Tr()


def test_goal_blocks_run_tuple_by_tuple_hand_by_hand(pr2):
    tr = _transcription(pr2, "axis")
    pos = np.arange(12.0).reshape(2, 2, 3)  # (M, n, 3)
    axes = -pos
    weights = dict(position=1.0, orientation=2.0, velocity=3.0, acceleration=4.0, rest=5.0)
    b = goal_blocks(tr, pos, axes, weights, pr2.rest, 0.3)
    assert np.array_equal(b["positions"][:, 1], pos[0, 1])  # column m n + e
    assert np.array_equal(b["positions"][:, 2], pos[1, 0])
    assert np.array_equal(b["orientations"], -b["positions"])
    assert b["weights"].tolist() == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert float(b["min_distance"]) == 0.3
    tr.parameters.pack(**b, collision=np.zeros((2 * pr2.nv, 0)))  # every shape fits


def test_a_goal_rotation_is_flattened_as_casadi_reshapes_it(pr2):
    tr = _transcription(pr2, "full")
    R = np.random.default_rng(0).normal(size=(2, 2, 3, 3))
    weights = dict.fromkeys(("position", "orientation", "velocity", "acceleration", "rest"), 1.0)
    b = goal_blocks(tr, np.zeros((2, 2, 3)), R, weights, pr2.rest, 0.3)
    col = b["orientations"][:, 3]  # tuple 1, hand 1
    assert np.array_equal(np.asarray(ca.reshape(ca.DM(col), 3, 3)), R[1, 1])


def test_no_image_or_guide_blocks_without_their_terms(pr2):
    tr = _transcription(pr2, "axis")
    assert image_blocks(tr, None) == {} and guide_blocks(tr, None) == {}
