"""The bundled gesture problems, each solved end to end and re-checked from its written file.

The checks here read the trajectory file back and recompute what they assert on with
Pinocchio directly, independently of ``optgesture.verify``.
"""

import importlib.util
import json

import numpy as np
import pinocchio as pin
import pytest

import optgesture
from optgesture.io.trajectory import read_trajectory

from . import golden
from .utils import CI, PROBLEMS, needs_icub

SPECS = sorted(PROBLEMS.glob("*.yaml"))
# [mm] free targets are reached within 1 mm, except on the small robots, within their problems'
# 5 mm tolerance: iCub's hands are large for its 0.10 m ball and collision avoidance (their
# convex hulls) holds one free target 4.7 mm off (orientation weight 1 instead of 10: 4.6 mm);
# Pepper's hands barely cross the midline, and its free targets there stay 3.7 mm off
# (orientation_scale 0.01 or 0: 4.2 and 4.1 mm: reach, not the orientation term)
FREE_TOL_MM = {"icub_ball": 5.0, "pepper_ball": 5.0}
SOFTBANK = ("pepper_", "nao_")  # need the softbank extra (qibullet); CI installs it
HAVE_QIBULLET = importlib.util.find_spec("qibullet") is not None
PARAMS = [
    pytest.param(
        p,
        marks=[
            pytest.mark.skipif(
                p.stem.startswith(SOFTBANK) and not HAVE_QIBULLET and not CI,
                reason='needs the softbank extra: pip install -e ".[softbank]"',
            ),
            *([needs_icub] if p.stem.startswith("icub_") else []),
        ],
    )
    for p in SPECS
]


@pytest.fixture(scope="module", params=PARAMS, ids=[p.stem for p in SPECS])
def solved(request, tmp_path_factory):
    result = optgesture.solve(request.param)
    path = tmp_path_factory.mktemp(request.param.stem) / "trajectory.json"
    optgesture.write_trajectory(result, path)
    return result, read_trajectory(path)


def test_there_are_problems():
    names = {p.stem for p in SPECS}
    assert {"pr2_ball", "pr2_box_outline", "baxter_cylinder", "pr2_small_ball", "pr2_torus"} <= (
        names
    )


def test_social_robots_are_there():
    names = {p.stem for p in SPECS}
    assert {"icub_ball", "pepper_ball", "nao_box_outline"} <= names


def test_collision_geometry_is_reported(solved):
    result, doc = solved
    meshes = result.robot.meshes
    assert doc["robot"]["meshes"] is meshes
    assert doc["verification"]["metrics"]["collision_geometry"] == ("mesh" if meshes else "proxies")
    if result.robot.name in ("pepper", "nao") and not meshes:  # SoftBank's meshes not installed
        (check,) = [c for c in result.report.checks if c.name == "collisions"]
        assert "capsule proxies" in check.detail


def test_verified(solved):
    result, doc = solved
    assert result.verified, result.report.summary()
    assert doc["verified"] is True and doc["verification"]["passed"] is True
    assert result.path.stats.success


def test_limits_recomputed(solved):
    result, doc = solved
    robot = result.robot
    Q, V, A, T = doc["positions"], doc["velocities"], doc["accelerations"], doc["times"]
    assert np.all(np.diff(T) > 0) and np.diff(T).max() <= 0.01 + 1e-12  # >= 100 Hz
    assert np.all(Q >= robot.lower - 1e-9) and np.all(Q <= robot.upper + 1e-9)
    assert np.all(np.abs(V) <= robot.velocity_limits * (1 + 1e-6))
    assert np.all(np.abs(A) <= robot.acceleration_limits * (1 + 1e-6))
    # starts and ends at rest
    assert np.abs(V[0]).max() < 1e-6 and np.abs(V[-1]).max() < 1e-6
    # the velocities are those of the positions (trapezoidal integration)
    integrated = Q[0] + np.concatenate(
        [np.zeros((1, Q.shape[1])), np.cumsum(0.5 * (V[1:] + V[:-1]) * np.diff(T)[:, None], 0)]
    )
    assert np.abs(integrated - Q).max() < 5e-3


