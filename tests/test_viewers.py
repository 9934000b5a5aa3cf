"""The audience: viewer cameras, perspective image planes, defaults and grids."""

import numpy as np
import pytest

from optgesture.errors import SpecError
from optgesture.legibility.viewers import camera, make_audience
from optgesture.spec.audience import AudienceSpec

TARGET = np.array([0.6, 0.0, 0.8])


def _audience(**kw):
    return make_audience(AudienceSpec(**kw), "s.yaml", TARGET, 0.3, TARGET + [1.5, 0, 0])


def test_camera_is_a_rotation_looking_at_the_target():
    for eye in ([2.0, 0.0, 1.5], [0.6, 2.0, 0.8], [-1.0, -1.0, 0.2], [0.6, 0.0, 3.0]):
        R, depth = camera(np.array(eye), TARGET)
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-12) and np.isclose(abs(np.linalg.det(R)), 1)
        assert np.allclose(R[:, 2] * depth, TARGET - eye)


def test_projection_in_metres_at_the_target_depth():
    (v,) = _audience().viewers
    right, up = v.R_base_cam[:, 0], v.R_base_cam[:, 1]
    xy = v.project(np.array([TARGET, TARGET + 0.1 * right, TARGET + 0.05 * up]))
    assert np.allclose(xy, [[0, 0], [0.1, 0], [0, 0.05]], atol=1e-12)
    # twice as far along the line of sight: half the size (perspective)
    far = v.eye + 2 * (TARGET + 0.1 * right - v.eye)
    assert np.allclose(v.project(far[None]), [[0.1, 0.0]], atol=1e-12)
    assert np.isnan(v.project(v.eye - v.R_base_cam[:, 2])).all()  # behind the eye


def test_default_viewer_stands_in_front():
    (v,) = _audience().viewers
    assert np.allclose(v.eye, TARGET + [1.5, 0, 0]) and np.allclose(v.direction, [1, 0, 0])


def test_area_is_a_grid_and_combines():
    aud = _audience(area={"centre": [2.0, 0.0, 1.2], "size": [0.0, 2.0], "n": [1, 5]})
    eyes = np.array([v.eye for v in aud.viewers])
    assert len(eyes) == 5 and np.allclose(eyes[:, 1], np.linspace(-1, 1, 5))
    assert np.allclose(aud.weights, 0.2)
    worst = _audience(
        viewers=[{"position": [2, 0, 1]}, {"position": [2, 1, 1], "weight": 3}], combine="worst"
    )
    assert worst.reduce([0.1, 0.3]) == 0.3 and worst.reduce([0.1, 0.3], worst="min") == 0.1
    mean = _audience(viewers=[{"position": [2, 0, 1]}, {"position": [2, 1, 1], "weight": 3}])
    assert np.isclose(mean.reduce([0.1, 0.3]), 0.25)


def test_across_projector_removes_the_line_of_sight():
    (v,) = _audience().viewers
    pts = TARGET + np.random.default_rng(0).normal(scale=0.1, size=(5, 3))
    Q = v.across(pts)
    u = (pts - v.eye) / np.linalg.norm(pts - v.eye, axis=1, keepdims=True)
    assert np.allclose(np.einsum("nij,nj->ni", Q, u), 0, atol=1e-12)
    assert np.allclose(np.einsum("nij,njk->nik", Q, Q), Q, atol=1e-12)


def test_viewer_inside_the_object():
    with pytest.raises(SpecError, match=r"audience\.viewers\[0\]\.position.*inside the object"):
        _audience(viewers=[{"position": [0.7, 0.0, 0.8]}])
