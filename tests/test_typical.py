"""The typical view of a drawn object: a box seen as a rectangle, read as itself."""

import numpy as np
import pytest
import shapely

from optgesture.legibility import typical as ty
from optgesture.legibility.candidates import Candidate, Candidates
from optgesture.legibility.contour import viewer_contour
from optgesture.legibility.reading import viewer_reading
from optgesture.legibility.recognize import cloud, greedy_distance, identify, template_clouds
from optgesture.legibility.stages import audience_of, orient_object
from optgesture.legibility.viewers import Viewer, camera
from optgesture.legibility.viewpoint import best_view
from optgesture.pipeline.objects import place_object, resolve_robot
from optgesture.shapes import PRIMITIVES, make_primitive, normalize
from optgesture.spec import spec_from_dict

BRICK = {"x": 0.4, "y": 1.0, "z": 0.667}
TOWARD = np.array([1.0, 0.0, 0.0])


def _mesh(name, **params):
    return normalize(make_primitive(name, params), 0.3)[0]


def _viewer(toward=TOWARD):
    eye = 1.5 * toward / np.linalg.norm(toward)
    R, depth = camera(eye, np.zeros(3))
    return Viewer(eye, 1.0, np.zeros(3), R, depth, "audience")


def _pose(R):
    T = np.eye(4)
    T[:3, :3] = R
    return T


def _ortho(mesh, R, toward=TOWARD):
    """The convex hull of a convex mesh's vertices seen along ``toward`` (orthographic)."""
    V = mesh.vertices @ R.T @ _viewer(toward).R_base_cam[:, :2]
    return [np.asarray(shapely.MultiPoint(V).convex_hull.exterior.coords)[:-1]]


def _corners(rings) -> int:
    """The silhouette polygon's corners: its outline simplified to 1% of its size."""
    poly = shapely.Polygon(rings[0])
    size = max(np.ptp(rings[0], axis=0))
    simple = shapely.simplify(poly, 0.01 * size)
    return len(simple.exterior.coords) - 1


def _is_rectangle(rings) -> bool:
    """One ring filling its smallest rotated bounding rectangle (a hexagon fills 75%)."""
    poly = shapely.Polygon(rings[0])
    return len(rings) == 1 and poly.area / poly.minimum_rotated_rectangle.area > 0.99


def _same(a, b):
    return (
        np.array_equal(a.direction, b.direction)
        and np.array_equal(a.rotation, b.rotation)
        and (a.score, a.area, a.distinct, getattr(a, "nearest", None))
        == (b.score, b.area, b.distinct, getattr(b, "nearest", None))
    )


def _primitive_margin(mesh, R, true):
    """The recognizer's margin of the object's silhouette, drawn exactly, among the primitives
    (each turned like the object and seen by the viewer, as the reading does)."""
    viewer = _viewer()
    T = _pose(R)
    ring = viewer_contour(viewer, mesh, T)[0]
    path = viewer.target + ring @ viewer.R_base_cam[:, :2].T  # on the image plane [m]
    shapes = [Candidate(true, normalize(mesh, 1.0)[0], True, True)]
    shapes += [Candidate(p, make_primitive(p), True, True) for p in PRIMITIVES if p != true]
    paths = [np.vstack([path, path[:1]])]  # the contour, closed, as the hand's path
    r = viewer_reading(viewer, paths, mesh, T, Candidates(tuple(shapes), true))
    return identify(r.distances, true).margin


@pytest.mark.parametrize("params", [{}, BRICK], ids=["cube", "brick"])
def test_a_box_is_seen_as_a_rectangle_not_a_hexagon(params):
    """Issue 16 (6a): the search turned a cube and a brick corner-on (a six-cornered outline);
    for a trace, each shows a four-cornered rectangle (orthographic, as the recognizer's
    templates: a cube edge-on is a 1.4:1 rectangle; 1.5 m away, its near edge looks 16%
    taller)."""
    mesh = _mesh("box", **params)
    old = best_view(mesh, TOWARD, exclude="box")
    assert _corners(_ortho(mesh, old.rotation)) == 6  # the issue
    view = ty.typical_view(mesh, TOWARD, exclude="box")
    rings = _ortho(mesh, view.rotation)
    assert _corners(rings) == 4 and _is_rectangle(rings)
    assert np.allclose(view.rotation @ view.direction, TOWARD, atol=1e-9)
    assert np.isclose(np.linalg.det(view.rotation), 1.0)


