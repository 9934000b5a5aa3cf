"""The enclose technique (palms facing each other at the object's extent) and auto's choice."""

from __future__ import annotations

import numpy as np
import pytest

from optgesture.depiction import DepictionError, auto, choose, enclose, trace
from optgesture.depiction.contours import contours

from .test_trace import SEPARATION, _mesh, _scene


def test_enclose_holds_the_ball_at_its_width_palms_facing():
    strokes = enclose(_scene(_mesh("sphere", size=0.30)))
    (a,), (b,) = strokes.hands
    radius = np.linalg.norm(np.concatenate([a.points, b.points])[:, 1:], axis=1)
    assert radius == pytest.approx(0.15, rel=0.01)  # on the silhouette, at its widest
    assert np.abs(a.points[:, 1]).max() == pytest.approx(0.15, rel=0.01)
    assert (a.points[:, 1] > 0).all() and (b.points[:, 1] < 0).all()  # each on its own side
    assert np.allclose(a.normals, [0, 1, 0]) and np.allclose(b.normals, [0, -1, 0])
    assert (np.diff(a.points[:, 2]) < 0).all()  # slides down the side
    assert np.abs(np.concatenate([a.points, b.points]) @ [1, 0, 0]).max() < 1e-9


def test_enclose_keeps_a_small_object_at_the_separation():
    strokes = enclose(_scene(_mesh("sphere", size=0.06)))
    (a,), (b,) = strokes.hands
    gap = np.linalg.norm(a.points - b.points, axis=1)
    assert gap.min() >= SEPARATION - 1e-9
    assert gap.min() < SEPARATION + 0.003  # no wider than it must be


def test_enclose_needs_two_hands():
    with pytest.raises(DepictionError, match="two hands"):
        enclose(_scene(_mesh("sphere"), hands=1, knots=8))


@pytest.mark.parametrize(
    ("mesh", "hands", "expected"),
    [
        (("sphere", 0.30, {}), 2, "trace"),
        (("sphere", 0.12, {}), 2, "trace"),  # rotate: the hands a diameter (0.12 m) apart
        (("sphere", 0.08, {}), 2, "enclose"),  # narrower than the separation (0.11 m)
        (("sphere", 0.08, {}), 1, "trace"),
        # a flat bar, 0.5 x 0.06 m seen: rotate brings the hands 0.06 m apart, mirror stops
        # 0.055 m short of the middle at the top and bottom (80% of the outline), but it is
        # 4.5 separations wide: one hand after the other
        (("box", 0.50, {"x": 0.1, "y": 1.0, "z": 0.12}), 2, "trace"),
        (("box", 0.50, {"x": 0.1, "y": 1.0, "z": 0.12}), 1, "trace"),
        # the same bar 0.2 m wide (1.8 separations): enclosed
        (("box", 0.20, {"x": 0.1, "y": 1.0, "z": 0.3}), 2, "enclose"),
    ],
)
def test_auto_traces_what_the_hands_can_draw_and_says_why(mesh, hands, expected):
    name, size, params = mesh
    scene = _scene(_mesh(name, size=size, **params), hands=hands, knots=16)
    chosen, why = choose(scene)
    assert chosen == expected
    strokes = auto(scene)
    assert strokes.technique == expected
    assert strokes.reason.startswith("auto: ") and why in strokes.reason
    if hands == 2 and name == "box" and size == 0.50:
        assert "4.5 x their separation wide" in why and strokes.reason.endswith("alternate")
    if expected == "enclose":  # together, the hands would draw less than 90% of the outline
        with pytest.raises(DepictionError):
            trace(scene, "rotate")
        contour = contours(scene)[0].length
        try:
            drawn = sum(trace(scene, "mirror").lengths())
        except DepictionError:
            drawn = 0.0
        assert drawn < 0.9 * contour
        assert f"only {drawn / contour:.0%} of its outline together" in why
        alone = trace(scene, "alternate")  # one hand after the other closes it
        assert sum(alone.lengths()) == pytest.approx(contour, rel=0.02)


def test_auto_traces_a_ring_with_its_hole_one_hand_after_the_other():
    scene = _scene(_mesh("torus", rotation=(0, 90, 0), minor_ratio=0.3), knots=16)
    strokes = auto(scene)
    assert strokes.technique == "trace" and "hole" in strokes.reason


def test_enclose_holds_a_box_by_its_sides_not_its_top_edge():
    strokes = enclose(_scene(_mesh("box", size=0.30)))
    (a,), (b,) = strokes.hands
    assert np.abs(a.points[:, 1] - 0.15).max() < 1e-6  # on the left side face's edge
    assert np.abs(b.points[:, 1] + 0.15).max() < 1e-6
    height = np.concatenate([a.points, b.points])[:, 2]
    assert height.max() == pytest.approx(0.06, abs=0.005)  # the middle fifth each way
    assert height.min() == pytest.approx(-0.06, abs=0.005)


def test_enclose_refuses_an_object_wider_than_the_hands_can_be_apart():
    mesh = _mesh("sphere", size=0.30)
    wide = _scene(mesh)
    narrow = type(wide)(*[getattr(wide, f) for f in wide.__dataclass_fields__][:-1], 0.29)
    enclose(type(wide)(*[getattr(wide, f) for f in wide.__dataclass_fields__][:-1], 0.31))
    wider = r"(299|300) mm wide, wider than the hands can be apart \(at most 290 mm"
    with pytest.raises(DepictionError, match=wider):
        enclose(narrow)
