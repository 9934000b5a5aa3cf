"""The trace technique against analytic contours, and its reachable stroke assignment."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from optgesture.depiction import Canvas, DepictionError, trace
from optgesture.depiction.assign import split_knots
from optgesture.shapes import make_primitive, normalize

SEPARATION = 0.11  # [m] the PR2's 0.08 m minimum plus the 0.03 m margin
VIEW = np.array([1.0, 0.0, 0.0])  # the viewer in front (+x), the sagittal plane is y = 0


def _mesh(name: str, size: float = 0.30, rotation=None, **params):
    mesh, _ = normalize(make_primitive(name, params), size)
    if rotation is not None:
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler("xyz", rotation, degrees=True).as_matrix()
        mesh = mesh.copy()
        mesh.apply_transform(T)
    return mesh


def _scene(mesh, hands: int = 2, knots: int = 16, separation: float = SEPARATION) -> Canvas:
    sides = np.array([0.2, -0.2])[:hands]  # the first hand on +y (the robot's left)
    return Canvas(mesh, VIEW, np.array([0.0, 0.0, 1.0]), sides, np.array([0, 1.0, 0]), 0.0,
                 separation, knots)  # fmt: skip


def _all_points(strokes) -> np.ndarray:
    return np.concatenate([s.points for hand in strokes.hands for s in hand])


def _closest(strokes, per_segment: int = 20) -> float:
    """Least distance between the two hands at and between their knots (an independent check)."""
    a, b = (np.concatenate([s.points for s in hand]) for hand in strokes.hands)
    t = np.linspace(0, 1, per_segment)[:, None, None]
    da = a[:-1] + t * (a[1:] - a[:-1])
    db = b[:-1] + t * (b[1:] - b[:-1])
    return float(np.linalg.norm(da - db, axis=-1).min())


@pytest.mark.parametrize("hands", ["auto", "rotate", "mirror"])
def test_sphere_trace_is_a_circle_of_its_radius_in_the_view_plane(hands):
    strokes = trace(_scene(_mesh("sphere")), hands)
    p = _all_points(strokes)
    assert np.abs(p @ VIEW).max() < 1e-9  # in the silhouette plane: no depth
    radius = np.linalg.norm(p[:, 1:], axis=1)
    assert np.abs(radius - 0.15).max() < 0.15 * 0.01  # the mesh's facets: within 1%
    for hand in strokes.hands:  # each hand: one continuous stroke on its own side, no loops
        (stroke,) = hand
        side = np.sign(np.median(stroke.points[:, 1]))
        assert (side * stroke.points[:, 1] >= -1e-3).all()
        angle = np.unwrap(np.arctan2(stroke.points[:, 2], stroke.points[:, 1]))
        assert (np.diff(angle) * np.sign(angle[-1] - angle[0]) > 0).all()  # monotone: no loop
        step = np.linalg.norm(np.diff(stroke.points, axis=0), axis=1)
        assert step.max() < 1.05 * step.mean()  # evenly by arc length


def test_rotate_closes_the_circle_and_mirror_stops_at_the_separation():
    rotate = trace(_scene(_mesh("sphere")), "rotate")
    assert sum(rotate.lengths()) == pytest.approx(2 * np.pi * 0.15, rel=0.01)
    ends = {tuple(np.round(s.points[i], 3)) for h in rotate.hands for s in h for i in (0, -1)}
    assert len(ends) == 2  # the hands start and end at the top and the bottom: no gap
    mirror = trace(_scene(_mesh("sphere")), "mirror")
    a, b = (hand[0] for hand in mirror.hands)
    gaps = [np.linalg.norm(a.points[i] - b.points[i]) for i in (0, -1)]
    assert gaps == pytest.approx([SEPARATION] * 2, abs=0.003)  # met at the separation
    assert a.points[0, 2] > 0 > a.points[-1, 2]  # both from the top to the bottom
    assert b.points[0, 2] > 0 > b.points[-1, 2]


@pytest.mark.parametrize("hands", ["rotate", "mirror"])
@pytest.mark.parametrize(
    ("name", "params", "rotation"),
    [("sphere", {}, None), ("torus", {"minor_ratio": 0.3}, (0, 90, 0)), ("box", {}, None)],
)
def test_two_hands_never_come_closer_than_the_separation(name, params, rotation, hands):
    strokes = trace(_scene(_mesh(name, rotation=rotation, **params)), hands)
    assert _closest(strokes) >= SEPARATION - 1e-6


def test_torus_facing_the_viewer_has_two_loops_its_hole_drawn():
    mesh = _mesh("torus", rotation=(0, 90, 0), minor_ratio=0.3)
    for hands in (1, 2):  # two hands rotating (auto draws the hole one after the other)
        strokes = trace(_scene(mesh, hands=hands, knots=32 // hands), "rotate")
        assert all(len(hand) == 2 for hand in strokes.hands)  # outer loop, then the hole
        ring = 0.15 / 1.3  # outer radius = ring (1 + 0.3): the hole's radius is ring * 0.7
        for j, radius in enumerate((0.15, 0.7 * ring)):
            p = np.concatenate([hand[j].points for hand in strokes.hands])
            assert np.linalg.norm(p[:, 1:], axis=1) == pytest.approx(radius, rel=0.01)
        assert "1 hole" in strokes.reason


def test_torus_seen_edge_on_has_no_hole():
    strokes = trace(_scene(_mesh("torus", minor_ratio=0.3)), "mirror")  # its axis +z: edge-on
    assert all(len(hand) == 1 for hand in strokes.hands)
    assert "hole" not in strokes.reason


def test_one_hand_gets_one_continuous_closed_stroke():
    strokes = trace(_scene(_mesh("sphere"), hands=1, knots=32))
    ((stroke,),) = strokes.hands
    assert len(stroke.points) == 32
    assert np.linalg.norm(stroke.points[0] - stroke.points[-1]) < 1e-9  # back to the start
    assert stroke.length == pytest.approx(2 * np.pi * 0.15, rel=0.01)
    step = np.linalg.norm(np.diff(stroke.points, axis=0), axis=1)
    assert step.max() < 1.05 * step.mean()


def test_hands_knots_match_and_samples_are_knot_major():
    strokes = trace(_scene(_mesh("torus", rotation=(0, 90, 0), minor_ratio=0.3)))
    samples = strokes.to_samples()
    assert len(samples) == 2 * 16
    left = np.concatenate([s.points for s in strokes.hands[0]])
    assert np.array_equal(samples.points[0::2], left)  # sample 2k is the first hand's knot k


def test_a_contour_narrower_than_the_separation_is_refused():
    with pytest.raises(DepictionError, match="separation"):
        trace(_scene(_mesh("sphere", size=0.08)), "mirror")


def test_split_knots_follows_length_and_keeps_two_each():
    assert split_knots(16, [0.47, 0.25]) == [10, 6]
    assert sum(split_knots(17, [1.0, 1.0, 0.01])) == 17
    with pytest.raises(DepictionError, match="sampling.n"):
        split_knots(3, [1.0, 1.0])


def _spec(tmp_path, depiction: str = "") -> object:
    from .utils import PROBLEMS, check_spec, write_yaml

    text = (PROBLEMS / "pr2_ball.yaml").read_text(encoding="utf-8") + depiction
    return check_spec(write_yaml(tmp_path, text))


def test_pr2_ball_goals_trace_its_outline_in_order_and_apart(tmp_path):
    goals = _spec(tmp_path, "depiction: {technique: trace}\n")
    assert goals.n_tuples == 16
    centre = np.array([0.60, 0.0, 0.79])
    offset = goals.positions - centre
    view = offset.reshape(-1, 3)
    normal = np.linalg.svd(view - view.mean(0))[2][-1]  # the plane the targets lie in
    assert np.abs(view @ normal).max() < 1e-6
    assert np.linalg.norm(view, axis=1) == pytest.approx(0.15, rel=0.01)
    gap = np.linalg.norm(goals.positions[:, 0] - goals.positions[:, 1], axis=1)
    assert gap.min() >= SEPARATION - 1e-6  # no target pair the hands cannot reach together
    step = np.linalg.norm(np.diff(goals.positions, axis=0), axis=-1)
    assert step.max() < 1.05 * step.mean()  # in order along the curve: even steps, no jumps


def test_unset_technique_is_auto_unless_sampling_mode_names_a_baseline(tmp_path):
    from .utils import PROBLEMS, check_spec, write_yaml

    unset = _spec(tmp_path)
    assert np.array_equal(
        unset.positions, _spec(tmp_path, "depiction: {technique: auto}\n").positions
    )
    text = (PROBLEMS / "pr2_ball.yaml").read_text(encoding="utf-8")
    moded = check_spec(
        write_yaml(tmp_path, text.replace("sampling:\n", "sampling:\n  mode: surface\n"))
    )
    points = _spec(tmp_path, "depiction: {technique: points}\n")
    assert np.array_equal(moded.positions, points.positions)  # the seed's samples
    assert not np.allclose(unset.positions, points.positions)


@pytest.mark.parametrize("hands", ["rotate", "mirror"])
def test_box_outline_knots_land_on_its_corners(hands):
    mesh = _mesh("box", size=0.36, x=0.4, y=1.0, z=0.667)  # seen from +x: 0.36 x 0.24 m
    strokes = trace(_scene(mesh, knots=12), hands)
    knots = np.concatenate([hand[0].points[:, 1:] for hand in strokes.hands])
    half = mesh.extents[1:] / 2  # [0.18, 0.12]
    for corner in half * [[1, 1], [1, -1], [-1, 1], [-1, -1]]:
        assert np.linalg.norm(knots - corner, axis=1).min() < 1e-9  # a knot on every corner
    assert np.abs(np.abs(knots) - half).min(axis=1).max() < 1e-9  # all on the edges
    stops = strokes.stops()  # the hands stop on the corners, and only there
    for hand in strokes.hands:
        at = hand[0].points[list(hand[0].stops), 1:]
        assert np.allclose(np.abs(at), half, atol=1e-9)
        assert set(hand[0].stops) <= set(stops)
    on_corner = np.all(np.isclose(np.abs(knots), half, atol=1e-9), axis=1)
    assert on_corner.sum() == sum(len(h[0].stops) for h in strokes.hands) == 4
    assert strokes.to_samples().stops == stops


def test_the_samples_say_which_technique_auto_chose_and_why(tmp_path):
    from optgesture import pipeline
    from optgesture.spec import load_spec

    from .utils import PROBLEMS, write_yaml

    text = (PROBLEMS / "pr2_ball.yaml").read_text(encoding="utf-8")
    loaded = load_spec(write_yaml(tmp_path, text + "depiction: {technique: auto}\n"))
    robot = pipeline.resolve_robot(loaded)
    samples = pipeline.sample_object(loaded, pipeline.place_object(loaded, robot), robot)
    assert samples.depiction.startswith("trace: auto: 300 x 300 mm seen")
    assert "rotate" in samples.depiction


@pytest.mark.parametrize("view", [[0, 0, 1], [0, 0, -1], [0, 1, 0]])
def test_a_view_from_above_below_or_the_side_is_traced(tmp_path, view):
    """A viewer looking down the up axis left no 'up' in the image plane: a traceback."""
    from .utils import check_spec, write_yaml

    text = (
        "object: {primitive: sphere, size: 0.3, centre: [0.6, 0, 0.79]}\n"
        f"sampling: {{n: 16, view_direction: {view}}}\n"
    )
    goals = check_spec(write_yaml(tmp_path, text))
    P = goals.positions.reshape(-1, 3) - [0.6, 0, 0.79]
    assert np.abs(P @ np.asarray(view, float)).max() < 1e-9  # in the silhouette plane
    assert np.linalg.norm(P, axis=1) == pytest.approx(0.15, rel=0.01)  # on its rim
