"""Read-only arrays in the objects the caches share."""

import dataclasses

import numpy as np
import pytest

from optgesture.collision.model import collision_model, verification_model
from optgesture.readonly import read_only


@dataclasses.dataclass(frozen=True)
class Inner:
    values: np.ndarray
    label: str = "inner"


@dataclasses.dataclass
class Outer:
    inner: Inner
    table: dict
    rows: list


def test_every_array_at_any_depth():
    a, b, c, d = (np.arange(3.0) for _ in range(4))
    outer = Outer(Inner(a), {"k": (b, [c])}, [d, "text", 3])
    assert read_only(outer) is outer
    for x in (a, b, c, d):
        with pytest.raises(ValueError, match="read-only"):
            x[0] = 1.0
    np.testing.assert_array_equal(a, [0.0, 1.0, 2.0])


def test_a_structure_that_contains_itself():
    loop: list = [np.zeros(2)]
    loop.append(loop)
    read_only(loop)
    assert not loop[0].flags.writeable


def test_the_collision_models_arrays(pr2):
    for model in (collision_model(pr2), verification_model(pr2)):
        for a in (model.active, model.active_pair, model.geometry.centres, model.geometry.radii):
            assert not a.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            model.geometry.radii[0] = 0.0
