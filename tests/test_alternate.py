"""One hand after the other: the idle hand holds beside the object while the other draws."""

from __future__ import annotations

import numpy as np
import pytest

from optgesture.depiction import ASSIGNMENTS, trace
from optgesture.spec.schema import DepictionSpec
from tests.test_trace import SEPARATION, _closest, _mesh, _scene

NAO_SEPARATION = 0.07  # [m] NAO's 0.04 m minimum plus the 0.03 m margin


def _nao_box():
    """NAO's box as problems/nao_box_outline.yaml places it: 76 x 51 mm seen."""
    return _mesh("box", 0.076, x=0.4, y=1.0, z=0.667)


def _drawn_share(strokes, ring: np.ndarray, tol: float = 1e-3) -> float:
    """Share of a dense ring's points within ``tol`` of a drawn stroke's knots' polyline."""
    near = np.zeros(len(ring), dtype=bool)
    for hand in strokes.hands:
        for s in hand:
            if not s.drawing:
                continue
            a, b = s.points[:-1], s.points[1:]
            d = b - a
            t = np.einsum("pkj,kj->pk", ring[:, None] - a[None], d) / np.maximum(
                np.einsum("kj,kj->k", d, d), 1e-300
            )
            foot = a[None] + np.clip(t, 0, 1)[..., None] * d[None]
            near |= (np.linalg.norm(ring[:, None] - foot, axis=2) <= tol).any(axis=1)
    return float(near.mean())


def _box_ring(width: float, height: float, n: int = 400) -> np.ndarray:
    """A rectangle's outline in the y-z plane, evenly by arc length."""
    corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1], [1, 1]]) * [width / 2, height / 2]
    seg = np.linalg.norm(np.diff(corners, axis=0), axis=1)
    at = np.linspace(0, seg.sum(), n, endpoint=False)
    cum = np.concatenate([[0], np.cumsum(seg)])
    i = np.searchsorted(cum, at, side="right") - 1
    f = (at - cum[i]) / seg[i]
    yz = corners[i] + f[:, None] * (corners[i + 1] - corners[i])
    return np.column_stack([np.zeros(n), yz])


def test_alternate_is_a_spec_choice():
    assert "alternate" in ASSIGNMENTS
    assert DepictionSpec(hands="alternate").hands == "alternate"


def test_nao_box_auto_closes_the_contour_one_hand_after_the_other():
    scene = _scene(_nao_box(), knots=8, separation=NAO_SEPARATION)
    ring = _box_ring(0.076, 0.076 * 0.667)
    mirror = trace(scene, "mirror")
    assert _drawn_share(mirror, ring) < 0.5  # the top and bottom edges never drawn
    strokes = trace(scene, "auto")
    assert strokes.reason.endswith("alternate")
    assert _drawn_share(strokes, ring) > 0.99  # closed
    assert _closest(strokes) >= NAO_SEPARATION  # at and between the knots
    for hand in strokes.hands:  # one stroke drawn, one held, per hand
        assert sorted(s.drawing for s in hand) == [False, True]
        (held,) = (s for s in hand if not s.drawing)
        assert np.ptp(held.points, axis=0).max() == 0.0  # still
        assert np.abs(held.points[0, 1]) > 0.038  # beside the box, not over it


def test_rotate_is_refused_for_nao_box():
    with pytest.raises(Exception, match="51 mm apart"):
        trace(_scene(_nao_box(), knots=8, separation=NAO_SEPARATION), "rotate")


def test_torus_hole_is_drawn_one_hand_after_the_other_outside_the_ring():
    mesh = _mesh("torus", rotation=(0, 90, 0), minor_ratio=0.3)
    strokes = trace(_scene(mesh, knots=40), "auto")
    assert strokes.reason.endswith("rotate, alternate")
    assert _closest(strokes) >= SEPARATION
    ring = 0.15 / 1.3
    hole = 0.7 * ring
    angle = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    circle = np.column_stack([np.zeros(400), np.cos(angle), np.sin(angle)])
    assert _drawn_share(strokes, 0.15 * circle, tol=0.005) > 0.99  # chords: 1-2 mm in
    assert _drawn_share(strokes, hole * circle, tol=0.005) > 0.99
    for hand in strokes.hands:
        outer, *inner = hand
        assert outer.drawing
        held = [s for s in inner if not s.drawing]
        assert len(held) == 1 and len(inner) == 2
        assert np.linalg.norm(held[0].points[:, 1:], axis=1).min() > 0.169  # 2 cm outside
        (drawn,) = (s for s in inner if s.drawing)
        assert np.linalg.norm(drawn.points[:, 1:], axis=1) == pytest.approx(hole, rel=0.01)


@pytest.mark.parametrize("name", ["sphere", "box"])
def test_alternate_keeps_the_separation_and_covers_every_contour(name):
    strokes = trace(_scene(_mesh(name), knots=12), "alternate")
    assert _closest(strokes) >= SEPARATION
    assert [len(h) for h in strokes.hands] == [2, 2]
    if name == "box":
        assert _drawn_share(strokes, _box_ring(0.3, 0.3)) > 0.99


def test_the_holding_knots_are_samples_marked_not_drawing():
    strokes = trace(_scene(_nao_box(), knots=8, separation=NAO_SEPARATION), "alternate")
    samples = strokes.to_samples()
    assert samples.drawing is not None and len(samples.drawing) == len(samples)
    beside = np.abs(samples.points[:, 1]) > 0.038 + 1e-6  # outside the 76 mm box
    assert samples.drawing.tolist() == (~beside).tolist()
    assert samples.drawing.sum() == len(samples) // 2  # one hand draws at each knot
    hand = np.arange(len(samples)) % 2  # knot-major: sample k * 2 + e is hand e's knot k
    assert samples.drawing[hand == 0].tolist() == [True] * 4 + [False] * 4
