"""The scene's first stages: the robot named by the spec, the object built, sized and placed."""

import numpy as np
import pytest

from optgesture import pipeline
from optgesture.errors import SpecError
from optgesture.pipeline.objects import keyframe_points, mesh_path, place_object, resolve_robot
from optgesture.spec import spec_from_dict, spec_from_yaml
from tests.utils import FLAT_SQUARE_OBJ, PROBLEMS, check_spec, write_yaml

RZ90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # 90 deg about z


def _place(pr2, **obj):
    return place_object(spec_from_dict({"robot": "pr2", "object": obj}), pr2)


def test_a_primitive_is_sized_by_its_largest_extent_and_placed(pr2):
    o = _place(
        pr2,
        primitive="box",
        params={"x": 1, "y": 2, "z": 4},
        size=0.3,
        centre=[0.6, 0.1, 0.8],
        rotation_deg=[0, 0, 90],
    )
    assert o.source == "primitive:box" and o.size == 0.3
    assert np.allclose(o.mesh.extents, [0.075, 0.15, 0.3])  # 1 : 2 : 4, the largest 0.3 m
    assert np.allclose(o.mesh.bounds.mean(axis=0), 0.0)  # centred in its own frame
    assert np.allclose(o.T_base_object[:3, :3], RZ90, atol=1e-12)
    assert np.array_equal(o.T_base_object[:3, 3], [0.6, 0.1, 0.8])
    assert np.array_equal(o.T_base_object[3], [0, 0, 0, 1])


def test_unset_size_and_centre_are_the_robots_gesture_space(pr2):
    o = _place(pr2, primitive="sphere")
    space = pr2.config.gesture_space
    assert o.size == space.size and max(o.mesh.extents) == pytest.approx(space.size)
    assert np.array_equal(o.T_base_object[:3, 3], space.centre)
    assert np.array_equal(o.T_base_object[:3, :3], np.eye(3))


def test_simplify_to_the_bounding_box(pr2):
    o = _place(pr2, primitive="cone", simplify="box")
    assert len(o.mesh.vertices) == 8 and max(o.mesh.extents) == pytest.approx(0.3)


@pytest.mark.parametrize(
    ("obj", "key", "mention"),
    [
        ({"primitive": "cube"}, "object.primitive", "valid primitives are: box, cone,"),
        ({"primitive": "box", "params": {"radius": 1}}, "object.params", "has: x, y, z"),
        ({"primitive": "sphere", "params": {"x": 1}}, "object.params", "takes no parameters"),
    ],
)
def test_primitive_errors_name_the_key(pr2, obj, key, mention):
    with pytest.raises(SpecError) as info:
        place_object(spec_from_dict({"object": obj}, source="mine.yaml"), pr2)
    assert (info.value.source, info.value.key) == ("mine.yaml", key)
    assert mention in str(info.value)


def test_keyframes_one_position_per_hand_scaled_to_the_size(pr2):
    kf = [[[0, 0.1, 0], [0, -0.1, 0]], [[0.2, 0.1, 0], [0.2, -0.1, 0]]]  # 0.2 m extent
    loaded = spec_from_dict({"object": {"keyframes": kf, "size": 0.4}})
    assert np.allclose(keyframe_points(loaded, pr2), 2 * np.asarray(kf))
    bad = spec_from_dict({"object": {"keyframes": [kf[0], [[0, 0, 0]]]}}, source="use.yaml")
    with pytest.raises(SpecError, match="1 positions; robot pr2 has 2 hands") as info:
        keyframe_points(bad, pr2)
    assert info.value.key == "object.keyframes[1]"
    placed = place_object(loaded, pr2)
    assert placed.source == "keyframes"
    assert np.array_equal(placed.T_base_object[:3, 3], pr2.config.gesture_space.centre)


def test_an_unknown_robot_lists_the_bundled_ones():
    loaded = spec_from_dict({"robot": "r2d2", "object": {"primitive": "sphere"}})
    with pytest.raises(SpecError, match="pr2") as info:
        resolve_robot(loaded)
    assert info.value.key == "robot"


def test_a_relative_mesh_path_starts_from_the_spec_folder(tmp_path):
    loaded = spec_from_dict({"object": {"mesh": "meshes/a.obj"}}, base_dir=tmp_path)
    assert mesh_path(loaded) == tmp_path / "meshes/a.obj"
    absolute = spec_from_dict({"object": {"mesh": str(PROBLEMS / "b.obj")}}, base_dir=tmp_path)
    assert mesh_path(absolute) == PROBLEMS / "b.obj"


def test_mesh_path_is_relative_to_the_spec_file(tmp_path, monkeypatch):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "flat.obj").write_text(FLAT_SQUARE_OBJ)
    path = write_yaml(
        tmp_path,
        "object: {mesh: meshes/flat.obj}\nsampling: {mode: outline, n: 8, "
        "view_direction: [0, 0, 1]}\n",
    )
    monkeypatch.chdir(PROBLEMS)  # elsewhere
    assert check_spec(path).n_tuples == 4


def test_stage_errors_of_in_memory_specs_name_the_source():
    loaded = spec_from_yaml("robot: r2d2\nobject: {primitive: sphere}\n", source="mine.yaml")
    with pytest.raises(SpecError) as info:
        pipeline.resolve_robot(loaded)
    assert (info.value.source, info.value.key) == ("mine.yaml", "robot")
