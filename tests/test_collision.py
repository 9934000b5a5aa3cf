"""Collision model (hulls, groups, sampled pair filter, cache) and the Coal trajectory check."""

from __future__ import annotations

import itertools
import json
import textwrap
import time

import numpy as np
import pinocchio as pin
import pytest
import trimesh
import yaml

import optgesture
from optgesture.collision import (
    CollisionReport,
    build_collision_model,
    check_trajectory,
    collision_model,
    verification_model,
)
from optgesture.collision import sampling as sampling_mod
from optgesture.collision.geometry import mesh_vertices
from optgesture.errors import OptGestureError, RobotConfigError
from optgesture.robot.model import load_robot, package_dirs
from optgesture.spec import spec_from_dict
from optgesture.viz.playback import full_configurations

from .utils import DATA, PROBLEMS, write_robot_config

HULL_TOL = 1e-9  # [m] mesh vertices inside their hull
GJK_TOL = 1e-6  # [m] Coal's distance tolerance


@pytest.fixture(scope="module", autouse=True)
def cache_dir(tmp_path_factory):
    """Every collision model of this module samples into (and reads from) a private cache."""
    path = tmp_path_factory.mktemp("cache")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("OPTGESTURE_CACHE_DIR", str(path))
        yield path


@pytest.fixture(scope="module")
def pr2_model(pr2):
    return collision_model(pr2)


def _set_arms(robot, pan: float, lift: float, elbow: float) -> np.ndarray:
    """Mirror-symmetric PR2 arm angles from the rest posture (pan > 0 turns both inwards)."""
    x = robot.rest.copy()
    names = list(robot.joint_names)
    for side, sign in (("l", -1.0), ("r", 1.0)):
        x[names.index(f"{side}_shoulder_pan_joint")] = sign * pan
        x[names.index(f"{side}_shoulder_lift_joint")] = lift
        x[names.index(f"{side}_elbow_flex_joint")] = elbow
    return robot.clip(x)


def _pair_index(model, a: str, b: str) -> int:
    g = model.geometry
    return g.hulls.findCollisionPair(pin.CollisionPair(g.links.index(a), g.links.index(b)))


@pytest.fixture(scope="module")
def crossed(pr2, pr2_model):
    """Arms crossed so that the forearms overlap: the deepest hull overlap on a grid."""
    idx = np.array([_pair_index(pr2_model, "l_forearm_link", "r_forearm_link")])
    grid = itertools.product(
        np.linspace(0.0, 0.7, 8), np.linspace(0.0, 1.2, 4), np.linspace(-2.0, -0.3, 6)
    )
    depth = {
        g: pr2_model.evaluator.row(pr2.q_from_angles(_set_arms(pr2, *g)), idx, "hull")[0]
        for g in grid
    }
    return _set_arms(pr2, *min(depth, key=depth.get))


def _world_mesh(robot, angles: np.ndarray, link: str) -> trimesh.Trimesh:
    """A link's collision mesh placed by the full URDF model (not the reduced one)."""
    full = robot.full_model
    geom = pin.buildGeomFromUrdf(
        full, str(robot.urdf_path), pin.GeometryType.COLLISION, package_dirs=package_dirs(robot)
    )
    data, gdata = full.createData(), pin.GeometryData(geom)
    q = full_configurations(robot, list(robot.joint_names), angles[None])[0]
    pin.updateGeometryPlacements(full, data, geom, gdata, q)
    (k,) = [
        i for i, o in enumerate(geom.geometryObjects) if full.frames[o.parentFrame].name == link
    ]
    obj = geom.geometryObjects[k]
    mesh = trimesh.load(obj.meshPath, force="mesh")
    mesh.apply_scale(obj.meshScale)
    mesh.apply_transform(gdata.oMg[k].homogeneous)
    return mesh


def _timed(robot, knots: list[np.ndarray], dt: float = 2.0, rate: float = 100.0):
    """Piecewise linear trajectory through the knots, ``dt`` seconds apart, at ``rate`` Hz."""
    t_knots = np.arange(len(knots)) * dt
    times = np.linspace(0.0, t_knots[-1], int(round(t_knots[-1] * rate)) + 1)
    K = np.array(knots)
    return times, np.column_stack([np.interp(times, t_knots, K[:, j]) for j in range(robot.nv)])


