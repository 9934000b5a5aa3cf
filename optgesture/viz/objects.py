"""What a trajectory document refers to, rebuilt for drawing: its robot and traced object."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np

from optgesture.errors import OptGestureError, TrajectoryFormatError
from optgesture.io.provenance import FILE_KEY, resolve
from optgesture.legibility.contour import region_rings
from optgesture.robot.model import Robot, load_robot
from optgesture.shapes import load_mesh, make_primitive, normalize, silhouette

log = logging.getLogger(__name__)
_WARNED: set[tuple[str, str]] = set()  # (file, warning) logged already: playback and plots


def robot_of(doc: dict[str, Any]) -> Robot:
    """The robot a trajectory was made for, found as the file names it.

    A bundled robot by name, a user config by its path relative to the trajectory file then
    its absolute path (:func:`~optgesture.io.provenance.resolve`), else a bundled robot of
    the same name. A config or URDF that differs from the trajectory's (their sha256) is
    logged as a warning, once per file.

    Raises:
        TrajectoryFormatError: no loadable robot, or it lacks joints of the trajectory.

    """
    info = doc.get("robot") or {}
    found = resolve(doc)
    for w in found.warnings:
        if (str(doc.get(FILE_KEY)), w) not in _WARNED:
            log.warning("%s", w)
    reported(doc, found.warnings)
    robot = None
    for ref in filter(None, (found.config, info.get("name"))):
        try:
            robot = robot or load_robot(ref)
        except OptGestureError as exc:
            log.debug("cannot load robot %r: %s", ref, exc)
    if robot is None:
        raise TrajectoryFormatError(f"cannot load the trajectory's robot {info.get('name')!r}")
    missing = sorted(set(robot.joint_names) - set(doc["joint_names"]))
    if missing:
        raise TrajectoryFormatError(f"trajectory has no samples of robot joints {missing}")
    return robot


def reported(doc: dict[str, Any], warnings: list[str]) -> None:
    """Note warnings about a document's robot as shown: :func:`robot_of` logs them no more."""
    _WARNED.update((str(doc.get(FILE_KEY)), w) for w in warnings)


def object_mesh(doc: dict[str, Any]) -> Any | None:
    """The object's mesh in the object frame (as sampled), or None if it cannot be rebuilt.

    A primitive is rebuilt from the resolved spec; a mesh file is read again from its path
    (it may have moved since the solve: then None, with a warning).
    """
    obj = (doc.get("spec") or {}).get("object") or {}
    placed = doc.get("object") or {}
    try:
        if obj.get("primitive"):
            raw = make_primitive(obj["primitive"], obj.get("params") or {})
        else:
            raw = load_mesh(placed["source"])
        mesh, _ = normalize(raw, float(placed["size"]))
    except (OptGestureError, KeyError, TypeError, ValueError) as exc:
        log.warning("object not drawn: %s", exc)
        return None
    return mesh


def object_silhouette(doc: dict[str, Any], basis: np.ndarray, origin: np.ndarray) -> Any | None:
    """The object's silhouette seen along ``basis[2]``, in (right, up) coordinates [m].

    Args:
        doc: the trajectory document.
        basis: (3, 3) rows right, up, view (base frame), as ``view_basis`` gives them.
        origin: base-frame point that maps to (0, 0) [m].

    Returns:
        A shapely polygon with its holes (a ring's opening), or None when the object cannot
        be rebuilt.

    """
    mesh = object_mesh(doc)
    if mesh is None:
        return None
    T = np.asarray(doc["object"]["T_base_object"], float)
    placed = mesh.copy()
    placed.apply_transform(T)
    placed.apply_translation(-np.asarray(origin, float))
    try:
        return silhouette(placed, basis, holes=True)
    except OptGestureError as exc:
        log.warning("silhouette not drawn: %s", exc)
        return None


def object_contour(doc: dict[str, Any], basis: np.ndarray, origin: np.ndarray) -> list[np.ndarray]:
    """The silhouette contour a gesture is judged against, holes included (orthographic).

    Args:
        doc: the trajectory document.
        basis: (3, 3) rows right, up, view (base frame), as ``view_basis`` gives them.
        origin: base-frame point that maps to (0, 0) [m].

    Returns:
        Closed rings (K, 2) in (right, up) coordinates [m] (first point repeated), as
        :func:`optgesture.legibility.contour.region_rings` finds them; empty when the object
        cannot be rebuilt.

    """
    mesh = object_mesh(doc)
    if mesh is None:
        return []
    T = np.asarray(doc["object"]["T_base_object"], float)
    V = np.asarray(mesh.vertices, float) @ T[:3, :3].T + T[:3, 3] - np.asarray(origin, float)
    rings = region_rings((V @ basis[:2].T)[np.asarray(mesh.faces)])
    return [np.vstack([r, r[:1]]) for r in rings]
