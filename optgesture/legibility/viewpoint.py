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
from dataclasses import dataclass

import numpy as np
import trimesh
from scipy import ndimage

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


def _directions() -> np.ndarray:
    out = []
    for v in np.array(np.meshgrid([-1, 0, 1], [-1, 0, 1], [-1, 0, 1])).reshape(3, -1).T:
        if np.any(v) and tuple(-v) not in {tuple(o) for o in out}:
            out.append(v)
    d = np.array(out, float)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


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


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    best = 0.0
    for f in (a, a[::-1], a[:, ::-1], a[::-1, ::-1], a.T, a.T[::-1], a.T[:, ::-1], a.T[::-1, ::-1]):
        union = np.logical_or(f, b).sum()
        best = max(best, np.logical_and(f, b).sum() / union if union else 0.0)
    return float(best)


def _points(mesh: trimesh.Trimesh) -> tuple[np.ndarray, float]:
    pts = trimesh.sample.sample_surface(mesh, SAMPLES, seed=0)[0]
    pts = np.vstack([pts, mesh.vertices]) - mesh.bounds.mean(axis=0)
    return pts, float(np.linalg.norm(pts, axis=1).max()) * 1.05


@functools.lru_cache(maxsize=1)
def _references() -> dict[str, list[np.ndarray]]:
    """Normalized silhouettes of every primitive along its three axes."""
    from optgesture.shapes import PRIMITIVES, make_primitive

    out = {}
    for name in PRIMITIVES:
        pts, r = _points(make_primitive(name, {}))
        out[name] = [_normalized(silhouette(pts, d, r)) for d in np.eye(3)]
    return out


_CACHE: dict[tuple, View] = {}
CACHE_SIZE = 64


def best_view(mesh: trimesh.Trimesh, toward: np.ndarray, exclude: str | None = None) -> View:
    """The most identifiable view of a mesh, turned towards a direction.

    The search takes about 50 ms; its result is kept per process for the last 64 meshes and
    directions (a batch or a tuning study solves the same object many times).

    Args:
        mesh: the object (object frame).
        toward: unit direction, base frame, from the object towards the viewers.
        exclude: the primitive the object is (not compared with itself), or None.

    """
    toward = np.asarray(toward, float) / np.linalg.norm(toward)
    digest = hashlib.sha256(
        np.ascontiguousarray(mesh.vertices, float).tobytes()
        + np.ascontiguousarray(mesh.faces, np.int64).tobytes()
    ).hexdigest()
    key = (digest, toward.tobytes(), exclude)
    if key not in _CACHE:
        if len(_CACHE) >= CACHE_SIZE:
            _CACHE.pop(next(iter(_CACHE)))
        view = _best_view(mesh, toward, exclude)
        for a in (view.direction, view.rotation):
            a.flags.writeable = False  # shared by every caller
        _CACHE[key] = view
    return _CACHE[key]


def _best_view(mesh: trimesh.Trimesh, toward: np.ndarray, exclude: str | None) -> View:
    pts, r = _points(mesh)
    refs = [img for name, imgs in _references().items() if name != exclude for img in imgs]
    cands = np.vstack([toward, _directions()])  # the unrotated object shows `toward`
    areas, distinct = [], []
    for d in cands:
        img = silhouette(pts, d, r)
        areas.append(img.sum())
        n = _normalized(img)
        distinct.append(1.0 - max((_iou(n, ref) for ref in refs), default=0.0))
    areas = np.array(areas, float) / max(max(areas), 1)
    scores = 0.5 * areas + 0.5 * np.array(distinct)
    k = int(np.argmax(scores))
    if scores[0] >= scores[k] - TIE:
        k = 0
    d = cands[k]
    # R maps the object's basis around d onto the base's basis around `toward`
    R = _basis(toward) @ _basis(d).T if k else np.eye(3)
    return View(d, R, float(scores[k]), float(areas[k]), float(distinct[k]))
