"""Mirror symmetry of an object and mirror-paired samples (left hand = mirror of right hand)."""

from __future__ import annotations

import logging
import numbers
from collections.abc import Sequence

import numpy as np
import shapely
import trimesh
from numpy.typing import ArrayLike
from scipy.spatial import cKDTree
from shapely.geometry.polygon import orient

from optgesture.errors import MeshError, UnknownNameError
from optgesture.shapes.samples import SampleMode, Samples
from optgesture.shapes.sampling import (
    SAMPLE_MODES,
    _unit,
    along_polyline,
    sample_surface,
    silhouette,
    view_basis,
)

logger = logging.getLogger(__name__)

_MAX_CHECKED_VERTICES = 2000  # is_mirror_symmetric checks at most this many vertices
_CANDIDATE_FACES = 16  # faces (nearest by centre) tried per point before an exact search
_SEAM_GAP = 0.4  # surface: keep-out band from the plane / sqrt(area / n)
_MIN_BAND_AREA = 0.25  # fall back to no band if it leaves < this share of the half's area
_PERPENDICULAR_TOL = 1e-6  # |view_direction . plane_normal| allowed in outline mode


def _reflect(points: np.ndarray, offset: float, normal: np.ndarray) -> np.ndarray:
    """Reflect rows through the plane ``x . normal = offset`` (``offset = 0``: vectors)."""
    return points - 2.0 * (points @ normal - offset)[:, None] * normal


def _check_even(n: int) -> int:
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise MeshError(f"n must be an even integer >= 2 for mirrored sampling, got {n!r}")
    if n % 2:
        raise MeshError(f"n must be even for mirrored sampling, got {n}")
    if n < 2:
        raise MeshError(f"n must be an even integer >= 2 for mirrored sampling, got {n}")
    return int(n)


