"""The NLP's structure: tuples spread over the knots, the parameter vector's named blocks."""

import numpy as np
import pytest

from optgesture.nlp.structure import WEIGHT_NAMES, Structure, knot_map, parameter_layout

NV = 14


def test_knot_map():
    assert knot_map(1, 5) == (0,)
    assert knot_map(16, 16) == tuple(range(16))
    km = knot_map(5, 17)
    assert km[0] == 0 and km[-1] == 16 and all(np.diff(km) > 0)
    assert knot_map(4, 10) == (0, 3, 6, 9)  # round(m 9 / 3)
    assert knot_map(4, 6) == (0, 2, 3, 5)  # 5 m / 3 = 1.67, 3.33: the nearest knots


def test_the_parameter_blocks_of_a_plain_structure():
    s = Structure("pr2", 10, 2, (0, 3, 6, 9), "axis", collision_slots=4)
    assert s.n_tuples == 4
    layout = parameter_layout(s, NV)
    shapes = {b.name: b.shape for b in layout.blocks}
    assert shapes == {
        "positions": (3, 8),  # 4 tuples x 2 hands
        "orientations": (3, 8),
        "weights": (len(WEIGHT_NAMES),),
        "rest": (NV,),
        "min_distance": (),
        "collision": (2 * NV, 4 * 9),
    }
    assert layout.size == 24 + 24 + 5 + 14 + 1 + 28 * 36


@pytest.mark.parametrize(("orientation", "rows"), [("full", 9), ("axis", 3), ("none", 3)])
def test_orientation_rows(orientation, rows):
    s = Structure("pr2", 3, 2, (0, 2), orientation)
    assert parameter_layout(s, NV).block("orientations").shape == (rows, 4)


def test_the_optional_blocks_come_last_in_order():
    s = Structure("pr2", 6, 2, (1, 4), "axis", image_plane=True, phase_guide=1)
    layout = parameter_layout(s, NV)
    assert layout.names[-6:] == (
        "image_goal_projectors",
        "image_mid_targets",
        "image_mid_projectors",
        "image_weights",
        "guide_points",
        "guide_weight",
    )
    assert layout.block("image_mid_targets").shape == (3, 5 * 2)
    assert layout.block("guide_points").shape == (3, 2 * 2 * 1 * 2)  # 2 phases, 2P points
    assert parameter_layout(Structure("pr2", 6, 2, (1, 4), "axis"), NV).names[-1] == "collision"


def test_a_structure_is_a_hashable_value():
    a = Structure("pr2", 3, 2, (0, 2), "axis")
    assert a == Structure("pr2", 3, 2, (0, 2), "axis") and len({a, a}) == 1
    assert a != Structure("pr2", 3, 2, (0, 2), "axis", jit=True)
