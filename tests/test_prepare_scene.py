"""The scene: one preparation that solve and validate share (optgesture/pipeline/scene.py)."""

import dataclasses

import numpy as np
import pytest

import optgesture
from optgesture.pipeline.objects import place_object, resolve_robot
from optgesture.pipeline.scene import Scene, prepare_scene
from optgesture.spec import load_spec

from .utils import PROBLEMS


@pytest.fixture(scope="module")
def cone():  # turned by the viewpoint search: validate once skipped the turn
    path = PROBLEMS / "pr2_cone.yaml"
    return prepare_scene(load_spec(path)), optgesture.solve(path)


def test_the_scene_is_what_solve_started_from(cone):
    scene, result = cone
    assert result.verified
    assert np.array_equal(scene.obj.T_base_object, result.obj.T_base_object)
    assert np.array_equal(scene.goals.positions, result.goals.positions)
    assert np.array_equal(scene.samples.points, result.samples.points)
    assert scene.loaded.spec == result.loaded.spec  # the chosen view filled in, as solved


def test_the_scene_turns_the_object_as_solve_does(cone):
    scene, _ = cone
    loaded = load_spec(PROBLEMS / "pr2_cone.yaml")
    placed = place_object(loaded, resolve_robot(loaded))  # before the viewpoint search
    assert scene.view is not None
    assert not np.allclose(placed.T_base_object[:3, :3], scene.obj.T_base_object[:3, :3])
    assert loaded.spec.object.rotation_deg is None
    assert scene.loaded.spec.object.rotation_deg is not None


def test_the_scene_is_frozen(cone):
    scene, _ = cone
    assert isinstance(scene, Scene)
    with pytest.raises(dataclasses.FrozenInstanceError):
        scene.robot = None
