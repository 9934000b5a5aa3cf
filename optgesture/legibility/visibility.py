"""Is each hand in the viewer's sight? Ray tests against the robot's collision meshes (Coal).

The line of sight runs from the viewer's eye to the hand's tool frame. The hand counts as
hidden when that segment, less its last :data:`HAND_CLEARANCE`, touches any link that is not
part of the hand itself (the links its last arm joint moves). Links far from the segment are
culled by their bounding spheres.
"""

from __future__ import annotations

import functools

import coal
import numpy as np
import pinocchio as pin

from optgesture.collision import collision_model
from optgesture.collision.geometry import sphere_centres
from optgesture.robot.model import Robot

HAND_CLEARANCE = 0.03  # [m] the segment's end near the hand that is not tested
EYE_RADIUS = 0.05  # [m] a head: a viewer closer than this to a link is inside the robot


@functools.lru_cache(maxsize=32)
def _hand_objects(robot: Robot, effector: int) -> np.ndarray:
    """Geometry objects moved by the joint of an effector's frame (the hand's own links)."""
    model = robot.model
    joint = model.frames[robot.effector_frame_ids[effector]].parentJoint
    geometry = collision_model(robot).geometry
    own = []
    for j in geometry.joints:
        k = int(j)
        while k > 0 and k != joint:
            k = model.parents[k]
        own.append(k == joint and joint > 0)
    out = np.array(own, dtype=bool)
    out.setflags(write=False)  # cached: shared by every caller
    return out


def _world(robot: Robot, points_base: np.ndarray) -> np.ndarray:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.q_from_angles(robot.rest))
    T = data.oMf[robot.base_frame_id]
    return np.atleast_2d(points_base) @ T.rotation.T + T.translation


def _segment(a: np.ndarray, b: np.ndarray) -> tuple[coal.Capsule, coal.Transform3s]:
    """A zero-radius capsule from a to b."""
    d = b - a
    length = float(np.linalg.norm(d))
    z = d / max(length, 1e-12)
    x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    return coal.Capsule(0.0, length), coal.Transform3s(R, 0.5 * (a + b))


def hand_visibility(
    robot: Robot, angles: np.ndarray, eye_base: np.ndarray, hands_base: np.ndarray
) -> np.ndarray:
    """Whether each hand is in sight at each sample.

    Args:
        robot: the robot.
        angles: (T, nv) joint angles [rad].
        eye_base: (3,) the viewer's eye, base frame [m].
        hands_base: (T, n, 3) the hands' tool-frame positions, base frame [m].

    Returns:
        (T, n) True where the line of sight to the hand is clear.

    """
    model = collision_model(robot)
    geometry = model.geometry
    meshes = geometry.meshes
    data = robot.model.createData()
    gdata = pin.GeometryData(meshes)
    Q = robot.configurations(angles)
    centres, _ = sphere_centres(robot, geometry, Q)  # (T, G, 3), world
    eye = _world(robot, eye_base)[0]
    T, n = hands_base.shape[:2]
    hands = _world(robot, hands_base.reshape(-1, 3)).reshape(T, n, 3)
    own = [_hand_objects(robot, e) for e in range(n)]
    req, res = coal.CollisionRequest(), coal.CollisionResult()
    out = np.ones((T, n), dtype=bool)
    for t in range(T):
        placed = False
        for e in range(n):
            d = hands[t, e] - eye
            length = float(np.linalg.norm(d))
            end = eye + d * max(length - HAND_CLEARANCE, 0.0) / max(length, 1e-12)
            # distance from each sphere centre to the segment eye-end
            u = end - eye
            s = np.clip((centres[t] - eye) @ u / max(u @ u, 1e-12), 0.0, 1.0)
            gap = np.linalg.norm(centres[t] - (eye + s[:, None] * u), axis=1)
            near = np.flatnonzero((gap <= geometry.radii) & ~own[e])
            if near.size == 0:
                continue
            if not placed:
                pin.updateGeometryPlacements(robot.model, data, meshes, gdata, Q[t])
                placed = True
            shape, tf = _segment(eye, end)
            for g in near.tolist():
                res.clear()
                M = gdata.oMg[g]
                tg = coal.Transform3s(M.rotation, M.translation)
                if coal.collide(shape, tf, meshes.geometryObjects[g].geometry, tg, req, res):
                    out[t, e] = False
                    break
    return out


def inside_robot(robot: Robot, eye_base: np.ndarray) -> str | None:
    """The link whose convex proxy holds a viewer's head at rest, else None.

    The head is a sphere of :data:`EYE_RADIUS` around the eye (base frame [m]).
    """
    model = collision_model(robot)
    geometry = model.geometry
    hulls = geometry.hulls
    data = robot.model.createData()
    gdata = pin.GeometryData(hulls)
    pin.updateGeometryPlacements(robot.model, data, hulls, gdata, robot.q_from_angles(robot.rest))
    eye = _world(robot, eye_base)[0]
    head = coal.Sphere(EYE_RADIUS)
    tf = coal.Transform3s(np.eye(3), eye)
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    for g, obj in enumerate(hulls.geometryObjects):
        M = gdata.oMg[g]
        res = coal.DistanceResult()
        d = coal.distance(
            head, tf, obj.geometry, coal.Transform3s(M.rotation, M.translation), req, res
        )
        if d < 0:
            return geometry.links[g]
    return None