# --- model --------------------------------------------------------------------------------


def test_hulls_contain_their_meshes(pr2_model):
    g = pr2_model.geometry
    n = 0
    for hull_obj, mesh_obj in zip(g.hulls.geometryObjects, g.meshes.geometryObjects, strict=True):
        V = mesh_vertices(mesh_obj.geometry)
        if V is None:
            assert type(hull_obj.geometry) is type(mesh_obj.geometry)  # primitives unchanged
            continue
        N = np.array(hull_obj.geometry.normals())
        off = np.array(hull_obj.geometry.offsets())
        assert np.max(V @ N.T + off) <= HULL_TOL, mesh_obj.name  # n.v + o <= 0 inside
        n += 1
    parts = [o.name for o in g.meshes.geometryObjects if ":part" in o.name]
    assert n - len(parts) + len({p.split(":")[0] for p in parts}) == 31  # all but the stereo box
    assert len(parts) >= 4  # the base and the torso are split


def test_groups_partition_the_links(pr2_model):
    groups = pr2_model.groups
    assert set(groups) == {"left", "right", "body"}
    every = [link for links in groups.values() for link in links]
    assert len(every) == len(set(every)) == len(set(pr2_model.geometry.links))
    assert "l_forearm_link" in groups["left"] and "r_gripper_palm_link" in groups["right"]
    assert set(groups["body"]) == {
        "base_link",
        "torso_lift_link",
        "head_pan_link",
        "head_tilt_link",
        "double_stereo_link",
        "laser_tilt_mount_link",
    }


@pytest.mark.parametrize(
    ("name", "arm_arm", "arm_body", "config"), [("pr2", 169, 156, 0), ("baxter", 225, 210, 2)]
)
def test_candidate_and_active_pair_counts(name, arm_arm, arm_body, config):
    model = collision_model(load_robot(name))
    s = model.summary()
    print(f"\n{name}: {s}")
    assert (s["candidates arm-arm"], s["candidates arm-body"]) == (arm_arm, arm_body)
    assert s["active"] + len(model.disabled) == s["candidates"]
    assert s["disabled adjacent"] + s["disabled config"] >= 2
    assert s["disabled reach"] > 0 and s["disabled config"] == config
    assert s["disabled never"] == 0  # a pair samples never brought close is checked
    assert all(p[:2] not in model.disabled for p in model.pairs)


def test_adjacent_pairs_are_not_checked(pr2_model):
    for side in "lr":
        reason = pr2_model.disabled[(f"{side}_shoulder_pan_link", "torso_lift_link")]
        assert reason.startswith("adjacent")
        # one joint further is checked: the hull parts of the torso leave room for it
        assert (f"{side}_shoulder_lift_link", "torso_lift_link", "arm-body") in pr2_model.pairs
    # the forearms can meet: checked
    assert ("l_forearm_link", "r_forearm_link", "arm-arm") in pr2_model.pairs


def test_sampling_is_deterministic_and_cached(pr2, monkeypatch, tmp_path):
    monkeypatch.setenv("OPTGESTURE_CACHE_DIR", str(tmp_path))
    first = build_collision_model(pr2)
    path = first.cache_path
    assert path.parent.parent == tmp_path and path.is_file()
    doc = json.loads(path.read_text())
    assert doc["robot"] == "pr2" and len(doc["pairs"]) == len(first.candidates)

    def no_sampling(*args, **kwargs):
        raise AssertionError("sampled again although the cache holds the result")

    with monkeypatch.context() as mp:
        mp.setattr(sampling_mod, "sample_pairs", no_sampling)
        second = build_collision_model(pr2)
    assert second.disabled == first.disabled and second.stats == first.stats

    path.unlink()
    third = build_collision_model(pr2)
    assert path.is_file()
    assert third.disabled == first.disabled and third.pairs == first.pairs
    assert third.stats == first.stats


