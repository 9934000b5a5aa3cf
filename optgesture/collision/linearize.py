"""Linearized collision constraints (TrajOpt style) from Coal distances between convex proxies.

At a configuration, the signed distance of two convex hulls and its witness points give the
distance's gradient with respect to the joint angles (the envelope theorem): with ``n`` the
unit normal from the first shape to the second and ``p1``, ``p2`` the nearest points,
``d(theta + dtheta) ~ d + n . (J_p2 - J_p1) dtheta``, where ``J_p`` is the Jacobian of a point
fixed to its link. The optimizer keeps ``d + g . (theta - theta0) >= margin`` as a linear
constraint, re-linearized at each outer iteration.

Every active pair is linearized, arm against arm and arm against body; Coal is not asked
about pairs whose bounding spheres stay farther apart than the activation distance. A body
link moves with no arm joint, so only the arm's side of its Jacobian is non-zero. Concave body
links are split into convex parts (:mod:`optgesture.collision.decompose`): the PR2 base's
single hull would hold the arms at rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from optgesture.collision.model import CollisionModel
from optgesture.collision.report import GROUPS
from optgesture.collision.spheres import sphere_centres, sphere_distances
from optgesture.robot.model import Robot

SLACK = 1e-5  # [m] added to the sphere culling's activation distance (Coal's tolerances)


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
    if math.sqrt(n @ n) < 1e-12:  # np.linalg.norm, without its overhead
        n = p2 - p1
    return p1, p2, n / max(math.sqrt(n @ n), 1e-12)


def _normal_jacobian(
    model: pin.Model,
    data: pin.Data,
    cache: dict[int, tuple[np.ndarray, np.ndarray]],
    joint: int,
    p: np.ndarray,
    n: np.ndarray,
) -> np.ndarray:
    """(nv,) ``n . J_p``: :func:`_point_jacobian` along a direction, joint Jacobians cached.

    ``n . (v - r x w) = n . v - (n x r) . w`` for the joint's linear and angular rows.
    """
    if joint not in cache:
        J = pin.getJointJacobian(model, data, joint, pin.LOCAL_WORLD_ALIGNED)
        cache[joint] = (J, data.oMi[joint].translation)
    J, origin = cache[joint]
    r = p - origin
    nx, ny, nz = n.tolist()
    rx, ry, rz = r.tolist()
    return np.array([nx, ny, nz, ry * nz - rz * ny, rz * nx - rx * nz, rx * ny - ry * nx]) @ J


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


def _near(
    robot: Robot, model: CollisionModel, angles: np.ndarray, pairs: np.ndarray, below: float
) -> np.ndarray:
    """(S, P) mask of the pairs whose bounding spheres are closer than ``below`` [m].

    The sphere distance bounds the hull distance from below, so the other pairs cannot be
    closer than ``below`` (:data:`SLACK` more keeps Coal's tolerance on the safe side): a pair
    never close at any sample is not handed to Coal.
    """
    geometry, ev = model.geometry, model.evaluator
    if len(pairs) == 0 or not np.isfinite(below):
        return np.ones((len(angles), len(pairs)), dtype=bool)
    centres, _ = sphere_centres(robot, geometry, robot.configurations(angles))
    lower = sphere_distances(geometry, centres, ev.first[pairs], ev.second[pairs])
    return lower < below + SLACK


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
    geometry = model.geometry
    hulls = geometry.hulls
    gdata = pin.GeometryData(hulls)
    for req in gdata.distanceRequests:
        req.enable_signed_distance = True
    data = robot.model.createData()
    pairs = active_pairs(model, groups) if pairs is None else np.asarray(pairs, dtype=int)
    angles = np.atleast_2d(angles)
    # Coal warm-starts each pair's GJK from its previous query (results move within its
    # tolerance): a pair close at some sample is queried at every sample, as without culling
    queried = pairs[_near(robot, model, angles, pairs, activation).any(axis=0)].tolist()
    first, second = model.evaluator.first.tolist(), model.evaluator.second.tolist()
    links, joints = geometry.links, geometry.joints.tolist()
    out: list[Linearization] = []
    for s in range(len(angles)) if queried else []:
        q = robot.q_from_angles(angles[s])
        pin.updateGeometryPlacements(robot.model, data, hulls, gdata, q)
        best: dict[tuple[str, str], tuple[float, int, object]] = {}
        for i in queried:
            res = pin.computeDistance(hulls, gdata, i)  # kept in gdata until the next sample
            d = float(res.min_distance)
            if d >= activation:
                continue
            link_pair = (links[first[i]], links[second[i]])
            if link_pair not in best or d < best[link_pair][0]:
                best[link_pair] = (d, i, res)
        if best:
            pin.computeJointJacobians(robot.model, data, q)
        cache: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        for link_pair, (d, i, res) in best.items():
            p1, p2, n = witnesses(res)
            g2 = _normal_jacobian(robot.model, data, cache, joints[second[i]], p2, n)
            g1 = _normal_jacobian(robot.model, data, cache, joints[first[i]], p1, n)
            out.append(Linearization(s, link_pair, d, g2 - g1))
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
