"""Hand visibility by ray tests, re-checked with trimesh rays on the posed meshes."""

import functools

import coal
import numpy as np
import pinocchio as pin
import pytest
import trimesh

import optgesture
from optgesture.collision import collision_model
from optgesture.collision.geometry import mesh_triangles, mesh_vertices
from optgesture.collision.spheres import sphere_centres
from optgesture.legibility import visibility as vis
from optgesture.legibility.visibility import (
    HAND_CLEARANCE,
    hand_visibility,
    inside_robot,
    views_visibility,
)
from optgesture.spec import spec_from_dict

from .utils import baseline_problem


@pytest.fixture(scope="module")
def ball():  # the seed's points: its right hand behind the left arm, seen from the left
    return optgesture.solve(spec_from_dict(baseline_problem("pr2_ball"), source="pr2_ball.yaml"))


def _samples(result, every: int = 25):
    A = result.timed.positions[::every]
    return A, result.robot.effector_positions(A)


def test_front_sees_both_hands_and_behind_sees_none(ball):
    A, H = _samples(ball)
    assert hand_visibility(ball.robot, A, np.array([2.1, 0.0, 0.79]), H).all()
    assert not hand_visibility(ball.robot, A, np.array([-1.5, 0.0, 0.79]), H).any()


def _posed_meshes(robot, q, skip):
    """One trimesh of every collision mesh at configuration q (world frame), but ``skip``."""
    geom = collision_model(robot).geometry.meshes
    data, gdata = robot.model.createData(), pin.GeometryData(geom)
    pin.updateGeometryPlacements(robot.model, data, geom, gdata, q)
    parts = []
    for g, obj in enumerate(geom.geometryObjects):
        V = mesh_vertices(obj.geometry)
        if V is None or skip[g]:
            continue  # primitives: the PR2's only one is the stereo camera box on the head
        M = gdata.oMg[g]
        parts.append(
            trimesh.Trimesh(V @ M.rotation.T + M.translation, mesh_triangles(obj.geometry))
        )
    return trimesh.util.concatenate(parts)


def test_side_view_matches_trimesh_rays(ball):
    """From the left, the right hand is often behind the left arm: each verdict agrees with a
    ray cast by trimesh against the posed meshes (world = base frame for the PR2)."""
    from optgesture.legibility.visibility import _hand_objects

    robot = ball.robot
    eye = np.array([0.6, 1.5, 0.79])
    A, H = _samples(ball, every=60)
    seen = hand_visibility(robot, A, eye, H)
    assert seen[:, 1].mean() < 0.5  # the right hand: behind the left arm (measured 0.4%)
    assert seen[:, 0].mean() > 0.5  # the left hand faces the viewer
    Q = robot.configurations(A)
    for t in range(len(A)):
        for e in range(2):
            mesh = _posed_meshes(robot, Q[t], _hand_objects(robot, e))
            d = H[t, e] - eye
            length = np.linalg.norm(d)
            hits, _, _ = mesh.ray.intersects_location([eye], [d / length])
            blocked = any(np.linalg.norm(h - eye) < length - HAND_CLEARANCE for h in hits)
            assert seen[t, e] == (not blocked), (t, e)


def test_inside_robot():
    robot = optgesture.pipeline.resolve_robot(
        optgesture.spec.spec_from_dict({"object": {"primitive": "sphere"}})
    )
    assert inside_robot(robot, np.array([0.0, 0.0, 0.2])) == "base_link"
    assert inside_robot(robot, np.array([2.0, 0.0, 1.5])) is None


def _sample_by_sample(robot, angles, eye_base, hands_base):
    """The ray tests as first written: one sample and hand at a time, every sphere culled."""
    geometry = collision_model(robot).geometry
    meshes = geometry.meshes
    data, gdata = robot.model.createData(), pin.GeometryData(meshes)
    Q = robot.configurations(angles)
    centres, _ = sphere_centres(robot, geometry, Q)
    eye = vis._world(robot, eye_base)[0]
    T, n = hands_base.shape[:2]
    hands = vis._world(robot, hands_base.reshape(-1, 3)).reshape(T, n, 3)
    req, res = coal.CollisionRequest(), coal.CollisionResult()
    out = np.ones((T, n), dtype=bool)
    for t in range(T):
        pin.updateGeometryPlacements(robot.model, data, meshes, gdata, Q[t])
        for e in range(n):
            d = hands[t, e] - eye
            length = float(np.linalg.norm(d))
            end = eye + d * max(length - HAND_CLEARANCE, 0.0) / max(length, 1e-12)
            u = end - eye
            s = np.clip((centres[t] - eye) @ u / max(u @ u, 1e-12), 0.0, 1.0)
            gap = np.linalg.norm(centres[t] - (eye + s[:, None] * u), axis=1)
            shape, tf = vis._segment(eye, end)
            near = (gap <= geometry.radii) & ~vis._hand_objects(robot, e)
            for g in np.flatnonzero(near).tolist():
                res.clear()
                M = gdata.oMg[g]
                tg = coal.Transform3s(M.rotation, M.translation)
                if coal.collide(shape, tf, meshes.geometryObjects[g].geometry, tg, req, res):
                    out[t, e] = False
                    break
    return out