def test_cache_key_depends_on_the_settings(pr2):
    key = sampling_mod.cache_key(pr2, "collision")
    assert key == sampling_mod.cache_key(pr2, "collision")
    assert key != sampling_mod.cache_key(pr2, "visual")


def test_cache_key_depends_on_the_mesh_files(pr2, tmp_path):
    mesh = tmp_path / "link.stl"
    mesh.write_bytes(b"solid a\nendsolid a\n")
    before = sampling_mod.cache_key(pr2, "collision", (str(mesh),))
    assert before != sampling_mod.cache_key(pr2, "collision")
    mesh.write_bytes(b"solid b\nendsolid b\n")  # an edited mesh: a new key
    assert sampling_mod.cache_key(pr2, "collision", (str(mesh),)) != before


def test_config_pairs_edit_the_sampled_ones(tmp_path):
    def edit(c):
        c["collision"] = {
            "disabled_pairs": [["r_forearm_link", "l_forearm_link"]],
            "enabled_pairs": [["l_shoulder_pan_link", "torso_lift_link"]],
        }

    model = collision_model(load_robot(write_robot_config(tmp_path, edit)))
    assert model.disabled[("l_forearm_link", "r_forearm_link")] == (
        "config: collision.disabled_pairs[0]"
    )
    assert ("l_shoulder_pan_link", "torso_lift_link", "arm-body") in model.pairs


def _edit_pair_cache(robot, edit) -> None:
    """Edit the robot's pair cache file as a careful hand would (its checksum recomputed)."""
    path = collision_model(robot).cache_path
    doc = json.loads(path.read_text())
    for p in doc["pairs"]:
        edit(tuple(p["links"]), p["stats"])
    doc["sha256"] = sampling_mod.checksum(doc["pairs"])
    path.write_text(json.dumps(doc))
    collision_model.cache_clear()
    verification_model.cache_clear()


@pytest.fixture
def own_cache(monkeypatch, tmp_path):
    """A private cache folder, and collision models built afresh before and after."""
    monkeypatch.setenv("OPTGESTURE_CACHE_DIR", str(tmp_path))
    collision_model.cache_clear()
    verification_model.cache_clear()
    yield tmp_path
    collision_model.cache_clear()
    verification_model.cache_clear()


def _solve_without_degrading(path, robot=None):
    data = yaml.safe_load(path.read_text())
    if robot is not None:
        data["robot"] = str(robot)
    data["degradation"] = {"enabled": False}  # the collision handling itself is under test
    return optgesture.solve(spec_from_dict(data, source=str(path)))


@pytest.mark.parametrize("verdict", ["never", "always"])
def test_an_edited_pair_cache_cannot_make_a_penetration_pass(pr2, own_cache, verdict):
    """Every pair marked never (once the only reason to skip one) or always in collision: the
    optimizer's pairs follow the file, verification's do not, and the close box's arms,
    left unavoided, fail verification on the base."""
    before = verification_model(pr2).pairs
    _edit_pair_cache(pr2, lambda pair, st: st.update(verdict=verdict))
    assert collision_model(pr2).stats[("l_forearm_link", "base_link")]["verdict"] == verdict
    assert verification_model(pr2).pairs == before
    res = _solve_without_degrading(PROBLEMS / "pr2_box_close.yaml")
    again = check_trajectory(res.robot, res.timed.times, res.timed.positions, level="mesh")
    if verdict == "never":  # no pair is skipped for it: avoided, verified
        assert not collision_model(pr2).pairs == ()
        assert res.verified and again.passed, res.report.summary()
        return
    assert collision_model(pr2).summary()["active arm-body"] == 0
    # the ball held out also takes 102% of a shoulder's effort limit (gravity on Talos' motors)
    assert not res.verified and "collisions" in [c.name for c in res.report.failures]
    assert not again.passed and again.minima["arm-body"].distance < 0
    assert any("base_link" in iv.pair for iv in again.penetrations)
    (check,) = [c for c in res.report.checks if c.name == "collisions"]
    assert "penetrating" in check.detail and "base_link" in check.detail


