"""Keeping the hands in sight: linearized sight-line clearances for the optimizer's outer loop.

At each stroke knot, for each viewer and hand, the line of sight from the eye to the hand
(less its last :data:`~optgesture.legibility.visibility.HAND_CLEARANCE`) is a thin capsule;
its signed Coal distance to each other link's convex proxy, with the witness points and the
Jacobians, gives a linear row as for collisions (TrajOpt's scheme): a point of the sight line
at fraction ``t`` of the way to the hand moves with ``t`` times the hand's Jacobian, a point
of the link with the link. Rows ask for :data:`CLEARANCE` at most a trust-region step at a
time. The metrics (:mod:`optgesture.legibility.visibility`) re-check on the meshes.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin

from optgesture.collision import collision_model
from optgesture.collision.linearize import _point_jacobian, witnesses
from optgesture.legibility.viewers import Audience
from optgesture.legibility.visibility import HAND_CLEARANCE, _hand_objects, _segment
from optgesture.robot.model import Robot

CLEARANCE = 0.02  # [m] the sight line should pass this far from any other link
RADIUS = 0.005  # [m] of the sight-line capsule (EPA needs a volume)
TRUST = 0.3  # [rad] the most joint motion a row asks for per re-solve


def _posed(robot: Robot, angles: np.ndarray):
    """Kinematics, Jacobians and proxy placements at one configuration."""
    hulls = collision_model(robot).geometry.hulls
    data, gdata = robot.model.createData(), pin.GeometryData(hulls)
    q = robot.q_from_angles(angles)
    pin.computeJointJacobians(robot.model, data, q)
    pin.updateFramePlacements(robot.model, data)
    pin.updateGeometryPlacements(robot.model, data, hulls, gdata, q)
    return data, gdata


def clearance(
    robot: Robot,
    audience: Audience,
    angles: np.ndarray,
    viewer: int,
    hand: int,
    posed: tuple | None = None,
) -> tuple[float, np.ndarray]:
    """How far one hand's line of sight passes from the other links, and its gradient.

    Args:
        robot: the robot.
        audience: the viewers.
        angles: (nv,) joint angles [rad].
        viewer: index of the viewer.
        hand: index of the end-effector.
        posed: :func:`_posed` at ``angles``, when the caller has it.

    Returns:
        ``(distance, gradient)``: the signed distance from the line of sight to the nearest
        other link's convex proxy [m] (< 0: hidden), and its derivative with respect to the
        joint angles (nv,) [m/rad].

    """
    model = collision_model(robot)
    hulls = model.geometry.hulls
    data, gdata = posed if posed is not None else _posed(robot, angles)
    own = _hand_objects(robot, hand)
    eye = data.oMf[robot.base_frame_id].act(audience.viewers[viewer].eye)
    f = robot.effector_frame_ids[hand]
    d = data.oMf[f].translation - eye
    length = float(np.linalg.norm(d))
    end = eye + d * max(length - HAND_CLEARANCE, 0.0) / max(length, 1e-12)
    _, tf = _segment(eye, end)
    sight = coal.Capsule(RADIUS, float(np.linalg.norm(end - eye)))
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    best = None
    for g, obj in enumerate(hulls.geometryObjects):
        if own[g]:
            continue
        M = gdata.oMg[g]
        res = coal.DistanceResult()
        T = coal.Transform3s(M.rotation, M.translation)
        dist = coal.distance(sight, tf, obj.geometry, T, req, res)
        if best is None or dist < best[0]:
            best = (dist, g, res)
    if best is None:
        return np.inf, np.zeros(robot.nv)
    dist, g, res = best
    p1, p2, normal = witnesses(res)
    t = float(np.clip((p1 - eye) @ d / max(length**2, 1e-12), 0.0, 1.0))
    J_hand = pin.getFrameJacobian(robot.model, data, f, pin.LOCAL_WORLD_ALIGNED)[:3]
    J_link = _point_jacobian(robot.model, data, int(model.geometry.joints[g]), p2)
    return float(dist) + RADIUS, normal @ (J_link - t * J_hand)


def sight_rows(
    robot: Robot, audience: Audience, angles: np.ndarray, knots: np.ndarray
) -> tuple[dict[tuple[int, int, int], tuple], float, int]:
    """Linear rows that clear the hands' lines of sight at the given knots.

    Args:
        robot: the robot.
        audience: the viewers.
        angles: (K, nv) joint angles at the knots [rad].
        knots: the knots to keep the hands visible at (the stroke's).

    Returns:
        ``(rows, worst, hidden)``: per (knot, viewer, hand) closer than :data:`CLEARANCE`,
        a row ``(segment, a, b, lower)`` as for :func:`optgesture.nlp.solve.optimize`;
        the smallest sight-line clearance [m] (>= 0 when every hand is in sight); the number
        of hidden (knot, viewer, hand) triples.

    """
    K = len(angles)
    rows: dict[tuple[int, int, int], tuple] = {}
    worst, hidden = np.inf, 0
    for k in np.asarray(knots, int).tolist():
        posed = _posed(robot, angles[k])
        for i in range(len(audience.viewers)):
            for e in range(robot.n_effectors):
                dist, grad = clearance(robot, audience, angles[k], i, e, posed)
                worst = min(worst, dist)
                hidden += dist < 0
                if dist >= CLEARANCE:
                    continue
                need = min(CLEARANCE - dist, TRUST * float(np.linalg.norm(grad)))
                lower = need + float(grad @ angles[k])
                seg, wa, wb = (k, 1.0, 0.0) if k < K - 1 else (K - 2, 0.0, 1.0)
                rows[(k, i, e)] = (seg, wa * grad, wb * grad, lower)
    return rows, float(worst), int(hidden)
