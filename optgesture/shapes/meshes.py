"""Loading, cleaning and normalizing user mesh files (OBJ, STL, PLY, GLB/GLTF)."""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np
import trimesh

from optgesture.errors import MeshError, short_repr

logger = logging.getLogger(__name__)

#: File extensions :func:`load_mesh` accepts (lower case, without the dot).
MESH_FORMATS: tuple[str, ...] = ("obj", "stl", "ply", "glb", "gltf")

# A mesh whose total area is below this fraction of (largest extent)^2 counts as degenerate.
_MIN_RELATIVE_AREA = 1e-12
#: The fewest distinct vertices a cleaned mesh may have (a flat square: 4).
MIN_VERTICES = 4


def _one_line(text: str, limit: int = 200) -> str:
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 3] + "..."


def _read(path: Path, file_type: str) -> trimesh.Trimesh:
    """Read a file into one mesh, baking scene transforms; raise MeshError on any failure."""
    try:
        scene = trimesh.load_scene(str(path), file_type=file_type, process=False)
        meshes = [g for g in scene.dump() if isinstance(g, trimesh.Trimesh)]
    except Exception as exc:  # trimesh and its loaders raise anything on garbage input
        reason = _one_line(f"{type(exc).__name__}: {exc}")
        raise MeshError(f"{path.name}: cannot read as {file_type.upper()} ({reason})") from exc
    meshes = [m for m in meshes if len(m.faces) > 0]
    if not meshes:
        raise MeshError(f"{path.name}: empty mesh (the file contains no triangle faces)")
    vertices = np.concatenate([np.asarray(m.vertices, dtype=float) for m in meshes])
    offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
    faces = np.concatenate([np.asarray(m.faces) + o for m, o in zip(meshes, offsets, strict=True)])
    # geometry only: texture coordinates and materials would keep split vertices apart
    return trimesh.Trimesh(vertices=vertices, faces=faces, process=False)


def clean_mesh(mesh: trimesh.Trimesh, name: str = "<mesh>") -> trimesh.Trimesh:
    """Clean a mesh in place and return it.

    Merges duplicate (split) vertices, drops degenerate and duplicate faces and unreferenced
    vertices, then makes the winding consistent and, for every closed body, the normals point
    outwards. Open surfaces are kept as they are otherwise. None of this changes the shape: a
    vertex that is not a finite number is refused, not dropped (dropping it and its faces
    made a tetrahedron one triangle), and so is a mesh that cleaning leaves with fewer than
    :data:`MIN_VERTICES` vertices (a single triangle is no shape to trace).

    Args:
        mesh: the mesh to clean (modified in place).
        name: how to call the mesh in error messages (usually the file name).

    Returns:
        The same mesh object, cleaned.

    Raises:
        MeshError: the mesh has no faces, a vertex that is not finite, coordinates whose
            extent overflows, or no area or fewer than :data:`MIN_VERTICES` vertices left (all
            vertices on a point or a line, one triangle).

    """
    if len(mesh.faces) == 0:
        raise MeshError(f"{name}: empty mesh (no faces)")
    n_vertices, n_faces = len(mesh.vertices), len(mesh.faces)
    _check_finite(mesh, name)
    mesh.merge_vertices(merge_tex=True, merge_norm=True)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    if len(mesh.faces) == 0:
        raise MeshError(
            f"{name}: degenerate mesh (all {n_faces} faces have zero area; "
            "vertices coincide or are collinear)"
        )
    _check_shape(mesh, name, n_faces)
    trimesh.repair.fix_normals(mesh, multibody=True)  # flips inside-out closed bodies only
    logger.debug(
        "%s: cleaned %d/%d -> %d/%d vertices/faces, watertight=%s",
        name,
        n_vertices,
        n_faces,
        len(mesh.vertices),
        len(mesh.faces),
        mesh.is_watertight,
    )
    return mesh


def _check_finite(mesh: trimesh.Trimesh, name: str) -> None:
    """Refuse a vertex that is not a finite number, and extents that overflow."""
    n_vertices = len(mesh.vertices)
    bad = np.flatnonzero(~np.isfinite(mesh.vertices).all(axis=1))
    if len(bad):
        first = ", ".join(f"{c:g}" for c in mesh.vertices[bad[0]])
        raise MeshError(
            f"{name}: {len(bad)} of {n_vertices} vertices are not finite numbers "
            f"(vertex {bad[0] + 1} is ({first}))"
        )
    with np.errstate(over="ignore"):
        extents = np.ptp(mesh.vertices, axis=0)
    if not np.isfinite(extents).all():
        raise MeshError(f"{name}: coordinates too large (the mesh's extents overflow)")


