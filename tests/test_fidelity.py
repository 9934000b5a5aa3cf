"""Viewer-projected shape fidelity (symmetric Chamfer over the projected size)."""

import numpy as np

from optgesture.legibility.fidelity import fidelity
from optgesture.legibility.viewers import make_audience
from optgesture.spec.audience import AudienceSpec

TARGET = np.array([0.6, 0.0, 0.8])


def _viewer():
    aud = make_audience(AudienceSpec(), "s.yaml", TARGET, 0.3, TARGET + [1.5, 0, 0])
    return aud.viewers[0]


def _circle(r: float, n: int = 400) -> np.ndarray:
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return TARGET + np.column_stack([np.zeros(n), r * np.cos(a), r * np.sin(a)])


def test_the_shape_itself_is_perfect():
    shape = _circle(0.15)
    assert fidelity(_viewer(), shape, shape) < 1e-12


def test_an_offset_path_costs_its_offset_over_the_size():
    """A circle shifted sideways by d in the image plane: both mean nearest distances lie
    between 0 and d, and the score grows with d."""
    v, shape = _viewer(), _circle(0.15)
    right = v.R_base_cam[:, 0]
    scores = [fidelity(v, shape + d * right, shape) for d in (0.0, 0.01, 0.03, 0.06)]
    assert scores[0] < 1e-12 and np.all(np.diff(scores) > 0)
    assert scores[2] <= 0.03 / 0.3 + 1e-9


def test_depth_errors_are_nearly_invisible():
    v, shape = _viewer(), _circle(0.15)
    depth = v.R_base_cam[:, 2]
    side = fidelity(v, shape + 0.03 * v.R_base_cam[:, 0], shape)
    along = fidelity(v, shape + 0.03 * depth, shape)  # only the perspective scale changes
    assert along < 0.2 * side  # measured 0.0098 against 0.0636


def test_a_path_that_draws_half_the_shape():
    shape = _circle(0.15)
    half = shape[: len(shape) // 2]
    assert fidelity(_viewer(), half, shape) > 0.05  # the missing half is far from the path
