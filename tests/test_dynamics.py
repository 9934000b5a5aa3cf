"""Joint torques against PyBullet's inverse dynamics and a hand computation; the effort check."""

import dataclasses
import re
import xml.etree.ElementTree as ET

import numpy as np
import pybullet as pb
import pytest
import yaml

from optgesture.robot.config import ROBOTS_DIR
from optgesture.robot.dynamics import gravity_on_motors, joint_torques
from optgesture.robot.model import load_robot
from optgesture.verify.dynamics import effort_check

from .utils import random_angles, write_robot_config

G = 9.81  # [m/s^2] Pinocchio's default gravity, along -z of the world


def _urdf_links(path):
    """The URDF's joints by child link, and its links' inertials (mass, centre of mass)."""
    root = ET.parse(path).getroot()

    def origin(el):
        o = el.find("origin")
        xyz = np.zeros(3) if o is None else np.array(o.get("xyz", "0 0 0").split(), float)
        rpy = np.zeros(3) if o is None else np.array(o.get("rpy", "0 0 0").split(), float)
        return xyz, rpy

    joints = {}
    for j in root.findall("joint"):
        axis = j.find("axis")
        joints[j.find("child").get("link")] = {
            "name": j.get("name"),
            "parent": j.find("parent").get("link"),
            "origin": origin(j),
            "axis": np.array((axis.get("xyz") if axis is not None else "1 0 0").split(), float),
        }
    inertials = {}
    for link in root.findall("link"):
        i = link.find("inertial")
        if i is not None:
            inertials[link.get("name")] = (float(i.find("mass").get("value")), origin(i)[0])
    return joints, inertials


def _rpy(rpy):
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    Ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    Rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def test_gravity_torque_of_the_horizontal_pr2_arm_by_hand():
    """Arm straight out in front (all joints at 0): the shoulder lift holds sum m_i g x_i.

    The links' poses are composed from the URDF's joint origins (every joint at zero), their
    masses and centres of mass read from the URDF: no Pinocchio involved.
    """
    r = load_robot("pr2")
    joints, inertials = _urdf_links(r.urdf_path)

    def pose(link):  # world pose of a link with every joint at 0 (the torso is locked at 0)
        if link not in joints:
            return np.eye(3), np.zeros(3)
        R, p = pose(joints[link]["parent"])
        xyz, rpy = joints[link]["origin"]
        return R @ _rpy(rpy), p + R @ xyz

    def below(link, joint):  # is link in the subtree that joint moves
        while link in joints:
            if joints[link]["name"] == joint:
                return True
            link = joints[link]["parent"]
        return False

    lift = "l_shoulder_lift_joint"
    child = next(c for c, j in joints.items() if j["name"] == lift)
    R_axis, p_axis = pose(child)
    axis = R_axis @ joints[child]["axis"]
    assert np.allclose(np.abs(axis), [0, 1, 0])  # horizontal: the arm swings up and down
    moment = np.zeros(3)  # of gravity about the shoulder lift, from the arm's links
    total = 0.0
    for link, (m, com) in inertials.items():
        if below(link, lift):
            R, p = pose(link)
            moment += np.cross(p + R @ com - p_axis, m * np.array([0.0, 0.0, -G]))
            total += m
    expected = -axis @ moment  # the motor holds the arm against it
    arm_horizontal = np.zeros(r.nv)
    tau = joint_torques(r, arm_horizontal[None], np.zeros((1, r.nv)), np.zeros((1, r.nv)), True)
    i = r.joint_names.index(lift)
    assert total > 10  # [kg] the whole arm and gripper hang on it
    assert abs(expected) > 40  # [Nm] over the URDF's 30 Nm: the real arm needs its springs
    assert tau[0, i] == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize(
    ("name", "locked"),
    [
        ("pr2", {"torso_lift_joint": 0.2, "l_gripper_l_finger_joint": 0.4, "head_pan_joint": 0.5}),
        ("baxter", {"head_pan": 0.3}),
    ],
)
def test_torques_agree_with_pybullet(tmp_path, name, locked):
    """PyBullet's inverse dynamics of the whole URDF (fixed base, gravity), other joints locked."""
    p = write_robot_config(tmp_path, lambda c: c.setdefault("locked", {}).update(locked), name)
    r = load_robot(p)
    _, inertials = _urdf_links(r.urdf_path)
    cid = pb.connect(pb.DIRECT)
    try:
        pb.setGravity(0, 0, -G, physicsClientId=cid)
        body = pb.loadURDF(
            str(r.urdf_path),
            useFixedBase=True,
            flags=pb.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=cid,
        )
        movable = []
        for j in range(pb.getNumJoints(body, physicsClientId=cid)):
            info = pb.getJointInfo(body, j, physicsClientId=cid)
            if info[12].decode() not in inertials:  # PyBullet gives such links 1 kg; URDF: 0
                pb.changeDynamics(
                    body, j, mass=0.0, localInertiaDiagonal=[0, 0, 0], physicsClientId=cid
                )
            if info[2] != pb.JOINT_FIXED:
                movable.append(info[1].decode())  # PyBullet's order of its joint vectors
        assert set(r.joint_names) < set(movable)
        rng = np.random.default_rng(3)
        for _ in range(5):
            a = random_angles(r, rng)
            v, acc = rng.uniform(-1.5, 1.5, r.nv), rng.uniform(-3, 3, r.nv)
            q = {n: locked.get(n, 0.0) for n in movable}  # others at 0 (Pinocchio's neutral)
            qd, qdd = dict.fromkeys(movable, 0.0), dict.fromkeys(movable, 0.0)
            for i, n in enumerate(r.joint_names):
                q[n], qd[n], qdd[n] = a[i], v[i], acc[i]
            ref = pb.calculateInverseDynamics(
                body,
                [q[n] for n in movable],
                [qd[n] for n in movable],
                [qdd[n] for n in movable],
                physicsClientId=cid,
            )
            ref = np.array([ref[movable.index(n)] for n in r.joint_names])
            tau = joint_torques(r, a[None], v[None], acc[None], gravity=True)[0]
            assert np.abs(tau - ref).max() <= 1e-6 * np.abs(ref).max(), (tau, ref)
    finally:
        pb.disconnect(cid)


