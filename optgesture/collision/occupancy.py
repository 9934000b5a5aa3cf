"""The voxels of a sampled workspace that lie within a margin of the robot's body.

The body is every collision shape no arm moves, placed at the rest posture: a gesture space
must keep clear of it (:func:`optgesture.robot.workspace.within_margin` takes these voxels
out of each hand's workspace).
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
from scipy.spatial import ConvexHull

from optgesture.collision.geometry import BODY
from optgesture.collision.model import collision_model
from optgesture.robot.model import Robot
from optgesture.robot.workspace import Workspace


def body_occupancy(robot: Robot, workspace: Workspace, margin: float) -> np.ndarray:
    """The voxels within ``margin`` of the robot's body (links no arm moves), at rest.

    Convex proxies are tested by their faces' half-spaces; other primitives by their bounding
    spheres.
    """
    geom = collision_model(robot).geometry
    model, gm = robot.model, geom.hulls
    data, gdata = model.createData(), gm.createData()
    q = robot.q_from_angles(robot.rest)
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, gm, gdata)
    pin.updateFramePlacements(model, data)
    T_bw = data.oMf[robot.base_frame_id].inverse()
    shape = workspace.reach[0].shape
    idx = np.indices(shape).reshape(3, -1).T
    centres = workspace.origin + idx * workspace.voxel
    hit = np.zeros(len(centres), dtype=bool)
    pad = margin + 0.5 * np.sqrt(3) * workspace.voxel  # a voxel touching the body counts
    for g, obj in enumerate(gm.geometryObjects):
        if geom.groups[g] != BODY:
            continue
        T = T_bw * gdata.oMg[g]
        shp = obj.geometry
        if hasattr(shp, "points") and hasattr(shp, "num_points"):
            pts = np.array(shp.points(), float).reshape(-1, 3) @ T.rotation.T + T.translation
            box = np.all((centres >= pts.min(0) - pad) & (centres <= pts.max(0) + pad), axis=1)
            near = np.flatnonzero(box)  # only the voxels in the hull's padded box
            eq = ConvexHull(pts).equations  # n . x + d <= 0 inside
            hit[near] |= np.all(centres[near] @ eq[:, :3].T + eq[:, 3] <= pad, axis=1)
        elif isinstance(shp, coal.Capsule | coal.Sphere):  # the proxies: exact
            half = float(shp.halfLength) if isinstance(shp, coal.Capsule) else 0.0
            a, b = T.act(np.array([0, 0, -half])), T.act(np.array([0, 0, half]))
            ab = b - a
            t = np.clip((centres - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0)
            gap = np.linalg.norm(centres - (a + t[:, None] * ab), axis=1)
            hit |= gap <= float(shp.radius) + pad
        else:  # other primitives: their bounding spheres
            c = T.act(geom.centres[g])
            hit |= np.linalg.norm(centres - c, axis=1) <= geom.radii[g] + pad
    return hit.reshape(shape)
