"""What the hands draw: each hand's side of the sagittal plane, mirror pairs, the canvas."""

import numpy as np
import pytest

from optgesture import pipeline
from optgesture.errors import SpecError
from optgesture.pipeline.drawing import (
    canvas_of,
    effector_sides,
    hands_span,
    mirror_plane,
    uses_strokes,
)
from optgesture.robot.model import load_robot
from optgesture.spec import spec_from_dict

from .utils import PROBLEMS, baseline_problem, write_robot_config


def _ball(technique="points", **sections):
    data = baseline_problem("pr2_ball")
    data["depiction"] = {"technique": technique}
    for dotted, value in sections.items():
        part, key = dotted.split("__")
        data.setdefault(part, {})[key] = value
    return spec_from_dict(data, source="ball.yaml", base_dir=PROBLEMS)


@pytest.mark.parametrize("name", ["pr2", "baxter"])
def test_each_hand_on_its_side_of_the_sagittal_plane(name):
    robot = load_robot(name)
    sides = effector_sides(robot)
    at_rest = [T.translation for T in robot.frame_poses(robot.rest)]
    for hand, side, p in zip(robot.effector_names, sides, at_rest, strict=True):
        assert side == pytest.approx(p[1])  # the plane y = 0, its normal +y: the hand's y
        assert (side > 0) == hand.startswith("left")


def test_the_sides_follow_the_planes_normal_and_point(tmp_path):
    def flip(cfg):
        cfg["sagittal"] = {"point": [0.0, 0.1, 0.0], "normal": [0.0, -2.0, 0.0]}

    robot = load_robot(write_robot_config(tmp_path, flip))
    left, right = (T.translation[1] for T in robot.frame_poses(robot.rest))
    assert np.allclose(effector_sides(robot), [0.1 - left, 0.1 - right])  # unit normal -y


def test_a_ball_on_the_plane_is_mirror_symmetric_off_it_not(pr2):
    loaded = _ball()
    on = pipeline.place_object(loaded, pr2)
    point, normal = mirror_plane(pr2, on)
    assert np.allclose(normal, [0.0, 1.0, 0.0]) and np.allclose(point, -on.T_base_object[:3, 3])
    off = pipeline.place_object(_ball(object__centre=[0.6, 0.08, 0.79]), pr2)
    assert mirror_plane(pr2, off) is None


def test_symmetric_object_gives_exact_mirror_pairs(pr2):
    loaded = _ball()
    obj = pipeline.place_object(loaded, pr2)
    samples = pipeline.sample_object(loaded, obj, pr2)
    goals = pipeline.make_goals(loaded, pr2, obj, samples)
    left, right = goals.positions[:, 0], goals.positions[:, 1]
    assert np.allclose(left * [1, -1, 1], right, atol=1e-9)
    assert np.all(left[:, 1] > 0)


@pytest.mark.parametrize(
    "change", [{"sampling__mirror": "off"}, {"object__centre": [0.6, 0.08, 0.79]}]
)
def test_mirror_off_and_off_centre_objects_are_not_mirrored(pr2, change):
    loaded = _ball(**change)
    obj = pipeline.place_object(loaded, pr2)
    samples = pipeline.sample_object(loaded, obj, pr2)
    pts = samples.points @ obj.T_base_object[:3, :3].T + obj.T_base_object[:3, 3]
    mirrored = pts * [1, -1, 1]
    d = np.linalg.norm(pts[:, None] - mirrored[None], axis=2).min(axis=1)
    assert d.max() > 1e-3  # not a mirror-symmetric point set


def test_the_canvas_splits_the_targets_among_the_hands(pr2):
    loaded = _ball("trace")
    assert uses_strokes(loaded) and not uses_strokes(_ball("outline"))
    canvas = canvas_of(loaded, pipeline.place_object(loaded, pr2), pr2)
    assert canvas.knots == 16 and np.array_equal(canvas.sides, effector_sides(pr2))
    opt = loaded.spec.optimization
    want = opt.hand_distance(pr2.config.min_effector_distance) + opt.separation_margin
    assert canvas.separation == want
    assert canvas.span == hands_span(pr2) > 1.0  # [m] the shoulders apart and both arms


@pytest.mark.parametrize("n", [2, 7])
def test_a_count_the_hands_cannot_share_names_sampling_n(pr2, n):
    loaded = _ball("trace", sampling__n=n)
    with pytest.raises(SpecError, match=f"{n} targets: use a multiple of 2 hands") as info:
        canvas_of(loaded, pipeline.place_object(loaded, pr2), pr2)
    assert info.value.key == "sampling.n"
