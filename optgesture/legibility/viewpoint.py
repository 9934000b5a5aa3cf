"""Viewpoint search: turn the object so that its most identifiable view faces the viewers.

Candidate views are 13 directions of the object's frame (the faces, edges and corners of a
cube, one of each opposite pair, since a silhouette and its mirror image read alike) plus the
direction the unrotated object shows. Each view's silhouette is an occupancy image of dense
surface samples projected along it (:data:`PIXELS` square over the object's bounding sphere,
closed by one pixel, so holes such as a torus's stay open). A view scores

    0.5 * area / largest area + 0.5 * (1 - likeness to the other shapes),

where the likeness is the largest intersection over union with the silhouettes of the other
primitives (each seen along its three axes), after centring, scaling to equal area and trying
the four axis flips. The unrotated view wins ties (within :data:`TIE`). The chosen view is then
turned to face the audience's direction, with the object's up axis kept as upright as it can.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import trimesh
from scipy import ndimage

from optgesture.readonly import read_only
from optgesture.shapes import PRIMITIVES, make_primitive

PIXELS = 48
SAMPLES = 3000
TIE = 0.02
UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class View:
    """The chosen view.

    Attributes:
        direction: unit direction of the object's frame that faces the viewers.
        rotation: (3, 3) ``R_base_object`` turning it to the audience, up kept upright.
        score: its score (0 to 1).
        area: its silhouette's area over the largest candidate's [-].
        distinct: 1 - its likeness to the other shapes [-].

    """

    direction: np.ndarray
    rotation: np.ndarray
    score: float
    area: float
    distinct: float


@functools.lru_cache(maxsize=1)
def _directions() -> np.ndarray:
    """(13, 3) the fixed candidates: unit directions of a cube's faces, edges and corners."""
    out = []
    for v in np.array(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1])).reshape(3, -1).T:
        if np.any(v) and tuple(-v) not in {tuple(o) for o in out}:
            out.append(v)
    d = np.array(out, float)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d.flags.writeable = False  # cached: shared by every caller
    return d


def _basis(d: np.ndarray, up: np.ndarray = UP) -> np.ndarray:
    """(3, 3) columns: d, and two axes across it (the second as close to ``up`` as it gets)."""
    u = up - (up @ d) * d
    if np.linalg.norm(u) < 1e-6:
        u = np.array([1.0, 0.0, 0.0]) - d[0] * d
    u /= np.linalg.norm(u)
    return np.column_stack([d, np.cross(u, d), u])


def silhouette(points: np.ndarray, d: np.ndarray, radius: float) -> np.ndarray:
    """Occupancy image of points projected along d, over a square of side 2 radius."""
    B = _basis(d)
    xy = points @ B[:, 1:]
    edges = np.linspace(-radius, radius, PIXELS + 1)
    img, _, _ = np.histogram2d(xy[:, 0], xy[:, 1], bins=(edges, edges))
    return ndimage.binary_closing(img > 0, iterations=1, border_value=0)


def _normalized(img: np.ndarray) -> np.ndarray:
    """The silhouette centred and scaled to a standard area (nearest-pixel resampling)."""
    ys, xs = np.nonzero(img)
    if len(xs) == 0:
        return img
    cy, cx = ys.mean(), xs.mean()
    s = np.sqrt(len(xs) / (0.25 * PIXELS * PIXELS))  # to a quarter of the image
    g = (np.arange(PIXELS) - PIXELS / 2 + 0.5) * s
    yy, xx = np.meshgrid(g + cy, g + cx, indexing="ij")
    yi, xi = np.round(yy).astype(int), np.round(xx).astype(int)
    ok = (yi >= 0) & (yi < PIXELS) & (xi >= 0) & (xi < PIXELS)
    out = np.zeros_like(img)
    out[ok] = img[yi[ok], xi[ok]]
    return out


def _flips(img: np.ndarray) -> np.ndarray:
    """(8, P, P) the image under the four axis flips, and transposed."""
    a, t = img, img.T
    return np.stack([a, a[::-1], a[:, ::-1], a[::-1, ::-1], t, t[::-1], t[:, ::-1], t[::-1, ::-1]])


def _likeness(img: np.ndarray, refs: np.ndarray) -> float:
    """The largest intersection over union of a normalized silhouette's flips with refs.

    Args:
        img: (P, P) the normalized silhouette.
        refs: (R, P, P) normalized reference silhouettes (0 when R is 0).

    """
    if len(refs) == 0:
        return 0.0
    flips = _flips(img)[:, None]  # (8, 1, P, P)
    inter = np.logical_and(flips, refs).sum(axis=(2, 3))  # (8, R)
    union = np.logical_or(flips, refs).sum(axis=(2, 3))
    iou = np.where(union > 0, inter / np.maximum(union, 1), 0.0)
    return float(max(iou.max(), 0.0))


def _points(mesh: trimesh.Trimesh) -> tuple[np.ndarray, float]:
    pts = trimesh.sample.sample_surface(mesh, SAMPLES, seed=0)[0]
    pts = np.vstack([pts, mesh.vertices]) - mesh.bounds.mean(axis=0)
    return pts, float(np.linalg.norm(pts, axis=1).max()) * 1.05


