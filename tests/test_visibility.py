"""Hand visibility by ray tests, re-checked with trimesh rays on the posed meshes."""

import numpy as np
import pinocchio as pin
import pytest
import trimesh

import optgesture
from optgesture.collision import collision_model
from optgesture.collision.geometry import mesh_triangles, mesh_vertices
from optgesture.legibility.visibility import HAND_CLEARANCE, hand_visibility, inside_robot

from .utils import PROBLEMS


@pytest.fixture(scope="module")
def ball():
    return optgesture.solve(PROBLEMS / "pr2_ball.yaml")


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