def test_all_viewers_at_once_match_the_sample_by_sample_tests(ball):
    """Vectorized culling and on-demand posing change nothing: the same verdicts, from the
    front (nothing near), the side and behind (many occluded samples), above and close."""
    robot = ball.robot
    A, H = _samples(ball, every=15)
    eyes = [
        [2.1, 0.0, 0.79],
        [0.6, 1.5, 0.79],
        [-1.5, 0.0, 0.79],
        [0.5, -0.3, 2.0],
        [0.9, 0.3, 1.0],
    ]
    eyes = [np.array(e) for e in eyes]
    seen = views_visibility(robot, A, eyes, H)
    assert seen.shape == (len(eyes), len(A), 2)
    assert 0.1 < seen.mean() < 0.9  # both verdicts, plenty of each
    for v, eye in enumerate(eyes):
        expected = _sample_by_sample(robot, A, eye, H)
        assert np.array_equal(seen[v], expected), v
        assert np.array_equal(hand_visibility(robot, A, eye, H), expected), v


def test_vectorized_culling_keeps_every_sphere_the_exact_test_keeps():
    """Even spheres that just touch a segment (radius = their computed distance)."""
    rng = np.random.default_rng(0)
    T, n, G = 50, 2, 40
    eye = rng.normal(size=3)
    hands = eye + rng.normal(size=(T, n, 3)) * rng.choice([1e-3, 0.02, 0.5, 3.0], size=(T, n, 1))
    centres = eye + rng.normal(size=(T, G, 3)) * 1.5
    for t in range(T):
        for e in range(n):
            end = vis._end(eye, hands[t, e])
            radii = np.linalg.norm(centres[t] - end, axis=1) * rng.uniform(0, 1, size=G)
            exact = vis._near(eye, end, centres[t], radii)
            loose = vis._candidates(eye, hands[t : t + 1], centres[t : t + 1], radii)[0, e]
            assert np.all(loose[exact]), (t, e)
            # borderline: each radius just what the exact test measures, and 1 ulp less
            u = end - eye
            s = np.clip((centres[t] - eye) @ u / max(u @ u, 1e-12), 0.0, 1.0)
            gap = np.linalg.norm(centres[t] - (eye + s[:, None] * u), axis=1)
            for r in (gap, np.nextafter(gap, 0)):
                exact = vis._near(eye, end, centres[t], r)
                loose = vis._candidates(eye, hands[t : t + 1], centres[t : t + 1], r)[0, e]
                assert np.all(loose[exact]), (t, e)


def test_metrics_share_the_hands_between_fidelity_and_visibility(ball):
    """One forward kinematics pass for the thinned path and the ray-tested samples gives the
    metrics of the two passes (and one visibility call per viewer), bit for bit."""
    from optgesture.legibility import fidelity, metrics
    from optgesture.legibility.viewers import Audience, Viewer, camera

    robot, timed, stroke = ball.robot, ball.timed, ball.schedule.stroke
    target = ball.audience.viewers[0].target
    viewers = [
        Viewer(e, w, target, *camera(e, target), "test")
        for e, w in ((np.array([2.1, 0.0, 0.79]), 1.0), (np.array([0.6, 1.5, 0.79]), 2.0))
    ]
    shape = np.asarray(ball.obj.mesh.vertices) @ ball.obj.T_base_object[:3, :3].T
    shape += ball.obj.T_base_object[:3, 3]
    for most in (10**6, 500):  # every sample kept, or thinned (other rows than the ray tests')
        for combine in ("weighted", "worst"):
            audience = Audience(tuple(viewers), combine)
            with pytest.MonkeyPatch.context() as mp:
                mp.setattr(metrics, "thin_rows", functools.partial(fidelity.thin_rows, most=most))
                got = metrics.legibility_metrics(
                    robot, audience, timed.times, timed.positions, stroke, shape
                )
            t = timed.times
            A = timed.positions[(t >= stroke[0] - 1e-9) & (t <= stroke[1] + 1e-9)]
            hands = robot.effector_positions(fidelity.thin(A, most))
            combined, per = fidelity.audience_fidelity(audience, hands, shape)
            step = max(1, int(round(len(A) / ((stroke[1] - stroke[0]) * metrics.VISIBILITY_RATE))))
            Av = A[::step]
            Hv = robot.effector_positions(Av)
            seen = [hand_visibility(robot, Av, v.eye, Hv).mean(axis=0) for v in viewers]
            assert got["fidelity"] == combined
            assert [got[f"fidelity_viewer_{i}"] for i in range(2)] == per
            for e, name in enumerate(robot.effector_names):
                assert got[f"visible_{name}"] == audience.reduce(np.array(seen)[:, e], "min")
                assert [got[f"visible_{name}_viewer_{i}"] for i in range(2)] == [
                    float(s[e]) for s in seen
                ]