@functools.lru_cache(maxsize=1)
def _references() -> dict[str, list[np.ndarray]]:
    """Normalized silhouettes of every primitive along its three axes."""
    out = {}
    for name in PRIMITIVES:
        pts, r = _points(make_primitive(name, {}))
        out[name] = [_normalized(silhouette(pts, d, r)) for d in np.eye(3)]
    return read_only(out)  # cached: shared by every caller


@functools.lru_cache(maxsize=16)
def _reference_stack(exclude: str | None) -> np.ndarray:
    """(R, P, P) the references but those of ``exclude``."""
    refs = [img for name, imgs in _references().items() if name != exclude for img in imgs]
    out = np.array(refs, dtype=bool).reshape(-1, PIXELS, PIXELS)
    out.flags.writeable = False  # cached: shared by every caller
    return out


def _score(pts: np.ndarray, r: float, d: np.ndarray, refs: np.ndarray) -> tuple[int, float]:
    """A candidate view's silhouette area [pixels] and distinctness [-]."""
    img = silhouette(pts, d, r)
    return img.sum(), 1.0 - _likeness(_normalized(img), refs)


@dataclass(frozen=True)
class _Fixed:
    """A mesh's surface samples, and the scores of the fixed candidates, :func:`_directions`.

    Attributes:
        points: (N, 3) surface samples and vertices, about the bounds' centre [m].
        radius: the radius of the silhouettes' square [m].
        areas: per fixed candidate, its silhouette's area [pixels].
        distinct: per fixed candidate, 1 - its likeness to the references [-].

    """

    points: np.ndarray
    radius: float
    areas: tuple
    distinct: tuple


def _digest(mesh: trimesh.Trimesh) -> str:
    """A mesh's identity: the hash of its vertices and faces."""
    return hashlib.sha256(
        np.ascontiguousarray(mesh.vertices, float).tobytes()
        + np.ascontiguousarray(mesh.faces, np.int64).tobytes()
    ).hexdigest()


_CACHE: dict[tuple, View] = {}
_FIXED: dict[tuple, _Fixed] = {}
CACHE_SIZE = 64


V = TypeVar("V")  # a view (View, Typical)


def _remember(cache: dict, key: tuple, value: object) -> None:
    """Keep a value, dropping the oldest once the cache holds :data:`CACHE_SIZE`."""
    if len(cache) >= CACHE_SIZE:
        cache.pop(next(iter(cache)))
    cache[key] = value


def cached_view(cache: dict, key: tuple, make: Callable[[], V]) -> V:
    """A view kept in ``cache`` under ``key`` (made by ``make`` once), its arrays read-only."""
    if key not in cache:
        view = make()
        for a in (view.direction, view.rotation):
            a.flags.writeable = False  # shared by every caller
        _remember(cache, key, view)
    return cache[key]


def _fixed(mesh: trimesh.Trimesh, exclude: str | None, digest: str) -> _Fixed:
    """The fixed candidates' scores of a mesh (kept per mesh digest and ``exclude``)."""
    key = (digest, exclude)
    if key not in _FIXED:
        pts, r = _points(mesh)
        pts.flags.writeable = False  # cached: shared by every caller
        refs = _reference_stack(exclude)
        areas, distinct = zip(*(_score(pts, r, d, refs) for d in _directions()), strict=True)
        _remember(_FIXED, key, _Fixed(pts, r, areas, distinct))
    return _FIXED[key]


def best_view(mesh: trimesh.Trimesh, toward: np.ndarray, exclude: str | None = None) -> View:
    """The most identifiable view of a mesh, turned towards a direction.

    The search takes about 50 ms; its result is kept per process for the last 64 meshes and
    directions (a batch or a tuning study solves the same object many times). The fixed
    candidates' scores are kept per mesh: another direction costs about 2 ms.

    Args:
        mesh: the object (object frame).
        toward: unit direction, base frame, from the object towards the viewers.
        exclude: the primitive the object is (not compared with itself), or None.

    """
    toward = np.asarray(toward, float) / np.linalg.norm(toward)
    digest = _digest(mesh)
    key = (digest, toward.tobytes(), exclude)
    return cached_view(_CACHE, key, lambda: _best_view(mesh, toward, exclude, digest))


def _best_view(
    mesh: trimesh.Trimesh, toward: np.ndarray, exclude: str | None, digest: str | None = None
) -> View:
    fixed = _fixed(mesh, exclude, _digest(mesh) if digest is None else digest)
    area, distinct = _score(fixed.points, fixed.radius, toward, _reference_stack(exclude))
    cands = np.vstack([toward, _directions()])  # the unrotated object shows `toward`
    areas = [area, *fixed.areas]
    areas = np.array(areas, float) / max(max(areas), 1)
    distinct = np.array([distinct, *fixed.distinct])
    scores = 0.5 * areas + 0.5 * distinct
    k = int(np.argmax(scores))
    if scores[0] >= scores[k] - TIE:
        k = 0
    d = cands[k]
    # R maps the object's basis around d onto the base's basis around `toward`
    R = _basis(toward) @ _basis(d).T if k else np.eye(3)
    return View(d, R, float(scores[k]), float(areas[k]), float(distinct[k]))