def test_a_pair_cache_edited_without_its_checksum_is_sampled_again(pr2, own_cache):
    first = collision_model(pr2)
    path = first.cache_path
    doc = json.loads(path.read_text())
    for p in doc["pairs"]:
        p["stats"]["verdict"] = "always"
    path.write_text(json.dumps(doc))
    collision_model.cache_clear()
    again = collision_model(pr2)
    assert again.pairs == first.pairs and again.stats == first.stats
    assert json.loads(path.read_text())["pairs"] != doc["pairs"]  # rewritten, as sampled


TALOS = DATA / "robots" / "talos.yaml"


def _talos_ball(tmp_path):
    """The README's Talos walkthrough: its config, the proposed centre, a 0.30 m ball."""
    robot = tmp_path / "talos.yaml"
    robot.write_text(
        TALOS.read_text().replace("centre: [0.5, 0.0, 0.3]", "centre: [0.416, 0.0, 0.508]")
    )
    spec = tmp_path / "talos_ball.yaml"
    spec.write_text(
        textwrap.dedent(
            """\
            name: talos_ball
            robot: talos.yaml
            object: {primitive: sphere, size: 0.30, centre: [0.416, 0.0, 0.508]}
            sampling: {mode: surface, n: 32, seed: 0}
            """
        )
    )
    return spec, robot


def test_talos_fingers_that_touch_fail_verification(own_cache, tmp_path):
    """The issue's case: the sampled filter called the left/right gripper pairs never close,
    the optimizer left them out, the fingers touched, and the gesture verified. Here the pair
    cache is edited to leave them out of the optimizer again: verification still checks them."""
    spec, config = _talos_ball(tmp_path)
    robot = load_robot(config)

    def drop_grippers(pair, st):
        if pair[0].startswith("gripper_left") and pair[1].startswith("gripper_right"):
            st["verdict"] = "always"

    _edit_pair_cache(robot, drop_grippers)
    res = _solve_without_degrading(spec, robot=config)
    # the ball held out also takes 102% of a shoulder's effort limit (gravity on Talos' motors)
    assert not res.verified and "collisions" in [c.name for c in res.report.failures]
    (check,) = [c for c in res.report.checks if c.name == "collisions"]
    assert "penetrating" in check.detail
    worst = min(check_trajectory(robot, res.timed.times, res.timed.positions, level="mesh")
                .penetrations, key=lambda iv: iv.distance)  # fmt: skip
    assert worst.pair[0].startswith("gripper_left") and worst.pair[1].startswith("gripper_right")
    assert f"{worst.pair[0]} / {worst.pair[1]}" in check.detail


def test_talos_gesture_keeps_its_fingers_apart(own_cache, tmp_path):
    """With the gripper pairs in the optimizer (no pair skipped for the samples), the README's
    gesture verifies after degrading: at 32 points the grippers still meet (the collision
    re-solves are infeasible); with fewer points the grippers keep apart. (Timed by TOPP-RA at
    the hardware limits, a shoulder also needed 102% of its effort limit, so the ball came
    closer first; the human profile's gentler accelerations keep it within.)"""
    spec, config = _talos_ball(tmp_path)
    res = optgesture.solve(spec)
    assert res.verified, res.report.summary()
    first = res.degradation[0]
    assert "gripper_left" in first["why"] and "gripper_right" in first["why"]
    assert any(step["step"] == "fewer_points" for step in res.degradation)
    again = check_trajectory(res.robot, res.timed.times, res.timed.positions, level="mesh")
    assert again.passed and again.minima["arm-arm"].distance > 0


# --- check --------------------------------------------------------------------------------


def test_crossed_arms_really_overlap(pr2, crossed):
    """Independent of optgesture.collision: trimesh, meshes placed by the full model."""
    left = _world_mesh(pr2, crossed, "l_forearm_link")
    right = _world_mesh(pr2, crossed, "r_forearm_link")
    assert left.is_watertight and right.is_watertight
    inside = right.contains(trimesh.sample.volume_mesh(left, 4000))
    assert inside.sum() >= 20  # points of the left forearm's volume inside the right one


