"""The goal tuples: the samples grouped and ordered, every error naming its YAML key; reach."""

import numpy as np
import pytest

from optgesture import pipeline
from optgesture.errors import SpecError, UnreachableTargetsError
from optgesture.pipeline.goals import make_goals
from optgesture.spec import spec_from_dict
from tests.utils import check_spec, is_one_line, write_yaml


def _raises(path, error: type[Exception] = SpecError):
    with pytest.raises(error) as info:
        check_spec(path)
    return info.value


def _stages(pr2, technique="points", **sections):
    """The spec (a 0.3 m ball, 8 samples) and the stages before the goals."""
    data = {"robot": "pr2", "object": {"primitive": "sphere"}, "sampling": {"n": 8}}
    data["depiction"] = {"technique": technique}
    for dotted, value in sections.items():
        part, key = dotted.split("__")
        data.setdefault(part, {})[key] = value
    loaded = spec_from_dict(data, source="goals.yaml")
    obj = pipeline.place_object(loaded, pr2)
    return loaded, pr2, obj, pipeline.sample_object(loaded, obj, pr2)


@pytest.mark.parametrize(
    ("technique", "sections", "key", "mention"),
    [
        ("points", {"goals__tuples": [[0, 1], [2, 9]]}, "goals.tuples", "index 9 out of range"),
        ("points", {"goals__order": [0, 0, 1, 2]}, "goals.order", "missing [3], duplicated [0]"),
        ("points", {"sampling__n": 7}, "sampling.n", "use N=6 or N=8"),
        ("points", {"goals__tuples": [[0, 1]]}, "sampling.n", "a stroke needs at least 2"),
        ("points", {"optimization__knots": 3}, "optimization.knots", "use at least 4"),
        ("trace", {"goals__tuples": [[0, 1], [2, 3]]}, "goals.tuples", "draws its strokes"),
        ("trace", {"goals__order": [1, 0, 2, 3]}, "goals.order", "draws its strokes"),
    ],
)
def test_errors_name_the_yaml_key(pr2, technique, sections, key, mention):
    stages = _stages(pr2, technique, **sections)
    with pytest.raises(SpecError) as info:
        make_goals(*stages)
    assert (info.value.source, info.value.key) == ("goals.yaml", key)
    assert mention in str(info.value) and is_one_line(str(info.value))


def test_manual_tuples_in_their_order(pr2):
    loaded, robot, obj, samples = _stages(pr2, goals__tuples=[[1, 0], [3, 2]], goals__order=[1, 0])
    goals = make_goals(loaded, robot, obj, samples)
    assert goals.indices.tolist() == [[3, 2], [1, 0]]
    T = obj.T_base_object
    assert np.allclose(goals.positions[0, 0], T[:3, :3] @ samples.points[3] + T[:3, 3])


def test_trace_knots_are_the_tuples_hand_by_hand(pr2):
    goals = make_goals(*_stages(pr2, "trace"))
    assert goals.indices.tolist() == [[0, 1], [2, 3], [4, 5], [6, 7]]


# --- through the stages before them (what validate runs) --------------------------------


def test_unreachable_targets_are_all_listed(tmp_path):
    centre = np.array([3.0, 0.0, 0.8])
    path = write_yaml(tmp_path, "object: {primitive: sphere, centre: [3.0, 0, 0.8]}\n")
    exc = _raises(path, UnreachableTargetsError)
    assert isinstance(exc, SpecError)
    assert (exc.source, exc.key) == (str(path), "object.centre")
    # 32 samples, 16 pairs: every target of both hands is listed, once
    listed = {(t["tuple"], t["end_effector"]) for t in exc.targets}
    assert len(exc.targets) == 32
    assert listed == {(m, e) for m in range(16) for e in ("left", "right")}
    for t in exc.targets:
        assert t["excess"] > 1.0  # [m]; the sphere is ~2 m out of reach
        p = np.asarray(t["position"])
        assert p.shape == (3,)
        assert 0.14 <= np.linalg.norm(p - centre) <= 0.15 + 1e-9  # on the 0.3 m ball
    assert is_one_line(str(exc))


def test_some_targets_out_of_reach_blame_the_size(tmp_path):
    # no centre given: the object is too big for the default gesture space
    spec = "object: {primitive: sphere, size: 3.0}\nsampling: {mode: surface}\n"  # points
    path = write_yaml(tmp_path, spec)
    exc = _raises(path, UnreachableTargetsError)
    assert exc.key == "object.size"
    assert 0 < len(exc.targets) < 32
    assert f"{len(exc.targets)} of 32 targets" in str(exc)
    assert all(t["end_effector"] in ("left", "right") for t in exc.targets)


def test_manual_tuples_need_not_be_a_multiple_of_the_arms(tmp_path):
    # with manual tuples N is free: 5 samples, two pairs, one sample unused
    spec = "object: {primitive: sphere}\nsampling: {n: 5}\ngoals: {tuples: [[0, 1], [2, 3]]}\n"
    goals = check_spec(write_yaml(tmp_path, spec))
    assert goals.n_tuples == 2


def test_knots_at_least_the_tuples_are_fine(tmp_path):
    spec = "object: {primitive: sphere}\nsampling: {n: 8}\noptimization: {knots: 4}\n"
    assert check_spec(write_yaml(tmp_path, spec)).n_tuples == 4
