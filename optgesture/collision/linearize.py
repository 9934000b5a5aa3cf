"""Linearized collision constraints (TrajOpt style) from Coal distances between convex proxies.

At a configuration, the signed distance of two convex hulls and its witness points give the
distance's gradient with respect to the joint angles (the envelope theorem): with ``n`` the
unit normal from the first shape to the second and ``p1``, ``p2`` the nearest points,
``d(theta + dtheta) ~ d + n . (J_p2 - J_p1) dtheta``, where ``J_p`` is the Jacobian of a point
fixed to its link. The optimizer keeps ``d + g . (theta - theta0) >= margin`` as a linear
constraint, re-linearized at each outer iteration.

Every active pair is linearized, arm against arm and arm against body. A body link moves with
no arm joint, so only the arm's side of its Jacobian is non-zero. Concave body links are split
into convex parts (:mod:`optgesture.collision.decompose`): the PR2 base's single hull would
hold the arms at rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from optgesture.collision.check import GROUPS
from optgesture.collision.model import CollisionModel
from optgesture.robot.model import Robot


@dataclass(frozen=True)
class Linearization:
    """One linearized distance: ``distance + gradient . (theta - theta0) >= target``.

    Attributes:
        sample: index of the configuration it was taken at.
        pair: the two links.
        distance: signed hull distance at ``theta0`` [m].
        gradient: (nv,) derivative of the distance with respect to the joint angles [m/rad].

    """

    sample: int
    pair: tuple[str, str]
    distance: float
    gradient: np.ndarray


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def _point_jacobian(model: pin.Model, data: pin.Data, joint: int, p: np.ndarray) -> np.ndarray:
    """(3, nv) Jacobian of a world point p [m] rigidly attached to a joint's frame."""
    J = pin.getJointJacobian(model, data, joint, pin.LOCAL_WORLD_ALIGNED)
    return J[:3] - _skew(p - data.oMi[joint].translation) @ J[3:]


def witnesses(res) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nearest points ``p1``, ``p2`` of a Coal distance result and the unit normal from 1 to 2.

    Coal's normal where it has one, else ``p2 - p1``; the distance's gradient is then
    ``n . (J_p2 - J_p1)`` for Jacobians of the two points.
    """
    p1, p2 = np.asarray(res.getNearestPoint1()), np.asarray(res.getNearestPoint2())
    n = np.asarray(res.normal, float)
    if np.linalg.norm(n) < 1e-12:
        n = p2 - p1
    return p1, p2, n / max(np.linalg.norm(n), 1e-12)


def active_pairs(model: CollisionModel, groups: tuple[str, ...] = GROUPS) -> np.ndarray:
    """Indices (into the hull model's collision pairs) of the active geometry pairs in groups."""
    of = np.array([model.pairs[k][2] for k in model.active_pair], dtype=object)
    return np.asarray(model.active)[np.isin(of, groups)]


def pairs_of_arm(model: CollisionModel, arm: str, against: set[str]) -> np.ndarray:
    """Active geometry pairs between one arm and the groups in ``against`` (arms, "body")."""
    groups = model.geometry.groups
    out = []
    for i in np.asarray(model.active).tolist():
        cp = model.geometry.hulls.collisionPairs[i]
        a, b = groups[cp.first], groups[cp.second]
        if (a == arm and b in against) or (b == arm and a in against):
            out.append(i)
    return np.array(out, dtype=int)


def linearize(
    robot: Robot,
    model: CollisionModel,
    angles: np.ndarray,
    activation: float,
    groups: tuple[str, ...] = GROUPS,
    pairs: np.ndarray | None = None,
) -> list[Linearization]:
    """Distances below ``activation`` at each configuration, with their gradients.

    Args:
        robot: the robot.
        model: its collision model.
        angles: (S, nv) configurations [rad].
        activation: only pairs closer than this are returned [m].
        groups: the pair groups to linearize ("arm-arm", "arm-body").
        pairs: the geometry pairs to linearize (indices into the hull model's collision
            pairs); default: every active pair of ``groups``.

    Returns:
        For each configuration, per link pair closer than ``activation``, the closest of its
        geometry pairs.

    """
    hulls = model.geometry.hulls
    gdata = pin.GeometryData(hulls)
    for req in gdata.distanceRequests:
        req.enable_signed_distance = True
    data = robot.model.createData()
    pairs = active_pairs(model, groups) if pairs is None else np.asarray(pairs, dtype=int)
    joints = model.geometry.joints
    out: list[Linearization] = []
    for s, a in enumerate(np.atleast_2d(angles)):
        q = robot.q_from_angles(a)
        pin.computeJointJacobians(robot.model, data, q)
        pin.updateGeometryPlacements(robot.model, data, hulls, gdata, q)
        best: dict[tuple[str, str], Linearization] = {}
        for i in pairs.tolist():
            res = pin.computeDistance(hulls, gdata, i)
            d = float(res.min_distance)
            if d >= activation:
                continue
            cp = hulls.collisionPairs[i]
            link_pair = (model.geometry.links[cp.first], model.geometry.links[cp.second])
            if link_pair in best and best[link_pair].distance <= d:
                continue
            p1, p2, n = witnesses(res)
            J1 = _point_jacobian(robot.model, data, int(joints[cp.first]), p1)
            J2 = _point_jacobian(robot.model, data, int(joints[cp.second]), p2)
            best[link_pair] = Linearization(s, link_pair, d, n @ (J2 - J1))
        out += best.values()
    return out


def check_gradient(
    robot: Robot, model: CollisionModel, angles: np.ndarray, step: float = 1e-6
) -> tuple[np.ndarray, np.ndarray]:
    """The analytic gradient of the closest proxy distance and a finite difference.

    For tests: both (nv,) [m/rad]; they agree where the closest pair and its witness features
    do not change within ``step``.
    """
    lin = min(linearize(robot, model, angles[None], np.inf), key=lambda x: x.distance)

    def dist(a: np.ndarray) -> float:
        return next(
            x.distance for x in linearize(robot, model, a[None], np.inf) if x.pair == lin.pair
        )

    fd = np.array(
        [(dist(angles + step * e) - dist(angles - step * e)) / (2 * step) for e in np.eye(robot.nv)]
    )
    return lin.gradient, fd
