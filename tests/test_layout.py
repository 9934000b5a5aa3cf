"""The NLP's named vector layouts: blocks packed by name, each checked by its shape."""

import casadi as ca
import numpy as np
import pytest

from optgesture.errors import OptGestureError
from optgesture.nlp.layout import Layout, LayoutError
from optgesture.nlp.problem import build
from optgesture.nlp.structure import Structure, parameter_layout
from optgesture.robot.model import load_robot

LAYOUT = Layout.of("parameter", a=3, b=3, m=(2, 3), s=())


def blocks():
    return {
        "a": np.array([1.0, 2.0, 3.0]),
        "b": np.array([4.0, 5.0, 6.0]),
        "m": np.arange(6.0).reshape(2, 3),
        "s": 7.0,
    }


def test_pack_concatenates_in_the_layouts_order_column_major():
    p = LAYOUT.pack(**blocks())
    assert LAYOUT.size == 13 and p.shape == (13,)
    # m = [[0, 1, 2], [3, 4, 5]] column-major: 0, 3, 1, 4, 2, 5
    assert p.tolist() == [1, 2, 3, 4, 5, 6, 0, 3, 1, 4, 2, 5, 7]
    assert LAYOUT.slice("m") == slice(6, 12)


def test_pack_is_by_name_not_by_position():
    """Two equal-sized blocks given in the other order land in their own places."""
    b = blocks()
    swapped = LAYOUT.pack(s=b["s"], m=b["m"], b=b["b"], a=b["a"])
    assert np.array_equal(swapped, LAYOUT.pack(**b))
    assert swapped[LAYOUT.slice("a")].tolist() == [1, 2, 3]
    assert swapped[LAYOUT.slice("b")].tolist() == [4, 5, 6]


def test_round_trip():
    back = LAYOUT.unpack(LAYOUT.pack(**blocks()))
    assert list(back) == ["a", "b", "m", "s"]
    for name, value in blocks().items():
        assert np.array_equal(back[name], value), name
    assert back["m"].shape == (2, 3) and back["s"].shape == ()


def test_a_block_of_the_wrong_size_is_named():
    want = r"block 'b' has shape \(2,\) \(2 values\), expected \(3,\) \(3\)"
    with pytest.raises(LayoutError, match=want):
        LAYOUT.pack(**{**blocks(), "b": np.ones(2)})


def test_a_transposed_block_of_the_same_size_is_refused():
    """The same number of values in another shape is not silently flattened."""
    with pytest.raises(LayoutError, match=r"block 'm' has shape \(3, 2\).*expected \(2, 3\)"):
        LAYOUT.pack(**{**blocks(), "m": np.zeros((3, 2))})


def test_a_missing_or_unknown_block_is_named():
    given = blocks()
    del given["b"]
    with pytest.raises(LayoutError, match="parameter block b not given"):
        LAYOUT.pack(**given)
    with pytest.raises(LayoutError, match="no block c; valid: a, b, m, s"):
        LAYOUT.pack(**blocks(), c=1.0)
    with pytest.raises(LayoutError, match="no block 'c'"):
        LAYOUT.slice("c")
    assert issubclass(LayoutError, OptGestureError)


def test_a_vector_of_another_length_is_refused():
    with pytest.raises(LayoutError, match="12 values, expected 13"):
        LAYOUT.unpack(np.zeros(12))


def test_a_name_given_twice_is_refused():
    with pytest.raises(LayoutError, match="names a more than once"):
        Layout("parameter", LAYOUT.blocks + LAYOUT.blocks[:1])


def test_symbols_line_up_with_the_packed_numbers():
    """A function of the symbolic blocks, at the packed vector, gives each block back."""
    v, sym = LAYOUT.symbols("p")
    f = ca.Function("f", [v], [sym["a"], sym["b"], sym["m"], sym["s"]])
    out = f(LAYOUT.pack(**blocks()))
    for got, want in zip(out, blocks().values(), strict=True):
        assert np.array_equal(np.asarray(got).reshape(np.shape(want)), want)


@pytest.mark.parametrize("image, guide, slots", [(False, 0, 0), (True, 2, 4)])
def test_the_built_nlp_has_the_layouts_sizes(image, guide, slots):
    """The solver's parameter and constraint vectors are exactly as long as the layouts."""
    robot = load_robot("pr2")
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