def test_crossing_is_reported_at_the_right_time(pr2, crossed, pr2_model):
    times, angles = _timed(pr2, [pr2.rest, crossed, pr2.rest], dt=1.0)  # crossed at 1 s
    pair = ("l_forearm_link", "r_forearm_link")
    for level in ("hull", "mesh"):
        report = check_trajectory(pr2, times, angles, level=level)
        assert not report.passed and not report.passed_margin
        (iv,) = [iv for iv in report.penetrations if iv.pair == pair]
        assert iv.group == "arm-arm" and 0.0 < iv.start < 1.0 < iv.end < 2.0
        assert iv.start + iv.end == pytest.approx(2.0, abs=0.011)  # the path is symmetric
        assert iv.distance < 0
        if level == "hull":  # deepest when crossed (on meshes, the depth is a rough estimate)
            assert iv.time == pytest.approx(1.0, abs=0.05)
        assert report.minima["arm-arm"].distance <= iv.distance
        assert report.n_samples == 201 and report.rate == pytest.approx(100.0)
    rest_times, rest_angles = _timed(pr2, [pr2.rest, pr2.rest])
    assert not any(
        iv.pair == pair for iv in check_trajectory(pr2, rest_times, rest_angles).penetrations
    )


@pytest.mark.parametrize("name", ["pr2", "baxter"])
def test_rest_posture_is_collision_free_on_meshes(name):
    robot = load_robot(name)
    times, angles = _timed(robot, [robot.rest, robot.rest], dt=1.0)
    mesh = check_trajectory(robot, times, angles, level="mesh")
    assert mesh.passed and mesh.passed_margin, mesh.summary()
    hull = check_trajectory(robot, times, angles, level="hull")
    print(f"\n{name} rest:\n{hull.summary()}\n{mesh.summary()}")
    # the hulls are conservative: what penetrates there (the body's concave meshes filled in
    # by their hulls) is apart on the meshes
    assert all(iv.group == "arm-body" for iv in hull.penetrations)


def test_hull_distance_bounds_mesh_distance(pr2_model, pr2):
    ev = pr2_model.evaluator
    angles = sampling_mod.random_angles(pr2, 40, seed=7)
    n = 0
    for q in pr2.configurations(angles):
        lower, _ = ev.lower_bounds(q[None], pr2_model.active)
        idx = pr2_model.active[lower[0] < 0.05]
        hull = np.array(ev.row(q, idx, "hull"))
        mesh = np.array(ev.row(q, idx, "mesh"))
        apart = mesh > 0
        assert np.all(hull[apart] <= mesh[apart] + GJK_TOL)
        assert np.all(hull[~apart] <= GJK_TOL)  # meshes touch: so do their hulls
        assert np.all(lower[0][lower[0] < 0.05] <= hull + GJK_TOL)  # spheres bound the hulls
        n += len(idx)
    assert n > 100


def test_culling_matches_brute_force(pr2, crossed, pr2_model):
    times, angles = _timed(pr2, [pr2.rest, crossed], dt=1.0)
    report = check_trajectory(pr2, times, angles)
    g = pr2_model.geometry
    gm = g.hulls.copy()
    gm.removeAllCollisionPairs()
    for i in pr2_model.active:
        cp = g.hulls.collisionPairs[int(i)]
        gm.addCollisionPair(pin.CollisionPair(cp.first, cp.second))
    data, gdata = pr2.model.createData(), pin.GeometryData(gm)
    D = np.empty((len(times), len(pr2_model.active)))
    for k, q in enumerate(pr2.configurations(angles)):
        pin.computeDistances(pr2.model, data, gm, gdata, q)
        D[k] = [r.min_distance for r in gdata.distanceResults]
    group = np.array([pr2_model.pairs[p][2] for p in pr2_model.active_pair])
    for name, minimum in report.minima.items():
        sub = np.where(group == name, D, np.inf)
        assert minimum.distance == pytest.approx(sub.min(), abs=1e-12)
        assert minimum.time == times[np.unravel_index(np.argmin(sub), sub.shape)[0]]
    brute = np.column_stack(
        [D[:, pr2_model.active_pair == c].min(axis=1) < 0 for c in range(len(pr2_model.pairs))]
    )
    reported = np.zeros_like(brute)
    for iv in report.penetrations:
        c = [p[:2] for p in pr2_model.pairs].index(iv.pair)
        reported[(times >= iv.start) & (times <= iv.end), c] = True
    assert brute.any() and np.array_equal(reported, brute)


