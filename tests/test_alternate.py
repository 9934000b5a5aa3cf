"""One hand after the other: the idle hand holds beside the object while the other draws."""

from __future__ import annotations

import numpy as np
import pytest

from optgesture.depiction import ASSIGNMENTS, trace
from optgesture.depiction.assign import together
from optgesture.spec.object import DepictionSpec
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


def test_together_counts_only_what_both_hands_draw_at_once():
    scene = _scene(_nao_box(), knots=8, separation=NAO_SEPARATION)
    mirror, alternate = trace(scene, "mirror"), trace(scene, "alternate")
    assert together(mirror.hands) == pytest.approx(sum(mirror.lengths()))
    assert together(alternate.hands) == 0.0  # never both at once
    assert sum(alternate.lengths()) == pytest.approx(2 * (0.076 + 0.076 * 0.667), rel=0.01)


def test_rotate_is_refused_for_nao_box():
    with pytest.raises(Exception, match="51 mm apart"):
        trace(_scene(_nao_box(), knots=8, separation=NAO_SEPARATION), "rotate")


def test_torus_hole_is_drawn_by_one_hand_the_other_holding_outside_the_ring():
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
    (a_outer, a_hole), (b_outer, b_hole) = strokes.hands
    assert a_outer.drawing and b_outer.drawing  # both hands round the ring together
    assert a_hole.drawing and not b_hole.drawing  # the first hand draws the opening whole
    assert np.linalg.norm(a_hole.points[:, 1:], axis=1) == pytest.approx(hole, rel=0.01)
    assert np.allclose(a_hole.points[0], a_hole.points[-1])  # closed
    assert np.ptp(b_hole.points, axis=0).max() == 0.0  # the other holds still
    assert np.linalg.norm(b_hole.points[0, 1:]) > 0.169  # 2 cm outside the ring
    assert b_hole.points[0, 1] < 0  # on its own side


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


def _solve(tmp_path, problem: str, extra: str = ""):
    from optgesture import pipeline
    from tests.utils import PROBLEMS, write_yaml

    text = (PROBLEMS / f"{problem}.yaml").read_text(encoding="utf-8")
    return pipeline.solve(write_yaml(tmp_path, text + "depiction: {technique: trace}\n" + extra))


@pytest.fixture(scope="module")
def torus(tmp_path_factory):
    return _solve(tmp_path_factory.mktemp("torus"), "pr2_torus")


def test_the_traced_torus_verifies_its_hole_drawn_one_hand_after_the_other(torus):
    """Both hands in the opening at once: forearm against forearm (58 penetrating intervals,
    degraded twice to a smaller torus, still 17: not verified). One hand after the other, the
    other holding outside the ring, it verifies as written, every target within tolerance."""
    assert torus.verified
    assert not getattr(torus, "degradation", [])  # as written: 32 targets, 0.30 m
    assert len(torus.samples) == 32
    assert "rotate, alternate" in torus.samples.depiction
    targets = torus.report.targets
    assert all(t["position_error_mm"] <= t["tolerance_mm"] for t in targets)
    assert torus.report.metrics["boundary_f"] >= 0.9
    assert torus.report.metrics["boundary_recall"] >= 0.9


def test_the_file_says_which_targets_are_drawn(torus):
    from optgesture.pipeline.document import to_dict

    doc = to_dict(torus)
    flags = np.array([[t["drawing"] for t in ee["targets"]] for ee in doc["end_effectors"]]).T
    positions = np.array([[t["position"] for t in ee["targets"]] for ee in doc["end_effectors"]])
    centre = np.asarray(torus.obj.T_base_object)[:3, 3]
    far = np.linalg.norm(positions.transpose(1, 0, 2) - centre, axis=-1) > 0.16  # off the ring
    assert flags.tolist() == (~far).tolist()  # not drawing exactly where a hand holds
    assert (~flags).any(axis=0).tolist() == [False, True]  # the right holds: the left draws
    assert flags.any(axis=1).all()  # at every target some hand draws


@pytest.fixture(scope="module")
def nao_box(tmp_path_factory):
    return _solve(tmp_path_factory.mktemp("nao"), "nao_box_outline")


def test_nao_box_traced_closes_its_contour(nao_box):
    """Mirror strokes stopped at the separation left the top and bottom edges undrawn
    (recall 0.50); one hand after the other, the contour closes."""
    assert nao_box.verified
    assert nao_box.samples.depiction.endswith("alternate")
    targets = nao_box.report.targets
    assert all(t["position_error_mm"] <= t["tolerance_mm"] for t in targets)
    assert nao_box.report.metrics["boundary_recall"] >= 0.7


@pytest.mark.xfail(
    strict=True,
    reason="4 knots per half (16 targets, half of them holds): the corner stops' pieces "
    "collide, and the stroke timed in one piece swings 9 mm past the box's vertical edges "
    "(F 0.71; pchip 1.00; the human profile stopping at the stroke's turns too: F 1.00, but "
    "it stops there only when that saves half the time)",
)
def test_nao_box_traced_reads_as_its_outline(nao_box):
    assert nao_box.report.metrics["boundary_f"] >= 0.85
    assert nao_box.report.metrics["boundary_recall"] >= 0.9


def test_the_holding_hand_is_measured_only_where_it_draws(torus):
    """The right hand draws the outline with the left, then swings out to its hold (0.7 m/s)
    while the left draws the hole: its motion figures leave the swing out."""
    from optgesture.timing.motion import motion_metrics

    m = torus.report.metrics
    whole = motion_metrics(torus.robot, torus.timed, torus.schedule.stroke)  # as if it drew
    assert whole["stroke_speed_peaks_right"] > m["stroke_speed_peaks_right"] >= 1
    assert whole["stroke_sparc_right"] < m["stroke_sparc_right"]
    assert whole["stroke_sparc_left"] == m["stroke_sparc_left"]  # the left draws throughout
