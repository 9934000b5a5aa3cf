"""Surface-covering convex decomposition of concave link meshes, and capsules fitted to links.

A concave body link (the PR2's base with its wheel wells, Baxter's pedestal) has a convex hull
far larger than itself: the PR2's base hull is 1.7x its mesh's volume and holds the arms at
rest. :func:`decompose` splits the mesh's *triangles* into clusters, greedily, by the plane
(a coordinate or principal axis, at a quantile of the triangle centroids) that shrinks the sum
of the clusters' hull volumes the most. Every triangle lies in its cluster's hull, so the union
of the part hulls covers the whole surface, which is what a distance or contact between
surfaces can touch. V-HACD (``vhacdx``, trimesh's decomposition) was tried first: its parts
left up to 22 cm of the PR2 base's surface uncovered (37% of surface samples more than 5 mm
outside every part), so a collision check on them would not be conservative.

:func:`fit_capsule` returns the capsule around a point set along its principal axis, a cheap
proxy (Coal's capsule distances need no support search over vertices) that contains the hull.
"""

from __future__ import annotations

import hashlib
import io
import logging
import zipfile
from dataclasses import dataclass
from pathlib import Path

import coal
import numpy as np

from optgesture.atomic import write_atomic
from optgesture.cache import private_cache_dir

log = logging.getLogger(__name__)

MIN_GAIN = 0.005
"""A split must shrink the summed hull volume by this fraction of the link's hull volume."""

QUANTILES = (0.25, 0.5, 0.75)


def hull_volume(points: np.ndarray) -> float | None:
    """Volume of the convex hull of points [m^3]; None when they are (nearly) flat."""
    if len(points) < 4:
        return None
    centred = points - points.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    if sv[2] < 1e-6 * max(sv[0], 1e-12):
        return None
    vec = coal.StdVec_Vec3s()
    for p in points:
        vec.append(p)
    return float(coal.Convex.convexHull(vec, True, None).computeVolume())


def _axes(centroids: np.ndarray) -> np.ndarray:
    """The three coordinate axes and the principal axes of the centroids, (6, 3)."""
    centred = centroids - centroids.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False) if len(centroids) > 1 else (0, 0, [])
    return np.vstack([np.eye(3), np.reshape(vt, (-1, 3))])


@dataclass
class _Cluster:
    faces: np.ndarray  # indices of its triangles
    volume: float  # its hull's volume [m^3]
    split: tuple[np.ndarray, np.ndarray, float, float] | None = None  # best children
    searched: bool = False


def _best_split(
    vertices: np.ndarray, triangles: np.ndarray, centroids: np.ndarray, cluster: _Cluster
) -> None:
    """Find the cluster's split with the smallest summed child hull volume (in place)."""
    cluster.searched = True
    faces = cluster.faces
    if len(faces) < 2:
        return
    c = centroids[faces]
    best = cluster.volume
    for axis in _axes(c):
        s = c @ axis
        for q in np.unique(np.quantile(s, QUANTILES)):
            low = s <= q
            if low.all() or not low.any():
                continue
            parts = (faces[low], faces[~low])
            vols = [hull_volume(vertices[np.unique(triangles[f])]) for f in parts]
            if vols[0] is None or vols[1] is None:
                continue
            if vols[0] + vols[1] < best:
                best = vols[0] + vols[1]
                cluster.split = (parts[0], parts[1], vols[0], vols[1])


VERSION = 2  # of the algorithm and its cache entries: a change invalidates them (2: checksum)


def decompose(vertices: np.ndarray, triangles: np.ndarray, max_parts: int) -> list[np.ndarray]:
    """:func:`split_mesh`, cached on disk by the mesh's content (``optgesture.cache``).

    iCub's 21 body links take 12 s to split; every process of a batch would pay it again. An
    entry holds its full key and the SHA-256 of its labels; one that does not match them, or
    whose labels are not a partition of the triangles into at most ``max_parts`` non-empty
    parts, is computed again (a part left out would leave its triangles unchecked).
    """
    vertices = np.ascontiguousarray(vertices, dtype=float)
    triangles = np.ascontiguousarray(triangles, dtype=np.int64)
    h = hashlib.sha256(f"decompose v{VERSION} {max_parts}".encode())
    h.update(vertices.tobytes())
    h.update(triangles.tobytes())
    key = h.hexdigest()
    path = private_cache_dir("decompose") / f"{key[:24]}.npz"
    labels = _read(path, key, len(triangles), max_parts)
    if labels is not None:
        return [np.flatnonzero(labels == k) for k in range(int(labels.max()) + 1)]
    parts = split_mesh(vertices, triangles, max_parts)
    labels = np.empty(len(triangles), dtype=np.int32)
    for k, faces in enumerate(parts):
        labels[faces] = k
    try:
        buf = io.BytesIO()
        np.savez(buf, labels=labels, key=np.array(key), sha256=np.array(_digest(labels)))
        write_atomic(path, buf.getvalue())
    except OSError as exc:  # a read-only home: work without the cache
        log.debug("cannot cache a decomposition in %s: %s", path.parent, exc)
    return parts


