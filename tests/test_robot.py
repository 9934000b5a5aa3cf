import numpy as np
import pinocchio as pin
import pytest
import yaml

from optgesture.errors import RobotConfigError, UnknownNameError
from optgesture.robot.config import ROBOTS_DIR, bundled_robots
from optgesture.robot.model import load_robot
from optgesture.robot.reach import arm_reach, unreachable

from .utils import write_robot_config


def test_bundled_robots():
    assert {"pr2", "baxter"} <= set(bundled_robots())


@pytest.mark.parametrize("name", ["pr2", "baxter"])
def test_reduced_to_arm_joints(name):
    r = load_robot(name)
    arm = [j for ee in r.config.end_effectors for j in ee.joints]
    assert sorted(r.joint_names) == sorted(arm)
    assert r.nv == 14 and r.n_effectors == 2
    # limits come from the URDF
    full = r.full_model
    for i, jn in enumerate(r.joint_names):
        jm = full.joints[full.getJointId(jn)]
        if jm.nq == 1:
            assert r.lower[i] == pytest.approx(full.lowerPositionLimit[jm.idx_q])
            assert r.upper[i] == pytest.approx(full.upperPositionLimit[jm.idx_q])
        assert r.velocity_limits[i] == pytest.approx(full.velocityLimit[jm.idx_v])
    assert np.all(r.acceleration_limits > 0)
    assert np.all((r.rest >= r.lower) & (r.rest <= r.upper))


def test_reduced_model_matches_full_model():
    """Locked joints keep their configured value: the reduced FK equals the full FK."""
    r = load_robot("pr2")
    rng = np.random.default_rng(0)
    full = r.full_model
    data = full.createData()
    for _ in range(20):
        a = np.clip(rng.uniform(-2, 2, r.nv), r.lower, r.upper)
        q = pin.neutral(full)
        for i, jn in enumerate(r.joint_names):
            jm = full.joints[full.getJointId(jn)]
            if jm.nq == 2:
                q[jm.idx_q : jm.idx_q + 2] = np.cos(a[i]), np.sin(a[i])
            else:
                q[jm.idx_q] = a[i]
        pin.framesForwardKinematics(full, data, q)
        for e, T in enumerate(r.frame_poses(a)):
            T_full = data.oMf[full.getFrameId(r.effector_frames[e])]
            assert np.allclose(T.translation, T_full.translation, atol=1e-12)


def test_rest_hands_are_on_their_sides():
    for name in ("pr2", "baxter"):
        r = load_robot(name)
        left, right = (T.translation for T in r.frame_poses(r.rest))
        assert left[1] > 0.1 and right[1] < -0.1


def test_reach():
    r = load_robot("pr2")
    shoulders, reach = arm_reach(r)
    assert np.allclose(shoulders[:, 1], [0.188, -0.188])
    assert 0.9 < reach[0] < 1.1
    far = np.array([[[3.0, 0.2, 0.8], [0.6, -0.2, 0.8]]])
    out = unreachable(r, far)
    assert len(out) == 1 and out[0]["end_effector"] == "left"
    assert out[0]["excess"] == pytest.approx(np.linalg.norm(far[0, 0] - shoulders[0]) - reach[0])


def _set(path, value):
    def edit(cfg):
        node = cfg
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value

    return edit