def test_sparse_trajectories_are_resampled(pr2, crossed):
    report = check_trajectory(pr2, [0.0, 2.0, 4.0], [pr2.rest, crossed, pr2.rest], rate=100.0)
    assert report.n_samples == 401 and report.rate >= 100.0 - 1e-9
    assert any(iv.start < 2.0 < iv.end for iv in report.penetrations)


def test_speed_of_a_3_s_trajectory_at_100_hz(pr2, crossed, pr2_model):
    times, angles = _timed(pr2, [pr2.rest, crossed, pr2.rest], dt=1.5)
    assert len(times) == 301
    best = min(check_trajectory(pr2, times, angles).elapsed for _ in range(3))
    print(f"\nPR2 3 s at 100 Hz, {len(pr2_model.pairs)} pairs on hulls: {1e3 * best:.1f} ms")
    assert best < 0.3  # target 0.1 s on an idle machine; generous against load


@pytest.mark.parametrize("problem", ["pr2_ball", "pr2_box_outline", "baxter_cylinder"])
def test_bundled_problems_report(problem):
    result = optgesture.solve(PROBLEMS / f"{problem}.yaml")
    tm = result.timed
    for level in ("hull", "mesh"):
        report = check_trajectory(result.robot, tm.times, tm.positions, level=level)
        print(f"\n{problem}: {report.summary()}")
        assert isinstance(report, CollisionReport) and report.level == level
        assert set(report.minima) == {"arm-arm", "arm-body"}
        assert report.n_samples == len(tm.times) and report.rate >= 100.0
        for m in report.minima.values():
            assert 0.0 <= m.time <= tm.times[-1] and m.pair[0] != m.pair[1]
        assert report.passed == (report.min_distance >= 0) == (not report.penetrations)
        assert report.passed_margin == (report.min_distance >= report.margin)
        json.dumps(report.to_dict())


# --- bad input ----------------------------------------------------------------------------


def _collision(**section):
    def edit(cfg):
        cfg["collision"] = section

    return edit


@pytest.mark.parametrize(
    ("section", "key", "words"),
    [
        (
            {
                "disabled_pairs": [["l_forearm_link", "r_forearm_link"]] * 3
                + [["nope", "r_forearm_link"]]
            },
            "collision.disabled_pairs[3][0]",
            "unknown link 'nope'; robot pr2 has: ",
        ),
        (
            {"enabled_pairs": [["l_forearm_link", "l_gripper_tool_frame"]]},
            "collision.enabled_pairs[0][1]",
            "link 'l_gripper_tool_frame' has no geometry",
        ),
        (
            {"disabled_pairs": [["l_forearm_link", "l_upper_arm_link"]]},
            "collision.disabled_pairs[0]",
            "are not a checked pair",
        ),
        (
            {
                "disabled_pairs": [["l_forearm_link", "r_forearm_link"]],
                "enabled_pairs": [["r_forearm_link", "l_forearm_link"]],
            },
            "collision.enabled_pairs[0]",
            "also in disabled_pairs",
        ),
    ],
)
def test_bad_collision_pairs(tmp_path, section, key, words):
    p = write_robot_config(tmp_path, _collision(**section))
    robot = load_robot(p)  # link names are checked when the collision model is built
    with pytest.raises(RobotConfigError) as info:
        build_collision_model(robot)
    msg = str(info.value)
    assert msg.startswith(f"{p}: {key}: ") and words in msg and "\n" not in msg, msg


