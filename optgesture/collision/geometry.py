"""Collision geometry of a robot: URDF shapes on the reduced model, convex hulls, bounding spheres.

Pinocchio loads the URDF's collision (or, on request, visual) geometry onto the robot's
*reduced* model, so every shape moves with the arm angles and the locked joints are fixed at
their config values. Each mesh also gets a convex proxy: its convex hull (``coal.Convex``), or a
fitted capsule where the config asks for one; a concave body link is first split into parts,
each a sub-mesh with its own hull. Primitives (boxes, cylinders, spheres...) are convex already
and are used as they are. The two geometry models, ``hulls`` (the proxies) and ``meshes``, hold
the same objects in the same order, and every proxy contains its mesh.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import TYPE_CHECKING

import coal
import numpy as np
import pinocchio as pin

from optgesture.collision.decompose import decompose, fit_capsule, hull_volume
from optgesture.collision.proxies import proxy_geometry
from optgesture.errors import RobotConfigError, UnknownNameError
from optgesture.robot.model import package_dirs

if TYPE_CHECKING:
    from optgesture.robot.model import Robot

log = logging.getLogger(__name__)

BODY = "body"
"""Group name of the links that no arm moves (torso, head, base...)."""

CAPSULE_RATIO = 1.5
"""``capsules: auto`` fits a capsule where its volume is at most this many times the hull's."""


@dataclass(frozen=True, eq=False)
class Geometry:
    """The robot's collision shapes, hulls and meshes.

    Attributes:
        hulls: geometry model with every mesh replaced by its convex hull.
        meshes: geometry model with the original shapes (BVH meshes and primitives).
        links: per geometry object, the link (frame) it belongs to.
        groups: per geometry object, the effector name of the arm that moves it, or "body".
        joints: per geometry object, its parent joint in the reduced model.
        centres: (G, 3) bounding sphere centres in the parent joint's frame [m].
        radii: (G,) bounding sphere radii [m].
        kind: "collision" or "visual" (the URDF geometry used), or "proxies" (the config's
            capsules, when the meshes are not installed).

    """

    hulls: pin.GeometryModel
    meshes: pin.GeometryModel
    links: tuple[str, ...]
    groups: tuple[str, ...]
    joints: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    kind: str


def convex_hull(points: np.ndarray) -> coal.Convex:
    """Convex hull of points (Coal's qhull wrapper).

    Args:
        points: (n, 3) points [m], n >= 4 and not coplanar.

    """
    vec = coal.StdVec_Vec3s()
    for p in np.asarray(points, dtype=float):
        vec.append(p)
    return coal.Convex.convexHull(vec, False, None)


def mesh_vertices(shape: coal.CollisionGeometry) -> np.ndarray | None:
    """(n, 3) vertices of a BVH mesh in its own frame [m], or None for a primitive."""
    if isinstance(shape, coal.BVHModelBase):
        return np.array(shape.vertices(), dtype=float).reshape(-1, 3)
    return None


def _bounding_sphere(shape: coal.CollisionGeometry) -> tuple[np.ndarray, float]:
    """Centre (shape frame) and radius of a sphere around a shape [m]."""
    shape.computeLocalAABB()
    centre = np.array(shape.aabb_center, dtype=float)
    if isinstance(shape, coal.ConvexBase):
        pts = np.array(shape.points(), dtype=float).reshape(-1, 3)
    else:
        pts = mesh_vertices(shape)
    if pts is None:
        return centre, float(shape.aabb_radius)  # primitives: the sphere around their box
    return centre, float(np.max(np.linalg.norm(pts - centre, axis=1)))


def _load(robot: Robot, source: str) -> tuple[pin.GeometryModel, str]:
    """The URDF's collision geometry (or visual geometry, when allowed and needed).

    When the robot's meshes are not installed, the config's capsule proxies instead.
    """
    cfg = robot.config.collision
    if not robot.meshes:
        return proxy_geometry(robot, source), "proxies"
    urdf, dirs = str(robot.urdf_path), package_dirs(robot)
    try:
        geom = pin.buildGeomFromUrdf(
            robot.model, urdf, pin.GeometryType.COLLISION, package_dirs=dirs
        )
        if len(geom.geometryObjects) > 0:
            return geom, "collision"
        if not cfg.use_visual:
            raise RobotConfigError(
                source,
                "collision",
                "the URDF has no collision geometry; set collision.use_visual: true to use the "
                "visual meshes",
            )
        geom = pin.buildGeomFromUrdf(robot.model, urdf, pin.GeometryType.VISUAL, package_dirs=dirs)
    except (RuntimeError, ValueError) as exc:  # Pinocchio: a mesh file is missing or unreadable
        raise RobotConfigError(
            source, "urdf", f"cannot load the geometry of {urdf}: {exc}"
        ) from None
    if len(geom.geometryObjects) == 0:
        raise RobotConfigError(
            source, "collision.use_visual", "the URDF has neither collision nor visual geometry"
        )
    log.info("%s: no collision geometry in the URDF; using the visual meshes", robot.name)
    return geom, "visual"


def _arm_of_joints(robot: Robot) -> dict[int, str]:
    """Per joint of the reduced model, the effector whose arm moves it (nearest arm root)."""
    model = robot.model
    roots = {model.getJointId(ee.joints[0]): ee.name for ee in robot.config.end_effectors}
    owner: dict[int, str] = {}
    for j in range(model.njoints):
        k = j
        while k > 0 and k not in roots:
            k = model.parents[k]
        owner[j] = roots.get(k, BODY)
    return owner