def test_locked_links_load_the_arm():
    """The reduced model keeps the locked gripper fingers: its torques are the full model's."""
    r = load_robot("pr2")
    full = dataclasses.replace(r, model=r.full_model)  # every joint free, at its neutral
    # the full model's angle vector: every joint, the arm joints' at their places
    idx = [full.model.joints[full.model.getJointId(n)].idx_v for n in r.joint_names]
    fingers = [
        full.model.joints[j].idx_v
        for j in range(1, full.model.njoints)
        if "l_gripper" in full.model.names[j]
    ]
    wrist = r.joint_names.index("l_wrist_flex_joint")
    rng = np.random.default_rng(5)
    for a in (np.zeros(r.nv), random_angles(r, rng)):  # the first: arm out horizontally
        v, acc = rng.uniform(-1, 1, r.nv), rng.uniform(-2, 2, r.nv)
        tau = joint_torques(r, a[None], v[None], acc[None], True)[0]
        A, V, Acc = (np.zeros((1, full.model.nv)) for _ in range(3))
        A[0, idx], V[0, idx], Acc[0, idx] = a, v, acc
        ref = joint_torques(full, A, V, Acc, True)[0]
        assert np.allclose(tau, ref[idx], rtol=1e-12, atol=1e-10)
        assert len(fingers) == 6 and np.abs(ref[fingers]).max() > 1e-3  # they carry load
        if not a.any():  # the horizontal arm's wrist holds the gripper up
            assert abs(tau[wrist]) > 0.05  # [Nm]


def test_counterbalanced_arms_at_rest_need_no_torque():
    pr2, baxter = load_robot("pr2"), load_robot("baxter")
    assert not gravity_on_motors(pr2).any()
    on = gravity_on_motors(baxter)
    assert [baxter.joint_names[i] for i in np.flatnonzero(~on)] == ["left_s1", "right_s1"]
    for r in (pr2, baxter):
        zero = np.zeros((1, r.nv))
        tau = joint_torques(r, r.rest[None], zero, zero)[0]
        g = joint_torques(r, r.rest[None], zero, zero, gravity=True)[0]
        on = gravity_on_motors(r)
        assert np.allclose(tau[~on], 0.0, atol=1e-12)
        assert np.array_equal(tau[on], g[on])
        assert np.abs(g[~on]).max() > 10  # [Nm] what the springs carry