def test_tracking_recomputed(solved):
    """At each target's time, Pinocchio puts the hand at the target (free targets: <= 1 mm)."""
    result, doc = solved
    robot = result.robot
    full = robot.full_model
    data = full.createData()
    names = doc["joint_names"]
    sep = result.loaded.spec.optimization
    dmin = (
        robot.config.min_effector_distance
        if sep.min_effector_distance is None
        else (sep.min_effector_distance)
    )
    # the separation the final solve planned for (a retry may have doubled the margin)
    margin = doc["solver"]["attempts"][-1]["separation_margin"]
    assert margin >= sep.separation_margin
    free_errors = []
    for e, ee in enumerate(doc["end_effectors"]):
        fid = full.getFrameId(ee["frame"])
        for t in ee["targets"]:
            # interpolate the written trajectory at the target time (cubic Hermite)
            T = doc["times"]
            i = int(np.clip(np.searchsorted(T, t["time"]) - 1, 0, len(T) - 2))
            h = T[i + 1] - T[i]
            s = (t["time"] - T[i]) / h
            q0, q1 = doc["positions"][i], doc["positions"][i + 1]
            v0, v1 = doc["velocities"][i] * h, doc["velocities"][i + 1] * h
            h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
            h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
            angles = h00 * q0 + h10 * v0 + h01 * q1 + h11 * v1
            q = pin.neutral(full)
            for jn, val in robot.config.locked.items():
                q[full.joints[full.getJointId(jn)].idx_q] = val
            for jn, a in zip(names, angles, strict=True):
                jm = full.joints[full.getJointId(jn)]
                if jm.nq == 2:
                    q[jm.idx_q : jm.idx_q + 2] = np.cos(a), np.sin(a)
                else:
                    q[jm.idx_q] = a
            pin.framesForwardKinematics(full, data, q)
            T_wb = data.oMf[full.getFrameId(robot.config.base_frame)]
            p = T_wb.actInv(data.oMf[fid]).translation
            err = np.linalg.norm(p - np.asarray(t["position"]))
            partner = doc["end_effectors"][1 - e]["targets"][t["tuple"]]["position"]
            gap = np.linalg.norm(np.asarray(t["position"]) - partner)
            if gap >= dmin + margin:
                free_errors.append(err)
    assert free_errors, "no target is free of the separation constraint"
    assert max(free_errors) <= 1e-3 * FREE_TOL_MM.get(result.loaded.spec.name, 1.0)


def test_hands_apart_on_a_dense_grid(solved):
    result, doc = solved
    robot = result.robot
    sep = result.loaded.spec.optimization.min_effector_distance
    dmin = robot.config.min_effector_distance if sep is None else sep
    d = []
    for a in doc["positions"][::2]:
        left, right = (T.translation for T in robot.frame_poses(a))
        d.append(np.linalg.norm(left - right))
    assert min(d) >= dmin - 1e-3


def test_targets_follow_the_spec(solved):
    result, doc = solved
    n = result.loaded.spec.sampling.n
    targets = [t for ee in doc["end_effectors"] for t in ee["targets"]]
    assert len(targets) == n
    assert sorted(t["sample"] for t in targets) == list(range(n))
    times = [t["time"] for t in doc["end_effectors"][0]["targets"]]
    assert np.all(np.diff(times) > 0) and times[-1] <= doc["times"][-1] + 1e-9
    json.dumps(doc["spec"])  # the resolved spec is plain data


def test_effort_recomputed(solved):
    """The motors' torques on the written samples, by Pinocchio on the full model (locked
    joints at their values), within the effort limits; as the file's effort check says."""
    result, doc = solved
    robot = result.robot
    full = robot.full_model
    data = full.createData()
    dyn = robot.config.dynamics
    names = doc["joint_names"]
    idx_v = [full.joints[full.getJointId(jn)].idx_v for jn in names]
    springs = [dyn.gravity == "counterbalanced" or jn in dyn.counterbalanced_joints for jn in names]
    limits = np.array([full.effortLimit[i] for i in idx_v])
    for jn, value in dyn.effort_limits.items():
        limits[names.index(jn)] = value
    worst = 0.0
    for a, v, acc in zip(doc["positions"], doc["velocities"], doc["accelerations"], strict=True):
        q = pin.neutral(full)
        for jn, val in robot.config.locked.items():
            q[full.joints[full.getJointId(jn)].idx_q] = val
        qd, qdd = np.zeros(full.nv), np.zeros(full.nv)
        for k, jn in enumerate(names):
            jm = full.joints[full.getJointId(jn)]
            if jm.nq == 2:
                q[jm.idx_q : jm.idx_q + 2] = np.cos(a[k]), np.sin(a[k])
            else:
                q[jm.idx_q] = a[k]
            qd[jm.idx_v], qdd[jm.idx_v] = v[k], acc[k]
        tau = pin.rnea(full, data, q, qd, qdd)[idx_v]
        g = pin.computeGeneralizedGravity(full, data, q)[idx_v]
        tau = np.where(springs, tau - g, tau)
        worst = max(worst, float(np.max(np.abs(tau) / limits)))
    (check,) = [c for c in doc["verification"]["checks"] if c["name"] == "effort"]
    assert check["passed"] and worst <= 1.0
    # the check takes the samples and the continuous trajectory at 500 Hz: its peak is the
    # samples' or above (by up to 30% where the hands stop at a traced corner: the
    # acceleration steps there, between two 200 Hz samples)
    assert 0.7 * check["value"] <= worst <= check["value"] * (1 + 1e-9)


def test_same_trajectory_as_the_reference(solved):
    """The trajectory and the file's layout are those recorded in tests/data/golden: bit for
    bit on the platform they were made on, within 1e-6 rad elsewhere (tests/golden.py)."""
    result, doc = solved
    name = result.loaded.spec.name
    reference = golden.load(name)
    assert reference is not None, f"no reference for {name}: python -m tests.golden {name}"
    arrays, meta = reference
    now = golden.record(result, doc)
    assert now["keys"] == meta["keys"], "the trajectory file's layout changed (a new version?)"
    for key in ("positions", "knots", "durations"):
        assert now[key].shape == arrays[key].shape, key
        if meta["platform"] == golden.fingerprint():
            assert np.array_equal(now[key], arrays[key]), (
                f"{key}: max difference {np.abs(now[key] - arrays[key]).max():.3g}"
            )
        else:
            np.testing.assert_allclose(now[key], arrays[key], rtol=0, atol=golden.ELSEWHERE)