@pytest.mark.parametrize(
    ("section", "key", "words"),
    [
        ({"margin": -0.01}, "collision.margin", "greater than or equal to 0"),
        ({"samples": 50}, "collision.samples", "greater than or equal to 100"),
        ({"colour": "red"}, "collision.colour", "unknown key"),
    ],
)
def test_bad_collision_settings(tmp_path, section, key, words):
    p = write_robot_config(tmp_path, _collision(**section))
    with pytest.raises(RobotConfigError) as info:
        load_robot(p)
    msg = str(info.value)
    assert msg.startswith(f"{p}: {key}: ") and words in msg, msg


TINY_URDF = """\
<robot name="tiny">
  <link name="base"><visual><geometry><box size="0.2 0.2 0.6"/></geometry></visual></link>
  {arms}
</robot>
"""
TINY_ARM = """\
  <link name="{s}_arm">
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.05 0.05"/></geometry></visual>
  </link>
  <link name="{s}_tool"/>
  <joint name="{s}_shoulder" type="revolute">
    <parent link="base"/><child link="{s}_arm"/><origin xyz="0.2 {y} 0.25"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" velocity="1.0" effort="1"/>
  </joint>
  <joint name="{s}_tool_joint" type="fixed">
    <parent link="{s}_arm"/><child link="{s}_tool"/><origin xyz="0.4 0 0"/>
  </joint>
"""
TINY_CONFIG = """\
name: tiny
urdf: tiny.urdf
base_frame: base
end_effectors:
  - {name: left, frame: l_tool, joints: [l_shoulder]}
  - {name: right, frame: r_tool, joints: [r_shoulder]}
gesture_space: {centre: [0.3, 0, 0.25], size: 0.2}
collision: {use_visual: %s, samples: 200}
"""


@pytest.mark.parametrize("use_visual", [False, True])
def test_urdf_without_collision_geometry(tmp_path, use_visual):
    arms = TINY_ARM.format(s="l", y=0.15) + TINY_ARM.format(s="r", y=-0.15)
    (tmp_path / "tiny.urdf").write_text(TINY_URDF.format(arms=arms))
    p = tmp_path / "tiny.yaml"
    p.write_text(textwrap.dedent(TINY_CONFIG % str(use_visual).lower()))
    robot = load_robot(p)
    if not use_visual:
        with pytest.raises(RobotConfigError) as info:
            build_collision_model(robot)
        assert str(info.value) == (
            f"{p}: collision: the URDF has no collision geometry; set collision.use_visual: "
            "true to use the visual meshes"
        )
        return
    model = build_collision_model(robot)
    assert model.geometry.kind == "visual"
    assert model.groups == {"left": ("l_arm",), "right": ("r_arm",), "body": ("base",)}
    assert [p[:2] for p in model.candidates] == [
        ("l_arm", "r_arm"),
        ("l_arm", "base"),
        ("r_arm", "base"),
    ]
    # the arms swing into each other (both turned inwards) but never into the base
    assert [p[:2] for p in model.pairs] == [("l_arm", "r_arm")]
    inward = np.array([-1.2, 1.2])
    report = check_trajectory(robot, [0.0, 1.0, 2.0], [[0.0, 0.0], inward, [0.0, 0.0]])
    assert not report.passed and report.penetrations[0].pair == ("l_arm", "r_arm")
    assert report.penetrations[0].start < 1.0 < report.penetrations[0].end


def test_bad_trajectories(pr2):
    with pytest.raises(OptGestureError, match="angles must be"):
        check_trajectory(pr2, [0.0, 1.0], np.zeros((2, 3)))
    with pytest.raises(OptGestureError, match="strictly increasing"):
        check_trajectory(pr2, [0.0, 0.0], [pr2.rest, pr2.rest])
    with pytest.raises(OptGestureError, match="unknown collision check level 'exact'"):
        check_trajectory(pr2, [0.0], [pr2.rest], level="exact")


def test_timing_is_reported(pr2):
    start = time.perf_counter()
    report = check_trajectory(pr2, [0.0], [pr2.rest])
    assert 0 < report.elapsed <= time.perf_counter() - start


