"""Is each hand in the viewer's sight? Ray tests against the robot's collision meshes (Coal).

The line of sight runs from the viewer's eye to the hand's tool frame. The hand counts as
hidden when that segment, less its last :data:`HAND_CLEARANCE`, touches any link that is not
part of the hand itself (the links its last arm joint moves). Links far from the segment are
culled by their bounding spheres, for all samples at once; only the samples with a link near
are posed and ray-tested.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import coal
import numpy as np
import pinocchio as pin

from optgesture.collision import collision_model
from optgesture.collision.spheres import sphere_centres
from optgesture.robot.model import Robot

HAND_CLEARANCE = 0.03  # [m] the segment's end near the hand that is not tested
EYE_RADIUS = 0.05  # [m] a head: a viewer closer than this to a link is inside the robot
CULL_MARGIN = 1e-9  # [m] slack of the vectorized culling over the exact test that follows
CULL_SLACK = 1e-12  # [-] and its slack on squared distances, relative to the squares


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


def _base_pose(robot: Robot) -> pin.SE3:
    """``T_world_base`` at rest."""
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.q_from_angles(robot.rest))
    return data.oMf[robot.base_frame_id]


def _world(robot: Robot, points_base: np.ndarray, T: pin.SE3 | None = None) -> np.ndarray:
    """Points from the base frame to the world frame [m] (``T``: the base pose, if known)."""
    T = _base_pose(robot) if T is None else T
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


def _end(eye: np.ndarray, hand: np.ndarray) -> np.ndarray:
    """The end of the tested segment: :data:`HAND_CLEARANCE` short of the hand [m]."""
    d = hand - eye
    length = float(np.linalg.norm(d))
    return eye + d * max(length - HAND_CLEARANCE, 0.0) / max(length, 1e-12)


def _near(eye: np.ndarray, end: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """(G,) True where a bounding sphere (centres (G, 3), radii (G,) [m]) meets eye-end."""
    u = end - eye
    s = np.clip((centres - eye) @ u / max(u @ u, 1e-12), 0.0, 1.0)
    return np.linalg.norm(centres - (eye + s[:, None] * u), axis=1) <= radii


def _candidates(
    eye: np.ndarray, hands: np.ndarray, centres: np.ndarray, radii: np.ndarray
) -> np.ndarray:
    """(T, n, G) the spheres that may meet each segment, for all samples at once.

    :func:`_end` and :func:`_near` vectorized (squared distances expanded), with slack for
    their rounding (:data:`CULL_MARGIN`, :data:`CULL_SLACK`): a superset of what
    :func:`_near` finds, which then decides.

    Args:
        eye: (3,) the eye [m].
        hands: (T, n, 3) the hands [m].
        centres: (T, G, 3) the sphere centres [m].
        radii: (G,) their radii [m].

    """
    d = hands - eye
    length = np.sqrt(np.einsum("tni,tni->tn", d, d))
    u = d * (np.maximum(length - HAND_CLEARANCE, 0.0) / np.maximum(length, 1e-12))[..., None]
    uu = np.einsum("tni,tni->tn", u, u)[:, None]  # (T, 1, n)
    rel = centres - eye  # (T, G, 3)
    rel2 = np.einsum("tgi,tgi->tg", rel, rel)[..., None]  # (T, G, 1)
    ru = rel @ u.transpose(0, 2, 1)  # (T, G, n)
    s = np.clip(ru / np.maximum(uu, 1e-12), 0.0, 1.0)
    # |rel - s u|^2 expanded: each term is at most |rel|^2, its rounding far within the slack
    gap2 = rel2 - s * (2.0 * ru - s * uu)
    reach = ((radii + CULL_MARGIN) ** 2)[:, None] + CULL_SLACK * rel2
    return (gap2 <= reach).transpose(0, 2, 1)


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
    return views_visibility(robot, angles, [eye_base], hands_base)[0]


def views_visibility(
    robot: Robot, angles: np.ndarray, eyes_base: Sequence[np.ndarray], hands_base: np.ndarray
) -> np.ndarray:
    """:func:`hand_visibility` for several viewers, posing the robot once for all of them.

    The spheres that may meet a line of sight are found for all samples at once; only the
    samples with one are posed, and only those segments are ray-tested.

    Args:
        robot: the robot.
        angles: (T, nv) joint angles [rad].
        eyes_base: (V,) the viewers' eyes, (3,) each, base frame [m].
        hands_base: (T, n, 3) the hands' tool-frame positions, base frame [m].

    Returns:
        (V, T, n) True where the line of sight from a viewer to a hand is clear.

    """
    geometry = collision_model(robot).geometry
    Q = robot.configurations(angles)
    centres, _ = sphere_centres(robot, geometry, Q)  # (T, G, 3), world
    T_wb = _base_pose(robot)
    T, n = hands_base.shape[:2]
    hands = _world(robot, hands_base.reshape(-1, 3), T_wb).reshape(T, n, 3)
    own = np.array([_hand_objects(robot, e) for e in range(n)]).reshape(n, -1)
    poses = _Poses(robot, geometry.meshes, Q)
    out = np.ones((len(eyes_base), T, n), dtype=bool)
    for v, eye_base in enumerate(eyes_base):
        eye = _world(robot, eye_base, T_wb)[0]
        maybe = _candidates(eye, hands, centres, geometry.radii) & ~own[None]
        for t, e in np.argwhere(maybe.any(axis=2)).tolist():
            end = _end(eye, hands[t, e])
            near = np.flatnonzero(_near(eye, end, centres[t], geometry.radii) & ~own[e])
            if near.size:
                out[v, t, e] = not poses.blocked(t, _segment(eye, end), near)
    return out


class _Poses:
    """The collision meshes posed at one sample at a time (on demand), and segment tests."""

    def __init__(self, robot: Robot, meshes: pin.GeometryModel, Q: np.ndarray) -> None:
        self.robot, self.meshes, self.Q = robot, meshes, Q
        self.placed: dict[int, coal.Transform3s] = {}
        self.t = -1

    @functools.cached_property
    def _state(self) -> tuple:
        """Pinocchio's data, the geometry's data, the shapes, a request and a result."""
        shapes = [obj.geometry for obj in self.meshes.geometryObjects]
        return (
            self.robot.model.createData(),
            pin.GeometryData(self.meshes),
            shapes,
            coal.CollisionRequest(),
            coal.CollisionResult(),
        )

    def blocked(
        self, t: int, segment: tuple[coal.Capsule, coal.Transform3s], objects: np.ndarray
    ) -> bool:
        """Whether a segment touches any of some geometry objects at sample t."""
        data, gdata, shapes, req, res = self._state
        if t != self.t:
            pin.updateGeometryPlacements(self.robot.model, data, self.meshes, gdata, self.Q[t])
            self.placed.clear()
            self.t = t
        shape, tf = segment
        for g in objects.tolist():
            tg = self.placed.get(g)
            if tg is None:
                tg = self.placed[g] = coal.Transform3s(gdata.oMg[g])
            res.clear()
            if coal.collide(shape, tf, shapes[g], tg, req, res):
                return True
        return False


def inside_robot(robot: Robot, eye_base: np.ndarray) -> str | None:
    """The link whose convex proxy holds a viewer's head at rest, else None.

    The head is a sphere of :data:`EYE_RADIUS` around the eye (base frame [m]). The answer
    is kept per robot and eye (a batch's viewers stay put while its objects move).
    """
    eye = np.asarray(eye_base, float).reshape(3)
    return _inside_robot(robot, eye.tobytes())


@functools.lru_cache(maxsize=64)
def _inside_robot(robot: Robot, eye_bytes: bytes) -> str | None:
    eye_base = np.frombuffer(eye_bytes, float)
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