def test_effort_check_names_the_joint_and_the_time():
    r = load_robot("pr2")
    motors = r.config.model_copy(
        update={"dynamics": r.config.dynamics.model_copy(update={"gravity": "motors"})}
    )
    heavy = dataclasses.replace(r, config=motors)
    T = np.linspace(0.0, 1.0, 11)
    Q = np.tile(np.zeros(r.nv), (11, 1))  # arms held out horizontally
    Z = np.zeros_like(Q)
    check = effort_check(heavy, T, Q, Z, Z)
    tau = joint_torques(heavy, Q, Z, Z)
    assert not check.passed
    assert check.value == pytest.approx(np.max(np.abs(tau) / r.effort_limits))
    assert check.value > 1.4
    assert re.search(r"on [lr]_shoulder_lift_joint at t = 0\.000 s is 1\d\d\.\d% of", check.detail)
    assert "gravity on the motors" in check.detail
    light = effort_check(r, T, Q, Z, Z)  # counterbalanced: nothing to hold
    assert light.passed and light.value == pytest.approx(0.0, abs=1e-12)


def test_joint_without_effort_limit_is_unchecked(tmp_path):
    src = load_robot("baxter").urdf_path
    text = src.read_text()
    # left_w2's <limit effort="15" ...>: 0, as URDFs without effort limits have
    head, tail = text.split('<joint name="left_w2"', 1)
    tail = re.sub(r'effort="[0-9.]+"', 'effort="0"', tail, count=1)
    (tmp_path / "baxter.urdf").write_text(head + '<joint name="left_w2"' + tail)
    cfg = yaml.safe_load((ROBOTS_DIR / "baxter.yaml").read_text())
    cfg["urdf"] = "baxter.urdf"
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(cfg))
    r = load_robot(tmp_path / "robot.yaml")
    i = r.joint_names.index("left_w2")
    assert np.isinf(r.effort_limits[i]) and np.isfinite(np.delete(r.effort_limits, i)).all()
    Q = np.tile(r.rest, (3, 1))
    Z = np.zeros_like(Q)
    check = effort_check(r, np.arange(3.0), Q, Z, Z)
    assert check.detail.endswith("; unchecked (no effort limit): left_w2")
    none = dataclasses.replace(r, effort_limits=np.full(r.nv, np.inf))
    check = effort_check(none, np.arange(3.0), Q, Z, Z)
    assert check.passed and check.detail.startswith("no joint has an effort limit")
    assert check.detail.endswith("unchecked (no effort limit): " + ", ".join(r.joint_names))


def test_config_effort_limits_replace_the_urdf(tmp_path):
    p = write_robot_config(
        tmp_path, lambda c: c["dynamics"].update(effort_limits={"l_wrist_roll_joint": 2.5})
    )
    r = load_robot(p)
    assert r.effort_limits[r.joint_names.index("l_wrist_roll_joint")] == 2.5
    assert r.effort_limits[r.joint_names.index("r_wrist_roll_joint")] == 10.0  # the URDF's


def test_the_pr2_acceleration_limits_leave_half_its_torque_to_spare():
    # counterbalanced arms: the motors' torque goes to inertia; with every joint accelerating
    # at a_j's rate its worst way, joint j needs a_j sum_k |M_jk|: at most half its effort at
    # the rest (the config's derivation took the worst of 31 gesture postures), at most 2/3
    # anywhere in the joint limits (random postures: 1 / 1.61)
    import pinocchio as pin

    robot = load_robot("pr2")
    data = robot.model.createData()
    rng = np.random.default_rng(7)

    def spare(angles: np.ndarray) -> float:
        M = pin.crba(robot.model, data, robot.q_from_angles(angles))
        M = np.triu(M) + np.triu(M, 1).T
        return float(np.min(robot.effort_limits / (robot.acceleration_limits * np.abs(M).sum(1))))

    assert spare(robot.rest) >= 2.0
    assert min(spare(random_angles(robot, rng)) for _ in range(200)) >= 1.5
