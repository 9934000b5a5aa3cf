"""Viewpoint search: the most identifiable view, turned to the audience."""

import numpy as np
import pytest
import yaml

import optgesture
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