def test_a_brick_is_seen_along_a_face_normal():
    view = ty.typical_view(_mesh("box", **BRICK), TOWARD, exclude="box")
    # the viewer's direction, in the brick's frame, within 3 degrees of one of its axes
    d = view.rotation.T @ TOWARD
    assert np.degrees(np.arccos(np.abs(d).max())) < 3.0
    # its largest face (y by z, 1 by 0.667) faces the viewer: a rectangle in perspective too
    rings = viewer_contour(_viewer(), _mesh("box", **BRICK), _pose(view.rotation))
    assert _corners(rings) == 4 and _is_rectangle(rings)
    w, h = np.ptp(rings[0], axis=0)
    assert np.isclose(max(w, h) / min(w, h), 1.0 / 0.667, rtol=0.05)


@pytest.mark.parametrize(
    "name,params,no_lower",
    [
        ("box", {}, True),  # 0.53 -> 0.76 (corner-on it was a hexagon, near a circle)
        ("cylinder", {}, True),
        ("cone", {}, True),
        ("ellipsoid", {}, True),  # 0.77 -> 0.87
        ("box", BRICK, False),  # 0.82 -> 0.75: its hexagon read farther from them than its face
        ("pyramid", {}, False),  # 0.79 -> 0.75: seen along its diagonal, not obliquely
    ],
    ids=["cube", "cylinder", "cone", "ellipsoid", "brick", "pyramid"],
)
def test_the_view_reads_as_the_object_among_the_primitives(name, params, no_lower):
    """The recognizer's margin of the chosen view's silhouette, drawn exactly, among the
    primitives, measured as the reading does (the others turned like the object; every
    template, the object's too, seen along the viewer's line): the object reads first by
    far, and no less than in the old view where the old view was not a truer one (within
    the recognizer's noise: one square listed from two vertices reads 1.5% apart)."""
    mesh = _mesh(name, **params)
    old = best_view(mesh, TOWARD, exclude=name)
    new = ty.typical_view(mesh, TOWARD, exclude=name)
    m_old = _primitive_margin(mesh, old.rotation, name)
    m_new = _primitive_margin(mesh, new.rotation, name)
    assert m_new > 0.5, (m_old, m_new)
    if no_lower:
        assert m_new >= m_old - 0.02, (m_old, m_new)


def test_a_cylinder_is_not_seen_as_a_box():
    """Side-on a cylinder is a square (a box's face): the view shows its elliptic ends."""
    mesh = _mesh("cylinder")
    view = ty.typical_view(mesh, TOWARD, exclude="cylinder")
    rings = viewer_contour(_viewer(), mesh, _pose(view.rotation))
    assert _corners(rings) > 8  # curved ends, not a four-cornered outline
    assert view.nearest != "box"


def test_a_sphere_stays_put_and_a_torus_shows_its_hole():
    ball = ty.typical_view(_mesh("sphere"), TOWARD, exclude="sphere")
    assert np.array_equal(ball.rotation, np.eye(3))
    ring = _mesh("torus")
    view = ty.typical_view(ring, TOWARD, exclude="torus")
    assert len(viewer_contour(_viewer(), ring, _pose(view.rotation))) == 2  # outline and hole


def test_the_batched_distance_is_the_recognizers():
    from optgesture.legibility.recognize import EPSILON, batch_distance

    rng = np.random.default_rng(3)
    a = cloud([rng.normal(size=(40, 2))])
    templates = np.stack([template_clouds([rng.normal(size=(30, 2))]) for _ in range(3)])
    n = len(a)
    step = max(1, int(np.floor(n ** (1.0 - EPSILON))))
    expected = [_greedy_by_hand(a, t, step) for t in templates]
    assert np.allclose(batch_distance(a, templates), expected, rtol=0, atol=1e-12)
    assert [greedy_distance(a, t) for t in templates] == pytest.approx(expected, abs=1e-12)
    # fewer starts: never closer than more starts
    assert np.all(batch_distance(a, templates, ty.STEP) >= np.array(expected) - 1e-12)


