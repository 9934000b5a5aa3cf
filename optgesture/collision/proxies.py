"""Capsule proxies from the robot config, standing in for meshes that are not installed.

Pepper's and NAO's meshes are under SoftBank's licence and installed only by the user, through
qibullet's installer. Without them, ``collision.proxies`` gives each link capsules (radius, and
the two ends of the axis in the link's frame, or the origin of a child frame). They become a
Pinocchio geometry model on the reduced model, like the URDF's shapes would, so collision
checking, avoidance and playback use them unchanged.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import coal
import numpy as np
import pinocchio as pin

from optgesture.errors import RobotConfigError, UnknownNameError

if TYPE_CHECKING:
    from optgesture.robot.model import Robot


def _rotation_z_to(axis: np.ndarray) -> np.ndarray:
    """A rotation whose z column is the unit axis."""
    z = axis / np.linalg.norm(axis)
    x = np.cross([0.0, 1.0, 0.0] if abs(z[1]) < 0.9 else [1.0, 0.0, 0.0], z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _frame_in_link(model: pin.Model, frame: str, link: str) -> np.ndarray:
    """The origin of ``frame`` in ``link``'s frame, at the neutral configuration [m]."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    T_wl = data.oMf[model.getFrameId(link)]
    return T_wl.actInv(data.oMf[model.getFrameId(frame)].translation)


def proxy_geometry(robot: Robot, source: str, model: pin.Model | None = None) -> pin.GeometryModel:
    """The config's proxies as a geometry model on the robot's reduced model.

    Playback passes the full URDF ``model`` instead, to draw them.

    Raises:
        RobotConfigError: no proxies configured, an unknown link or frame, an ``end`` or
            ``to`` that coincides with ``start`` (key named).

    """
    proxies = robot.config.collision.proxies
    if not proxies:
        raise RobotConfigError(
            source,
            "collision.proxies",
            "the robot's meshes are not installed and no capsule proxies are configured",
        )
    model = robot.model if model is None else model
    frames = sorted({f.name for f in model.frames if f.type == pin.FrameType.BODY})
    geom = pin.GeometryModel()
    for i, p in enumerate(proxies):
        key = f"collision.proxies[{i}]"
        for name, k in ((p.link, "link"), (p.to, "to")):
            if name is not None and not model.existFrame(name):
                err = UnknownNameError("link", name, f"robot {robot.name}", frames)
                raise RobotConfigError(source, f"{key}.{k}", str(err))
        fid = model.getFrameId(p.link)
        frame = model.frames[fid]
        start = np.asarray(p.start, float)
        end = None
        if p.to is not None:
            end = _frame_in_link(model, p.to, p.link)
        elif p.end is not None:
            end = np.asarray(p.end, float)
        if end is None:
            shape, local = coal.Sphere(p.radius), pin.SE3(np.eye(3), start)
        else:
            axis = end - start
            length = float(np.linalg.norm(axis))
            if length < 1e-6:
                raise RobotConfigError(source, key, "the capsule's ends coincide")
            shape = coal.Capsule(p.radius, length)
            local = pin.SE3(_rotation_z_to(axis), 0.5 * (start + end))
        obj = pin.GeometryObject(
            f"{p.link}_proxy{i}", frame.parentJoint, fid, frame.placement * local, shape
        )
        obj.meshColor = np.array([0.75, 0.75, 0.8, 1.0])
        geom.addGeometryObject(obj)
    return geom