def test_refine_minimum_is_exact():
    from optgesture.collision.bounds import refine_minimum, travel

    rng = np.random.default_rng(5)
    T, P = 400, 6
    steps = rng.uniform(0.0, 2e-3, size=(T - 1, P))
    S = travel(steps)
    # distances that change by at most the steps: 0.9-Lipschitz in each pair's travel
    centre = rng.integers(0, T, size=P)
    truth = 0.02 + rng.uniform(0.0, 0.05, P) + 0.9 * np.abs(S - S[centre, np.arange(P)])
    lower = truth - rng.uniform(0.0, 0.1, size=(T, P))
    D, exact = lower.copy(), np.zeros((T, P), dtype=bool)

    def evaluate(rows, cols):
        D[rows, cols], exact[rows, cols] = truth[rows, cols], True

    refine_minimum(D, exact, lower, np.arange(P), evaluate)
    sub = np.where(exact, D, np.inf)
    assert sub.min() == truth.min()
    assert np.argmin(sub) == np.argmin(truth)
    assert exact.sum() < T * P  # the bounds prune some entries


def test_refine_minimum_does_not_compute_ties():
    """A pair whose lower bound is its distance at every sample (PR2's shoulder pan links
    and the base: hull and mesh equal to 1e-17 m): one chunk, not every sample."""
    from optgesture.collision.bounds import TIE, refine_minimum

    rng = np.random.default_rng(8)
    T = 1200
    truth = np.column_stack([np.full(T, 0.01821036605834958), 0.05 + rng.uniform(0, 0.01, T)])
    lower = truth.copy()
    lower[:, 0] = np.nextafter(truth[:, 0], 0.0)  # the hull's distance, a rounding below
    lower[:, 1] -= 0.02
    D, exact = lower.copy(), np.zeros((T, 2), dtype=bool)
    calls = []

    def evaluate(rows, cols):
        calls.append(len(rows))
        D[rows, cols], exact[rows, cols] = truth[rows, cols], True

    refine_minimum(D, exact, lower, np.arange(2), evaluate, chunk=32)
    assert calls == [32]
    found = np.where(exact, D, np.inf).min()
    assert truth.min() <= found <= truth.min() + TIE
    # without the tie tolerance every sample of the tie is computed
    D, exact, calls = lower.copy(), np.zeros((T, 2), dtype=bool), []
    refine_minimum(D, exact, lower, np.arange(2), evaluate, chunk=32, tie=0.0)
    assert sum(calls) >= T - 32


def test_refine_minimum_bounds_by_the_hulls_before_the_meshes():
    """Two hands tracing a ball together stay a diameter apart: with only the sweep's loose
    bounds, every sample's mesh distance was computed (4581 on the reference); the hulls'
    distances (0.3 mm under the meshes') leave a handful, and the minimum is the same."""
    from optgesture.collision.bounds import RELATIVE, refine_minimum

    rng = np.random.default_rng(3)
    T = 1200
    truth = 0.1133 + 0.002 * np.abs(np.sin(np.linspace(0, 3, T)))[:, None]  # a plateau
    hull = truth - 3e-4  # the hulls, 0.3 mm inside the meshes
    results = {}
    for bounded in (False, True):
        lower = truth - rng.uniform(0.01, 0.05, size=(T, 1))  # the sweep's coherence bounds
        D, exact, calls = lower.copy(), np.zeros((T, 1), dtype=bool), []

        def evaluate(rows, cols, D=D, exact=exact, calls=calls):
            calls.append(len(rows))
            D[rows, cols], exact[rows, cols] = truth[rows, cols], True

        def bound(rows, cols, lower=lower):
            lower[rows, cols] = np.maximum(lower[rows, cols], hull[rows, cols])

        refine_minimum(
            D, exact, lower, np.arange(1), evaluate, relative=RELATIVE,
            bound=bound if bounded else None,
        )  # fmt: skip
        found = np.where(exact, D, np.inf).min()
        assert truth.min() <= found <= truth.min() * (1 + RELATIVE)  # certified
        results[bounded] = sum(calls)
    assert results[False] > 1000 and results[True] < 100
