"""Viewpoint search: the most identifiable view, turned to the audience."""

import numpy as np
import pytest
import yaml

import optgesture
from optgesture.legibility import viewpoint as vp
from optgesture.legibility.viewpoint import best_view
from optgesture.shapes import make_primitive, normalize
from optgesture.spec import spec_from_dict

from .utils import PROBLEMS


def _mesh(name, **params):
    return normalize(make_primitive(name, params), 0.3)[0]


def test_a_torus_shows_its_ring_and_a_sphere_stays_put():
    view = best_view(_mesh("torus", minor_ratio=0.3), np.array([1.0, 0, 0]), exclude="torus")
    assert abs(view.direction[2]) > 0.99  # the ring's axis faces the viewer
    assert np.allclose(view.rotation @ view.direction, [1, 0, 0], atol=1e-9)
    ball = best_view(_mesh("sphere"), np.array([1.0, 0, 0]), exclude="sphere")
    assert np.allclose(ball.rotation, np.eye(3))  # every view ties: unrotated


@pytest.mark.parametrize("name", ["cone", "box", "cylinder", "pyramid"])
def test_rotation_is_proper_and_keeps_up_upright(name):
    toward = np.array([0.9, 0.3, 0.3]) / np.linalg.norm([0.9, 0.3, 0.3])
    v = best_view(_mesh(name), toward, exclude=name)
    assert np.allclose(v.rotation.T @ v.rotation, np.eye(3), atol=1e-9)
    assert np.isclose(np.linalg.det(v.rotation), 1.0)
    assert np.allclose(v.rotation @ v.direction, toward, atol=1e-9)
    assert 0.0 <= v.distinct <= 1.0 and 0.0 < v.area <= 1.0


def _cone(viewer=None, rotation=None):
    data = yaml.safe_load((PROBLEMS / "pr2_cone.yaml").read_text())
    if viewer is not None:
        data["audience"] = {"viewers": [{"position": viewer}]}
    if rotation is not None:
        data["object"]["rotation_deg"] = rotation
    return optgesture.solve(spec_from_dict(data, source="pr2_cone.yaml", base_dir=PROBLEMS))


def test_a_viewer_behind_the_robot_changes_the_view():
    front, behind = _cone(), _cone(viewer=[-1.5, 0.0, 0.8])
    R_f, R_b = (r.obj.T_base_object[:3, :3] for r in (front, behind))
    assert not np.allclose(R_f, R_b, atol=1e-3)
    # each turns the same object direction towards its own viewer
    for r, R in ((front, R_f), (behind, R_b)):
        d = r.audience.direction
        v = best_view(r.obj.mesh, d, exclude="cone")
        assert np.allclose(R @ v.direction, d, atol=1e-9)
    assert front.verified, front.report.summary()
    # the resolved spec names the rotation: solving it again gives the same object pose
    again = optgesture.solve(front.loaded)
    assert np.allclose(again.obj.T_base_object, front.obj.T_base_object, atol=1e-9)
    # seen from behind the robot, the hands are hidden for much of the stroke
    assert behind.report.metrics["visible_left"] < front.report.metrics["visible_left"]


def test_a_fixed_rotation_is_not_searched():
    fixed = _cone(rotation=[0, 0, 0])
    assert np.allclose(fixed.obj.T_base_object[:3, :3], np.eye(3))
    assert "viewpoint_score" not in fixed.report.metrics


def _search_from_scratch(mesh, toward, exclude):
    """The search as first written: every candidate scored, one reference and flip at a time."""
    pts, r = vp._points(mesh)
    refs = [img for name, imgs in vp._references().items() if name != exclude for img in imgs]
    cands = np.vstack([toward, vp._directions()])
    areas, distinct = [], []
    for d in cands:
        img = vp.silhouette(pts, d, r)
        areas.append(img.sum())
        n = vp._normalized(img)
        ious = []
        for ref in refs:
            best = 0.0
            for f in (n, n[::-1], n[:, ::-1], n[::-1, ::-1]):
                for g in (f, f.T):
                    union = np.logical_or(g, ref).sum()
                    best = max(best, np.logical_and(g, ref).sum() / union if union else 0.0)
            ious.append(float(best))
        distinct.append(1.0 - max(ious, default=0.0))
    areas = np.array(areas, float) / max(max(areas), 1)
    scores = 0.5 * areas + 0.5 * np.array(distinct)
    k = int(np.argmax(scores))
    if scores[0] >= scores[k] - vp.TIE:
        k = 0
    R = vp._basis(toward) @ vp._basis(cands[k]).T if k else np.eye(3)
    return vp.View(cands[k], R, float(scores[k]), float(areas[k]), float(distinct[k]))


def _same(a, b):
    return (
        np.array_equal(a.direction, b.direction)
        and np.array_equal(a.rotation, b.rotation)
        and (a.score, a.area, a.distinct) == (b.score, b.area, b.distinct)
    )


@pytest.fixture
def cold(monkeypatch):
    """Empty view caches for the test (the module's are restored after it)."""
    monkeypatch.setattr(vp, "_CACHE", {})
    monkeypatch.setattr(vp, "_FIXED", {})


def test_cached_scores_give_the_search_from_scratch(cold):
    """The fixed candidates' scores kept per mesh, recombined with a new direction's, give the
    very same view as scoring every candidate afresh (bit for bit), cold or warm."""
    rng = np.random.default_rng(1)
    towards = [np.array([1.0, 0, 0]), np.array([0, 0, 1.0])] + list(rng.normal(size=(3, 3)))
    for name, exclude in (("cone", "cone"), ("torus", None), ("box", "box")):
        mesh = _mesh(name)
        for toward in towards:
            unit = toward / np.linalg.norm(toward)  # as best_view does
            expected = _search_from_scratch(mesh, unit, exclude)
            vp._FIXED.clear()
            assert _same(vp._best_view(mesh, unit, exclude), expected), (name, toward)
            assert _same(vp._best_view(mesh, unit, exclude), expected)  # warm _FIXED
            assert _same(best_view(mesh, toward, exclude), expected)


def test_the_caches_tell_meshes_directions_and_exclusions_apart(cold):
    cone, fat = _mesh("cone"), _mesh("cone", height=0.6)
    toward = np.array([0.9, 0.3, 0.3])
    for mesh in (cone, fat):
        for d in (toward, toward + [0.0, 1e-3, 0.0]):
            unit = d / np.linalg.norm(d)
            for exclude in ("cone", None):
                view = best_view(mesh, d, exclude)
                assert _same(view, _search_from_scratch(mesh, unit, exclude))
                assert np.allclose(view.rotation @ view.direction, unit, atol=1e-9)
    assert len(vp._FIXED) == 4 and len(vp._CACHE) == 8
    assert not np.array_equal(
        vp._FIXED[(vp._digest(cone), None)].points, vp._FIXED[(vp._digest(fat), None)].points
    )
