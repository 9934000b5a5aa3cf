"""Every real-world mesh of tests/data/objects, traced in both modes, as a user would."""

import numpy as np
import pytest

import optgesture
from optgesture.spec import spec_from_dict

from .utils import DATA

MESHES = sorted((DATA / "objects").glob("*.obj"))


@pytest.mark.parametrize("mode", ["surface", "outline"])
@pytest.mark.parametrize("mesh", MESHES, ids=[m.stem for m in MESHES])
def test_real_mesh_gesture_verifies(mesh, mode):
    spec = {
        "robot": "pr2",
        "object": {"mesh": str(mesh), "size": 0.3},
        "sampling": {"mode": mode, "n": 24},
    }
    r = optgesture.solve(spec_from_dict(spec, source=mesh.name))
    assert r.verified, r.report.summary()
    assert max(r.obj.mesh.extents) == pytest.approx(0.3)
    attempts = r.path.stats.attempts
    # a re-solve only ever widens the margin of what failed before it
    for before, after in zip(attempts, attempts[1:], strict=False):
        if "effector_distance" in before.failed:
            assert after.separation_margin > before.separation_margin
        if "position_limits" in before.failed:
            assert after.limit_margin > before.limit_margin
        assert before.failed
    assert not attempts[-1].failed


def test_meshes_are_there():
    assert len(MESHES) == 6


def test_mesh_sampling_is_deterministic():
    spec = {
        "robot": "pr2",
        "object": {"mesh": str(MESHES[0]), "size": 0.3},
        "sampling": {"n": 16, "seed": 3},
    }
    a = optgesture.solve(spec_from_dict(spec))
    b = optgesture.solve(spec_from_dict(spec))
    assert np.array_equal(a.goals.positions, b.goals.positions)
    assert np.array_equal(a.timed.positions, b.timed.positions)
