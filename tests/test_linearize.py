"""Linearized collision constraints: the sphere culling changes nothing.

(Coal's depth of intersecting hulls depends on its previous queries of the pair, to ~1e-17 m:
hence the tolerance.)
"""

from __future__ import annotations

import numpy as np
import pytest

from optgesture.collision import collision_model
from optgesture.collision import linearize as lin_mod
from optgesture.collision.sampling import random_angles


@pytest.mark.parametrize("activation", [0.0, 0.02, 0.05, 0.2])
def test_culled_linearization_matches_all_pairs(pr2, monkeypatch, activation):
    model = collision_model(pr2)
    angles = np.vstack([pr2.rest, random_angles(pr2, 12, seed=11)])
    culled = lin_mod.linearize(pr2, model, angles, activation)
    near = lin_mod._near(pr2, model, angles, lin_mod.active_pairs(model), activation)
    if activation > 0.0:
        assert 0 < near.sum() < near.size  # some pairs are culled, some are not
    monkeypatch.setattr(
        lin_mod, "_near", lambda r, m, a, pairs, b: np.ones((len(a), len(pairs)), bool)
    )
    every = lin_mod.linearize(pr2, model, angles, activation)
    assert [(x.sample, x.pair) for x in culled] == [(x.sample, x.pair) for x in every]
    for a, b in zip(culled, every, strict=True):
        assert a.distance == pytest.approx(b.distance, abs=1e-12)
        np.testing.assert_allclose(a.gradient, b.gradient, atol=1e-12)
