"""Display meshes for the playback page: each link's visual mesh, capped in triangles.

For display only: collisions and verification read the URDF's meshes themselves
(:mod:`optgesture.collision`), never these. A link's mesh above :data:`MAX_FACES` triangles is
simplified by quadric decimation (trimesh's ``simplify_quadric_decimation``, which runs the
``fast-simplification`` package); every mesh is sent to the page as one indexed triangle mesh
(12 bytes a vertex and a triangle), not as the URDF's file (an STL repeats each vertex of
each triangle; Baxter's COLLADA files are 30 MB of text). Vertices are split where faces meet
at a sharp angle, so edges stay sharp once the browser computes vertex normals.

Results are cached on disk (``optgesture.cache``), keyed by the mesh file's bytes, its scale
and the cap: Baxter's 409 000 triangles take about 6 s to read out of Coal and simplify.
"""

from __future__ import annotations

import hashlib
import io
import logging
from pathlib import Path
from typing import Any, cast

import numpy as np
import trimesh

from optgesture.atomic import write_atomic
from optgesture.cache import cache_dir
from optgesture.collision.geometry import mesh_triangles

log = logging.getLogger(__name__)

MAX_FACES = 5000  # triangles a link at most, on the page
VERSION = 2


def _key(path: Path, scale: np.ndarray, max_faces: int) -> str:
    h = hashlib.sha256(f"display v{VERSION} {max_faces}".encode())
    h.update(np.asarray(scale, float).tobytes())
    h.update(path.read_bytes())
    return h.hexdigest()[:24]


def simplify(vertices: np.ndarray, faces: np.ndarray, max_faces: int) -> tuple[Any, Any]:
    """A mesh with at most ``max_faces`` triangles, split at sharp edges for shading.

    Quadric decimation first; a mesh of many separate parts cannot collapse below a few
    triangles a part, so then the parts of least area are left out until it fits.

    Args:
        vertices: (n, 3) vertices.
        faces: (m, 3) vertex indices of the triangles.
        max_faces: the cap.

    Returns:
        (vertices (float32), faces (uint32)).

    """
    mesh = trimesh.Trimesh(vertices, faces, process=True)
    if len(mesh.faces) > max_faces:
        mesh = mesh.simplify_quadric_decimation(face_count=max_faces)
    if len(mesh.faces) > max_faces:  # many small parts (Baxter's W0: 2459), each a few faces
        parts = sorted(mesh.split(only_watertight=False), key=lambda m: -m.area)
        kept, count = [], 0
        for part in parts:  # the largest first; the parts left out are the smallest
            if count + len(part.faces) <= max_faces:
                kept.append(part)
                count += len(part.faces)
        log.debug("display mesh: %d of %d parts kept", len(kept), len(parts))
        mesh = cast(trimesh.Trimesh, trimesh.util.concatenate(kept))  # of meshes: a mesh
    mesh = mesh.smooth_shaded  # vertices split where faces meet at a sharp angle
    return np.asarray(mesh.vertices, np.float32), np.asarray(mesh.faces, np.uint32)


def display_mesh(geometry_object: Any, max_faces: int = MAX_FACES) -> tuple[Any, Any] | None:
    """A visual geometry's mesh for display, in the file's units (before its mesh scale).

    Args:
        geometry_object: a Pinocchio visual ``GeometryObject`` with a mesh file, loaded as a
            Coal BVH (its vertices already scaled by ``meshScale``).
        max_faces: at most this many triangles.

    Returns:
        (vertices (n, 3) float32, faces (m, 3) uint32), or None when the geometry is not a
        mesh read from a file (Pinocchio's own loading applies then).

    """
    shape = geometry_object.geometry
    path = Path(geometry_object.meshPath or "")
    if not path.is_file() or not hasattr(shape, "tri_indices") or shape.num_tris == 0:
        return None
    scale = np.asarray(geometry_object.meshScale, float)
    if np.any(scale == 0):
        return None
    entry = cache_dir() / "display" / f"{_key(path, scale, max_faces)}.npz"
    try:
        with np.load(entry, allow_pickle=False) as z:
            return z["vertices"], z["faces"]
    except (OSError, ValueError, KeyError):
        pass  # not cached yet, or unreadable: compute
    vertices = np.asarray(shape.vertices(), float).reshape(-1, 3) / scale
    out = simplify(vertices, mesh_triangles(shape), max_faces)
    log.debug("%s: %d -> %d triangles for display", path.name, shape.num_tris, len(out[1]))
    try:
        entry.parent.mkdir(parents=True, exist_ok=True)
        buf = io.BytesIO()
        np.savez(buf, vertices=out[0], faces=out[1])
        write_atomic(entry, buf.getvalue())
    except OSError as exc:  # a read-only home: work without the cache
        log.debug("cannot cache a display mesh in %s: %s", entry.parent, exc)
    return out