def _check_shape(mesh: trimesh.Trimesh, name: str, n_faces: int) -> None:
    """Refuse what cleaning left of a mesh of ``n_faces`` faces when it is no shape to trace."""
    extent = float(mesh.extents.max())
    if not extent > 0.0 or mesh.area <= _MIN_RELATIVE_AREA * extent**2:
        raise MeshError(f"{name}: degenerate mesh (zero surface area, extents {mesh.extents})")
    if len(mesh.vertices) < MIN_VERTICES:
        left = (
            f"one triangle is left of its {n_faces} faces once coincident vertices merge"
            if n_faces > 1
            else "a single triangle"
        )
        raise MeshError(
            f"{name}: degenerate mesh ({left}; a shape needs at least {MIN_VERTICES} vertices)"
        )


def require_file(path: Path) -> None:
    """Check that a mesh file exists (nothing is read).

    Raises:
        MeshError: ``path`` is missing or a directory; the message starts with its name.

    """
    if not path.is_file():
        what = "is a directory, not a mesh file" if path.is_dir() else "file not found"
        raise MeshError(f"{path.name}: {what} ({path})")


def load_mesh(path: str | Path) -> trimesh.Trimesh:
    """Load a mesh file as one clean triangle mesh, in the file's own units and frame.

    Multi-part files and scenes (GLB/GLTF) are concatenated into one mesh with their node
    transforms applied. The result is cleaned with :func:`clean_mesh`; open (non-watertight)
    surfaces are accepted.

    Args:
        path: mesh file; its extension (one of :data:`MESH_FORMATS`) selects the reader.

    Returns:
        The cleaned mesh, vertices in file units.

    Raises:
        MeshError: missing file, unsupported or unreadable format, empty or degenerate mesh.
            The one-line message starts with the file name.

    """
    path = Path(path)
    require_file(path)
    file_type = path.suffix.lower().lstrip(".")
    if file_type not in MESH_FORMATS:
        raise MeshError(
            f"{path.name}: unsupported mesh format '{path.suffix}'; "
            f"supported: {', '.join(MESH_FORMATS)}"
        )
    mesh = _read(path, file_type)
    clean_mesh(mesh, name=path.name)
    logger.info(
        "loaded %s: %d vertices, %d faces, extents %s, watertight=%s",
        path.name,
        len(mesh.vertices),
        len(mesh.faces),
        np.array2string(mesh.extents, precision=4),
        mesh.is_watertight,
    )
    return mesh


def normalize(mesh: trimesh.Trimesh, size: float) -> tuple[trimesh.Trimesh, np.ndarray]:
    """Centre a mesh at its bounding-box centre and scale it to a given largest extent.

    Args:
        mesh: the mesh in file coordinates (not modified).
        size: wanted largest bounding-box extent [m].

    Returns:
        ``(normalized, T_object_file)``: a new mesh in the object frame, and the 4x4
        homogeneous transform that maps file coordinates into the object frame
        (``p_object = T_object_file @ [p_file, 1]``).

    Raises:
        MeshError: ``size`` is not a finite number > 0, or the mesh has zero extent.

    """
    try:
        size_value = float(size)
    except (TypeError, ValueError):
        raise MeshError(f"size must be a number [m], got {short_repr(size)}") from None
    if not math.isfinite(size_value) or size_value <= 0.0:
        raise MeshError(f"size must be a finite number > 0 [m], got {short_repr(size)}")
    extent = float(mesh.extents.max()) if len(mesh.vertices) else 0.0
    if not extent > 0.0:
        raise MeshError("cannot normalize a mesh with zero extent")
    scale = size_value / extent
    center = mesh.bounds.mean(axis=0)
    transform = np.eye(4)
    transform[:3, :3] *= scale
    transform[:3, 3] = -scale * center
    normalized = mesh.copy()
    normalized.apply_transform(transform)
    return normalized, transform