def mesh_triangles(shape: coal.BVHModelBase) -> np.ndarray:
    """(m, 3) vertex indices of a BVH mesh's triangles."""
    tris = [shape.tri_indices(i) for i in range(shape.num_tris)]
    return np.array([[t[0], t[1], t[2]] for t in tris], dtype=np.int64).reshape(-1, 3)


def sub_mesh(vertices: np.ndarray, triangles: np.ndarray) -> coal.BVHModelOBBRSS:
    """A BVH mesh of some triangles, holding only the vertices they use."""
    used, local = np.unique(triangles, return_inverse=True)
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(triangles), len(used))
    bvh.addVertices(np.ascontiguousarray(vertices[used]))
    bvh.addTriangles(np.ascontiguousarray(local.reshape(-1, 3), dtype=np.int64))
    bvh.endModel()
    return bvh


def _capsule_links(robot: Robot, arm_links: set[str], source: str) -> set[str] | str:
    """The links the config asks capsules for ("auto" is resolved per object later)."""
    wanted = robot.config.collision.capsules
    if wanted == "auto":
        return "auto"
    for i, link in enumerate(wanted):
        if link not in arm_links:
            err = UnknownNameError("arm link", link, f"robot {robot.name}", sorted(arm_links))
            raise RobotConfigError(source, f"collision.capsules[{i}]", str(err))
    return set(wanted)


def _objects(robot: Robot, meshes: pin.GeometryModel, source: str) -> list[tuple]:
    """Per final geometry object: ``(mesh object, hull object, group)``."""
    cfg = robot.config.collision
    owner = _arm_of_joints(robot)
    arm_links = {
        robot.model.frames[o.parentFrame].name
        for o in meshes.geometryObjects
        if owner[o.parentJoint] != BODY
    }
    capsules = _capsule_links(robot, arm_links, source)
    out = []
    for obj in meshes.geometryObjects:
        group, link = owner[obj.parentJoint], robot.model.frames[obj.parentFrame].name
        pts = mesh_vertices(obj.geometry)
        if pts is None:  # a primitive: convex already
            out.append((obj, pin.GeometryObject(obj), group))
            continue
        if len(pts) < 4 or np.linalg.matrix_rank(pts - pts.mean(axis=0), tol=1e-9) < 3:
            raise RobotConfigError(
                source, "urdf", f"the mesh of geometry '{obj.name}' is flat or empty"
            )
        tris = mesh_triangles(obj.geometry)
        clusters = decompose(pts, tris, cfg.body_parts) if group == BODY else [None]
        for k, faces in enumerate(clusters):
            mesh_obj = pin.GeometryObject(obj)
            if faces is not None and len(clusters) > 1:
                mesh_obj.name = f"{obj.name}:part{k}"
                mesh_obj.geometry = sub_mesh(pts, tris[faces])
            part = mesh_vertices(mesh_obj.geometry)
            hull_obj = pin.GeometryObject(mesh_obj)
            hull_obj.geometry = convex_hull(part)
            if group != BODY and (capsules == "auto" or link in capsules):
                fit = fit_capsule(part)
                tight = fit.volume <= CAPSULE_RATIO * (hull_volume(part) or 0.0)
                if capsules != "auto" or tight:
                    hull_obj.geometry = fit.shape()
                    hull_obj.placement = obj.placement * pin.SE3(fit.rotation, fit.centre)
            out.append((mesh_obj, hull_obj, group))
    return out


def build_geometry(robot: Robot) -> Geometry:
    """Load a robot's collision geometry and build the convex proxies and bounding spheres.

    Each mesh gets its convex hull; a body link's mesh is first split into up to
    ``collision.body_parts`` parts (:func:`optgesture.collision.decompose.decompose`), each
    with its sub-mesh and hull; arm links named in ``collision.capsules`` get a fitted capsule
    instead of the hull. Proxies contain their meshes, so proxy distances bound mesh distances
    from below.

    Args:
        robot: an :class:`optgesture.robot.model.Robot`.

    Raises:
        RobotConfigError: the URDF has no usable geometry, a mesh cannot be loaded, or
            ``collision.capsules`` names a link that is not on an arm.

    """
    source = str(robot.config_path)
    loaded, kind = _load(robot, source)
    hulls, meshes = pin.GeometryModel(), pin.GeometryModel()
    links, groups, joints, centres, radii = [], [], [], [], []
    for obj_mesh, obj_hull, group in _objects(robot, loaded, source):
        meshes.addGeometryObject(obj_mesh)
        hulls.addGeometryObject(obj_hull)
        centre, radius = _bounding_sphere(obj_hull.geometry)
        links.append(robot.model.frames[obj_mesh.parentFrame].name)
        groups.append(group)
        joints.append(obj_mesh.parentJoint)
        centres.append(obj_hull.placement.act(centre))
        radii.append(radius)
    log.debug(
        "%s: %d %s geometry objects from %d in the URDF",
        robot.name,
        len(links),
        kind,
        len(loaded.geometryObjects),
    )
    return Geometry(
        hulls=hulls,
        meshes=meshes,
        links=tuple(links),
        groups=tuple(groups),
        joints=np.array(joints, dtype=int),
        centres=np.array(centres, dtype=float).reshape(-1, 3),
        radii=np.array(radii, dtype=float),
        kind=kind,
    )