def _greedy_by_hand(a: np.ndarray, phases: np.ndarray, step: int) -> float:
    """$P's greedy match written out: every phase, both ways round, every step-th start."""
    n = len(a)
    weights = 1.0 - np.arange(n) / n
    best = np.inf
    for b in phases:
        for X, Y in ((a, b), (b, a)):
            for start in range(0, n, step):
                free, total = list(range(n)), 0.0
                for k in range(n):
                    d = [float(np.linalg.norm(X[(start + k) % n] - Y[j])) for j in free]
                    m = int(np.argmin(d))
                    total += weights[k] * d[m]
                    free.pop(m)
                best = min(best, total / weights.sum())
    return best


@pytest.fixture
def cold(monkeypatch):
    """Empty view caches for the test (the module's are restored after it)."""
    for name in ("_CACHE", "_FIXED", "_CATALOG"):
        monkeypatch.setattr(ty, name, {})


def test_deterministic_cold_or_warm_and_per_direction(cold):
    mesh = _mesh("box", **BRICK)
    toward = np.array([0.9, 0.3, 0.2]) / np.linalg.norm([0.9, 0.3, 0.2])
    first = ty.typical_view(mesh, toward, exclude="box")
    for cache in (ty._CACHE, ty._FIXED, ty._CATALOG):
        cache.clear()
    again = ty.typical_view(mesh, toward, exclude="box")
    assert _same(first, again)
    ty._CACHE.clear()  # the fixed views' readings kept: the same view
    assert _same(ty.typical_view(mesh, toward, exclude="box"), first)
    assert np.allclose(first.rotation @ first.direction, toward, atol=1e-9)
    assert _corners(_ortho(mesh, first.rotation, toward)) == 4


def _oriented(technique, primitive="box", **params):
    data = {"robot": "pr2", "object": {"primitive": primitive, "size": 0.3}, "sampling": {"n": 24}}
    if params:
        data["object"]["params"] = params
    if technique is not None:
        data["depiction"] = {"technique": technique}
    loaded = spec_from_dict(data, source="box.yaml")
    robot = resolve_robot(loaded)
    obj = place_object(loaded, robot)
    audience = audience_of(loaded, robot, obj)
    obj, view = orient_object(loaded, obj, audience)
    return obj, view, audience


@pytest.mark.parametrize("technique", ["trace", "enclose", "mold", "auto"])
def test_a_stroke_technique_orients_a_box_to_a_rectangle(technique):
    obj, view, audience = _oriented(technique)
    assert isinstance(view, ty.Typical)
    rings = _ortho(obj.mesh, obj.T_base_object[:3, :3], audience.direction)
    assert _corners(rings) == 4 and _is_rectangle(rings)


def test_the_points_keep_the_identifiable_view():
    """Points on the surface show more than the outline: their search is unchanged."""
    obj, view, audience = _oriented("points")
    expected = best_view(obj.mesh, audience.direction, exclude="box")
    assert not isinstance(view, ty.Typical) and _same(view, expected)


def test_manual_tuples_sample_points_so_keep_the_identifiable_view():
    """Manual goals.tuples select the points technique (the samples they index), and so the
    points' view search, even with no sampling.mode: the sampler and the view agree."""
    data = {
        "robot": "pr2",
        "object": {"primitive": "box", "size": 0.3},
        "sampling": {"n": 4},
        "goals": {"tuples": [[0, 1], [2, 3]]},
    }
    loaded = spec_from_dict(data, source="box.yaml")
    assert loaded.spec.technique == "points"
    robot = resolve_robot(loaded)
    obj = place_object(loaded, robot)
    audience = audience_of(loaded, robot, obj)
    _, view = orient_object(loaded, obj, audience)
    assert not isinstance(view, ty.Typical)
