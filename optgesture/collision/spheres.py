"""Bounding spheres of a robot's collision shapes along a trajectory, and their distances.

Each geometry object's sphere (:attr:`optgesture.collision.geometry.Geometry.centres`,
``radii``) contains its proxy and its mesh, so the spheres' distances bound the shapes' from
below: the collision check culls and bounds pairs with them, the linearized avoidance and the
lines of sight cull with them.
"""

from __future__ import annotations

import numpy as np

from optgesture.collision.geometry import Geometry
from optgesture.robot.model import Robot
from optgesture.robot.placements import joint_placements


def sphere_centres(
    robot: Robot, geometry: Geometry, Q: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Bounding sphere centres at each configuration, and how far each shape moves per step.

    Args:
        robot: the robot.
        geometry: its geometry.
        Q: (T, nq) configurations of the reduced model.

    Returns:
        ``(centres, steps)``: (T, G, 3) world positions of the sphere centres [m], and
        (T - 1, G) bounds on how far any point of each shape moves from one configuration to
        the next, ``|dc| + r |dR|`` [m].

    """
    R, p = joint_placements(robot.model, Q)  # (T, J, 3, 3), (T, J, 3)
    T, joints = len(R), geometry.joints
    centres = np.empty((T, len(joints), 3))
    for j in np.unique(joints).tolist():  # per joint, its objects' centres in one product
        objs = np.flatnonzero(joints == j)
        local = (R[:, j].reshape(-1, 3) @ geometry.centres[objs].T).reshape(T, 3, -1)
        centres[:, objs] = local.transpose(0, 2, 1) + p[:, j, None]
    # |R' - R|_2 = 2 sin(theta / 2) = sqrt(3 - tr(R^T R')) for the relative rotation angle theta
    trace = np.einsum("tjab,tjab->tj", R[:-1], R[1:])
    spin = np.sqrt(np.maximum(3.0 - trace, 0.0))[:, joints]
    steps = np.linalg.norm(np.diff(centres, axis=0), axis=2) + geometry.radii * spin
    return centres, steps


def sphere_distances(
    geometry: Geometry, centres: np.ndarray, first: np.ndarray, second: np.ndarray
) -> np.ndarray:
    """(T, P) distances between bounding spheres, a lower bound of the shapes' distance [m].

    Args:
        geometry: the robot's geometry.
        centres: (T, G, 3) sphere centres from :func:`sphere_centres` [m].
        first: (P,) geometry indices of the pairs' first objects.
        second: (P,) geometry indices of the pairs' second objects.

    """
    X = np.ascontiguousarray(centres.transpose(2, 1, 0))  # (3, G, T): rows gather fast
    gap = np.zeros((len(first), len(centres)))
    for x in X:
        d = x[first]
        d -= x[second]
        d *= d
        gap += d
    np.sqrt(gap, out=gap)
    gap -= (geometry.radii[first] + geometry.radii[second])[:, None]
    return np.ascontiguousarray(gap.T)