def _digest(labels: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(labels, dtype=np.int32).tobytes()).hexdigest()


def _read(path: Path, key: str, n: int, max_parts: int) -> np.ndarray | None:
    """A cached entry's labels if it is this key's, intact, and a partition; else None."""
    try:
        with np.load(path, allow_pickle=False) as doc:
            labels, stored, digest = doc["labels"], str(doc["key"]), str(doc["sha256"])
    except FileNotFoundError:
        return None
    except (
        OSError,
        ValueError,
        KeyError,
        EOFError,
        TypeError,
        AttributeError,
        zipfile.BadZipFile,
    ) as exc:
        log.warning("unreadable decomposition cache %s (%s); computing it again", path, exc)
        return None
    ok = (
        stored == key
        and labels.shape == (n,)
        and labels.dtype == np.int32
        and digest == _digest(labels)
        and n > 0
        and labels.min() == 0
        and labels.max() < max_parts
        and np.unique(labels).size == labels.max() + 1
    )
    if not ok:
        log.warning("decomposition cache %s does not match its mesh; computing it again", path)
        return None
    return labels


def split_mesh(vertices: np.ndarray, triangles: np.ndarray, max_parts: int) -> list[np.ndarray]:
    """Split a mesh's triangles into at most ``max_parts`` clusters with tight hulls.

    Args:
        vertices: (n, 3) mesh vertices [m].
        triangles: (m, 3) vertex indices of the triangles.
        max_parts: the most clusters returned (1: the whole mesh).

    Returns:
        The clusters' triangle indices, in a deterministic order; together they hold every
        triangle once. A mesh whose hull no split shrinks by :data:`MIN_GAIN` stays whole.

    """
    vertices = np.asarray(vertices, dtype=float)
    triangles = np.asarray(triangles, dtype=int)
    total = hull_volume(vertices[np.unique(triangles)])
    if total is None or max_parts <= 1:
        return [np.arange(len(triangles))]
    centroids = vertices[triangles].mean(axis=1)
    clusters = [_Cluster(np.arange(len(triangles)), total)]
    while len(clusters) < max_parts:
        for cl in clusters:
            if not cl.searched:
                _best_split(vertices, triangles, centroids, cl)
        gains = [cl.volume - cl.split[2] - cl.split[3] if cl.split else -1.0 for cl in clusters]
        k = int(np.argmax(gains))
        if gains[k] < MIN_GAIN * total:
            break
        a, b, va, vb = clusters[k].split  # type: ignore[misc]
        clusters[k : k + 1] = [_Cluster(a, va), _Cluster(b, vb)]
    return [np.sort(cl.faces) for cl in clusters]


@dataclass(frozen=True)
class CapsuleFit:
    """A capsule around a point set.

    Attributes:
        centre: (3,) centre of its axis segment, in the points' frame [m].
        rotation: (3, 3) rotation whose z axis is the capsule's axis.
        radius: its radius [m].
        half_length: half the length of its axis segment [m].

    """

    centre: np.ndarray
    rotation: np.ndarray
    radius: float
    half_length: float

    @property
    def volume(self) -> float:
        """Its volume [m^3]."""
        r, h = self.radius, self.half_length
        return float(np.pi * r * r * (2.0 * h) + 4.0 / 3.0 * np.pi * r**3)

    def shape(self) -> coal.Capsule:
        """The Coal capsule (axis along its own z)."""
        return coal.Capsule(self.radius, 2.0 * self.half_length)

    def placement(self) -> tuple[np.ndarray, np.ndarray]:
        """``(rotation, centre)`` of the capsule in the points' frame."""
        return self.rotation, self.centre


def fit_capsule(points: np.ndarray) -> CapsuleFit:
    """The capsule along the points' principal axis that contains them all.

    The radius is the largest distance from the axis (through the centre of the points'
    bounding box in that axis frame); the segment is then as short as the end caps allow.

    Args:
        points: (n, 3) points [m], n >= 2.

    """
    P = np.asarray(points, dtype=float)
    mean = P.mean(axis=0)
    _, _, vt = np.linalg.svd(P - mean, full_matrices=False)
    z = vt[0] / np.linalg.norm(vt[0])
    x = vt[1] - (vt[1] @ z) * z
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    local = (P - mean) @ R
    lo, hi = local.min(axis=0), local.max(axis=0)
    mid = 0.5 * (lo + hi)
    mid[2] = 0.0
    radial = np.linalg.norm(local[:, :2] - mid[:2], axis=1)
    radius = float(radial.max())
    # each point must lie within the caps: |z - z_end| <= sqrt(r^2 - radial^2)
    reach = np.sqrt(np.maximum(radius**2 - radial**2, 0.0))
    top = float(np.max(local[:, 2] - reach))
    bottom = float(np.min(local[:, 2] + reach))
    if top < bottom:  # a ball is enough
        top = bottom = 0.5 * (top + bottom)
    mid[2] = 0.5 * (top + bottom)
    return CapsuleFit(
        centre=mean + R @ mid,
        rotation=R,
        radius=radius,
        half_length=0.5 * (top - bottom),
    )