def _near_faces(mesh: trimesh.Trimesh, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance to and index of the closest of the 16 faces nearest by centre, per point.

    Vectorized; the distance bounds the distance to the surface from above.
    """
    k = min(_CANDIDATE_FACES, len(mesh.faces))
    _, faces = cKDTree(mesh.triangles_center).query(points, k=k)
    faces = np.asarray(faces).reshape(len(points), k)
    repeated = np.repeat(points, k, axis=0)
    closest = trimesh.triangles.closest_point(mesh.triangles[faces.reshape(-1)], repeated)
    distance = np.linalg.norm(closest - repeated, axis=1).reshape(-1, k)
    best = np.argmin(distance, axis=1)
    rows = np.arange(len(points))
    return distance[rows, best], faces[rows, best]


def is_mirror_symmetric(
    mesh: trimesh.Trimesh,
    plane_point: ArrayLike,
    plane_normal: ArrayLike,
    tol: float = 1e-3,
) -> bool:
    """Whether a mesh is its own mirror image about a plane.

    Every vertex (of larger meshes an evenly strided subset of 2000) reflected through the
    plane must lie within ``tol * max_extent`` of the surface: first checked against the
    vertices (symmetric tessellation), then nearby faces, then exactly.

    Args:
        mesh: the object mesh, in the object frame [m].
        plane_point: a point on the plane, object frame [m].
        plane_normal: normal of the plane, object frame (normalized here).
        tol: allowed distance of a reflected vertex from the surface / largest extent [-].

    Returns:
        ``True`` when the mesh is mirror-symmetric about the plane within ``tol``.

    Raises:
        MeshError: an empty mesh, or a zero ``plane_normal``.

    """
    normal = _unit(plane_normal, "plane_normal")
    offset = float(np.asarray(plane_point, dtype=float).reshape(3) @ normal)
    if len(mesh.faces) == 0:
        raise MeshError("cannot test the symmetry of an empty mesh")
    vertices = np.asarray(mesh.vertices, dtype=float)
    limit = float(tol) * float(mesh.extents.max())
    if len(vertices) > _MAX_CHECKED_VERTICES:
        keep = np.linspace(0, len(vertices) - 1, _MAX_CHECKED_VERTICES).round().astype(np.intp)
        vertices = vertices[keep]
    mirrored = _reflect(vertices, offset, normal)
    # 1. on a vertex: on the surface; farther than the longest edge from every vertex: off it
    distance, _ = cKDTree(mesh.vertices).query(mirrored)
    rest = mirrored[distance > limit]
    if len(rest) == 0:
        return True
    edges = np.diff(mesh.triangles[:, [0, 1, 2, 0]], axis=1)
    if distance.max() - np.sqrt(np.einsum("ijk,ijk->ij", edges, edges).max()) > limit:
        return False
    # 2. on one of the faces nearest by centre: an upper bound on the surface distance
    bound, _ = _near_faces(mesh, rest)
    rest = rest[bound > limit]
    # 3. exact distances, a few first so that an asymmetric mesh is rejected quickly
    for chunk in (rest[:16], rest[16:]):
        if len(chunk) and trimesh.proximity.closest_point(mesh, chunk)[1].max() > limit:
            return False
    return True


def _surface_half(
    mesh: trimesh.Trimesh, half_n: int, seed: int, offset: float, normal: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Farthest-point samples on the positive half, a band above the plane.

    A sample ``d`` above the plane is ``2 d`` from its mirror image; a band of
    ``0.4 sqrt(area / n)`` makes the seam gap match the spacing elsewhere.
    """
    band = _SEAM_GAP * float(np.sqrt(mesh.area / (2 * half_n)))
    half = None
    for shift in (band, 0.0):
        half = trimesh.intersections.slice_mesh_plane(
            mesh, normal, (offset + shift) * normal, cap=False
        )
        if half is not None and len(half.faces) and half.area >= _MIN_BAND_AREA * mesh.area / 2:
            break
        logger.debug("mirrored sampling: the band %.3g [m] leaves too little area", shift)
    if half is None or len(half.faces) == 0 or not half.area > 0.0:
        raise MeshError("mirrored sampling: the mesh has no surface on the positive side")
    points = np.array(sample_surface(half, half_n, seed=seed).points)
    # the half is open, so normals come from the original mesh's faces (outward)
    distance, face = _near_faces(mesh, points)
    far = distance > 1e-9 * float(mesh.extents.max())
    if far.any():
        face[far] = trimesh.proximity.closest_point(mesh, points[far])[2]
    normals = np.asarray(mesh.face_normals, dtype=float)[face].copy()
    if not mesh.is_watertight:  # as sample_surface does for an open mesh
        normals[np.einsum("ij,ij->i", normals, points - mesh.centroid) < 0.0] *= -1.0
    return points, normals / np.linalg.norm(normals, axis=1, keepdims=True)


def _half_outline(polygon: shapely.Polygon, n2: np.ndarray, c: float, size: float) -> np.ndarray:
    """The polygon's boundary in ``x . n2 >= c`` but off that line: (k, 2) vertices, CCW."""
    t2 = np.array([-n2[1], n2[0]])
    big = 4.0 * (size + abs(c)) + 1.0
    base = c * n2
    box = shapely.Polygon(
        [base - big * t2, base + big * t2, *(base + big * (n2 + s * t2) for s in (1, -1))]
    )
    clipped = polygon.intersection(box)
    parts = [p for p in getattr(clipped, "geoms", [clipped]) if isinstance(p, shapely.Polygon)]
    parts = [p for p in parts if not p.is_empty and p.area > 0.0]
    if not parts:
        raise MeshError("mirrored outline: the silhouette has no part on the positive side")
    logger.debug("positive half of the silhouette: %d part(s), keeping the largest", len(parts))
    ring = np.asarray(orient(max(parts, key=lambda p: p.area), 1.0).exterior.coords)[:-1]
    on_line = np.abs(ring @ n2 - c) <= 1e-9 * max(size, 1e-300)
    cut = on_line & np.roll(on_line, -1)  # edge i (ring[i] -> ring[i + 1]) lies on the line
    if not cut.any() or cut.all():
        raise MeshError("mirrored outline: the silhouette does not cross the symmetry plane")
    starts = np.flatnonzero(cut & ~np.roll(cut, -1)) + 1  # first edge of each run off the line
    # each run: its edges up to the next cut edge; keep the longest run
    runs = [ring[(f + np.arange(np.argmax(np.roll(cut, -f)) + 1)) % len(ring)] for f in starts]
    return max(runs, key=lambda r: float(np.linalg.norm(np.diff(r, axis=0), axis=1).sum()))


def _outline_half(
    mesh: trimesh.Trimesh,
    half_n: int,
    offset: float,
    normal: np.ndarray,
    view_direction: ArrayLike | None,
    up: Sequence[float],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Points and in-plane normals evenly spread along the positive half of the outline."""
    if view_direction is None:
        raise MeshError("outline sampling needs a view_direction")
    basis = view_basis(view_direction, up)
    if abs(float(basis[2] @ normal)) > _PERPENDICULAR_TOL:
        raise MeshError(
            "mirrored outline sampling needs the symmetry plane to contain the view direction;"
            f" view_direction . plane_normal = {float(basis[2] @ normal):.3g}"
        )
    raw = basis[:2] @ normal  # the plane seen from the viewer: the line x2 . n2 = c
    n2, c = raw / np.linalg.norm(raw), offset / float(np.linalg.norm(raw))
    polyline = _half_outline(silhouette(mesh, basis), n2, c, float(mesh.extents.max()))
    total = float(np.linalg.norm(np.diff(polyline, axis=0), axis=1).sum())
    targets = (np.arange(half_n) + 0.5) * (total / half_n)
    points2, normals2 = along_polyline(polyline, targets, closed=False)
    below = np.minimum(points2 @ n2 - c, 0.0)  # rounding only: keep the half non-negative
    points2 -= below[:, None] * n2
    points = points2 @ basis[:2]
    normals = normals2 @ basis[:2]
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return points, normals, basis[2].copy()


def sample_mirrored(  # 8 parameters: sampling.sample's six and the mirror plane
    mesh: trimesh.Trimesh,
    mode: SampleMode | str,
    n: int,
    seed: int,
    plane_point: ArrayLike,
    plane_normal: ArrayLike,
    view_direction: ArrayLike | None = None,
    up: Sequence[float] = (0.0, 0.0, 1.0),
) -> Samples:
    """Sample ``n`` points in mirror pairs about a plane (e.g. the robot's sagittal plane).

    The first ``n / 2`` samples lie on the positive side of the plane (signed distance >= 0);
    sample ``i + n / 2`` is the mirror image (point and normal) of sample ``i``. The mesh is
    assumed symmetric (:func:`is_mirror_symmetric`), else the mirror images are off it.
    ``surface``: :func:`sample_surface` (farthest-point order) on the surface more than
    ``0.4 sqrt(area / n)`` above the plane, about one spacing from the mirror images.
    ``outline``: the positive half of the silhouette, counter-clockwise from the plane back to
    it, at arc lengths ``(k + 0.5) L / (n / 2)``: the full set is evenly spaced along the
    whole outline; conventions as :func:`sample_outline`.

    Args:
        mesh: the object mesh, in the object frame [m].
        mode: ``"surface"`` or ``"outline"``.
        n: number of samples, even (>= 2).
        seed: random seed (surface mode); the same seed gives bit-identical samples.
        plane_point: a point on the symmetry plane, object frame [m].
        plane_normal: normal of the symmetry plane towards the first half, object frame
            (normalized here).
        view_direction: vector from the object towards the viewer, object frame (outline
            mode, required; normalized here).
        up: world direction that appears "up" to the viewer (outline mode).

    Returns:
        ``Samples`` of the mode with points (n, 3) [m] and unit outward normals (n, 3).

    Raises:
        MeshError: ``n`` odd or < 2, a zero ``plane_normal``, nothing on the positive side, or
            (outline) no ``view_direction`` or one not in the plane.
        UnknownNameError: unknown ``mode``.

    """
    n = _check_even(n)
    normal = _unit(plane_normal, "plane_normal")
    offset = float(np.asarray(plane_point, dtype=float).reshape(3) @ normal)
    view = None
    if mode == "surface":
        kind: SampleMode = "surface"
        points, normals = _surface_half(mesh, n // 2, seed, offset, normal)
    elif mode == "outline":
        kind = "outline"
        points, normals, view = _outline_half(mesh, n // 2, offset, normal, view_direction, up)
    else:
        raise UnknownNameError("sampling mode", str(mode), "valid modes are", SAMPLE_MODES, verb="")
    points = np.vstack([points, _reflect(points, offset, normal)])
    normals = np.vstack([normals, _reflect(normals, 0.0, normal)])
    return Samples(points=points, normals=normals, mode=kind, view_direction=view)