@pytest.mark.parametrize(
    ("edit", "key", "words"),
    [
        (
            _set(["end_effectors", 0, "frame"], "l_hand"),
            "end_effectors[0].frame",
            "unknown frame 'l_hand'; robot pr2 has: ",
        ),
        (
            _set(["end_effectors", 1, "joints", 2], "r_elbow"),
            "end_effectors[1].joints[2]",
            "unknown joint 'r_elbow'",
        ),
        (
            _set(["end_effectors", 0, "joints", 0], "head_pan_joint"),
            "end_effectors[0].joints[0]",
            "does not move frame",
        ),
        (
            _set(["end_effectors", 0, "joints", 0], "r_shoulder_pan_joint"),
            "end_effectors",
            "joints shared by several end-effectors",
        ),
        (_set(["rest", "l_elbow_flex_joint"], 1.0), "rest.l_elbow_flex_joint", "outside"),
        (_set(["urdf"], "missing.urdf"), "urdf", "URDF not found"),
        (_set(["base_frame"], "nowhere"), "base_frame", "unknown frame 'nowhere'"),
        (
            _set(["limits", "default_acceleration"], -1),
            "limits.default_acceleration",
            "greater than 0",
        ),
        (_set(["gesture_space", "size"], 0), "gesture_space.size", "greater than 0"),
        (_set(["colour"], "red"), "colour", "unknown key"),
        (
            _set(["dynamics", "gravity"], "springs"),
            "dynamics.gravity",
            "'motors' or 'counterbalanced'",
        ),
        (
            _set(["dynamics", "effort_limits"], {"l_elbow": 5.0}),
            "dynamics.effort_limits.l_elbow",
            "unknown arm joint 'l_elbow'; robot pr2 has: l_elbow_flex_joint",
        ),
        (
            _set(["dynamics", "effort_limits"], {"l_elbow_flex_joint": 0}),
            "dynamics.effort_limits.l_elbow_flex_joint",
            "greater than 0",
        ),
        (
            _set(["dynamics", "effort_limits"], "sdf"),
            "dynamics.effort_limits",
            "must be 'urdf' or a mapping of arm joints to effort limits [Nm] (got 'sdf')",
        ),
        (
            _set(["dynamics", "counterbalanced_joints"], ["l_shoulder_lift_joint"]),
            "dynamics",
            "counterbalanced_joints apply with gravity: motors",
        ),
        (
            _set(["dynamics"], {"gravity": "motors", "counterbalanced_joints": ["head_pan_joint"]}),
            "dynamics.counterbalanced_joints[0]",
            "unknown arm joint 'head_pan_joint'",
        ),
        (
            _set(["end_effectors", 0, "approach_axis"], [0, 0, 0]),
            "end_effectors[0].approach_axis",
            "non-zero",
        ),
    ],
)
def test_bad_robot_configs(tmp_path, edit, key, words):
    p = write_robot_config(tmp_path, edit)
    with pytest.raises(RobotConfigError) as info:
        load_robot(p)
    msg = str(info.value)
    assert msg.startswith(f"{p}: {key}: "), msg
    assert words in msg
    assert "\n" not in msg


def test_unknown_robot_lists_choices():
    with pytest.raises(UnknownNameError, match=r"unknown robot 'r2d2'; .* baxter, .*pr2"):
        load_robot("r2d2")


def test_urdf_from_user_path(tmp_path):
    src = load_robot("baxter").urdf_path
    (tmp_path / "my.urdf").write_text(src.read_text())
    p = write_robot_config(tmp_path, lambda c: None)
    cfg = yaml.safe_load((ROBOTS_DIR / "baxter.yaml").read_text())
    cfg["urdf"] = "my.urdf"
    p.write_text(yaml.safe_dump(cfg))
    r = load_robot(p)
    assert r.urdf_path == tmp_path / "my.urdf" and r.nv == 14


def test_configurations_is_q_from_angles_vectorized():
    r = load_robot("pr2")
    rng = np.random.default_rng(4)
    A = np.clip(rng.uniform(-3, 3, (7, r.nv)), r.lower, r.upper)
    Q = r.configurations(A)
    assert Q.shape == (7, r.model.nq)
    for a, q in zip(A, Q, strict=True):
        assert np.array_equal(q, r.q_from_angles(a))


# --- the cached robot is read-only ----------------------------------------------------------

ARRAYS = (
    "continuous",
    "lower",
    "upper",
    "velocity_limits",
    "acceleration_limits",
    "effort_limits",
    "rest",
    "approach_axes",
)


def test_a_loaded_robots_arrays_are_read_only():
    r = load_robot("pr2")
    for name in ARRAYS:
        with pytest.raises(ValueError, match="read-only"):
            getattr(r, name)[0] = 0
    for joints in r.effector_joints:
        with pytest.raises(ValueError, match="read-only"):
            joints[0] = 0
    with pytest.raises(ValueError, match="read-only"):
        r.velocity_limits *= 0.5
    assert load_robot("pr2") is r  # the one every later load gets, unchanged
    assert r.velocity_limits[0] > 0 and np.all(r.acceleration_limits > 0)


def test_a_solve_after_an_attempted_write_is_unchanged():
    from optgesture.pipeline import solve

    from .utils import DATA

    before = solve(DATA / "pr2_ball_fast.yaml")
    with pytest.raises(ValueError, match="read-only"):
        before.robot.velocity_limits[0] = 0.05  # 5% of the shoulder pan's: a slower stroke
    after = solve(DATA / "pr2_ball_fast.yaml")
    assert after.robot is before.robot
    np.testing.assert_array_equal(after.timed.positions, before.timed.positions)
    assert after.timed.duration == before.timed.duration
