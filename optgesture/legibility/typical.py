"""The view of a drawn object whose silhouette is most typical of it: true, read as nothing else.

For the stroke techniques (trace, enclose, mold, auto), where the viewer sees the silhouette
drawn as strokes and nothing of the surface. The candidate views are those of
:mod:`optgesture.legibility.viewpoint` (13 fixed directions of the object's frame and the
unrotated view), each turned to the audience with the object's up kept upright.

A view's silhouette contour (orthographic, as the reading sees its candidates) is read by the
$P recognizer (:mod:`optgesture.legibility.recognize`) as if it were the trace: its distance
to each other primitive is the smallest distance to that primitive's silhouettes along the 13
directions (any view of it: the reading turns the other primitives with the object, but their
frames are arbitrary relative to the object's), and to each catalog shape as the reading sees
it (upright). The view's distance [RMS radii] is that to the nearest of them.

The typical views are the principal ones, along one of the object's axes (its faces, profile
and plan: what a drawing of it shows, true to its proportions), when one reads as the object:
farther than :data:`READ` from any other shape. Only when none does is every view a
candidate. Among the candidates the farthest from its nearest other shape wins; views within
:data:`TIE` of it tie, a tie going to the largest silhouette (the largest gesture), and the
unrotated object, if a candidate, is not turned when it already shows the winner's silhouette.

So a brick is seen face-on, its largest face a rectangle (corner-on it was a hexagon); a
cube's faces are squares, as a cylinder's side and a pyramid's base, so it is seen edge-on, a
1.4:1 rectangle 0.10 from anything else (corner-on, a hexagon 0.04 from a circle); a cylinder
and a cone obliquely (from the side they are a square and a triangle, as a box and a
pyramid); a torus from above, its hole in sight; a sphere stays put.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.spatial import ConvexHull

from optgesture.legibility.candidates import Candidate, _catalog_shapes
from optgesture.legibility.reading import _seen
from optgesture.legibility.recognize import batch_distance, cloud
from optgesture.legibility.viewers import camera
from optgesture.legibility.viewpoint import (
    View,
    _basis,
    _digest,
    _directions,
    _remember,
    cached_view,
)
from optgesture.shapes import PRIMITIVES, make_primitive

__all__ = ["TIE", "Typical", "typical_view"]

TIE = 0.01  # [RMS radii] views this close to the best distance tie (the recognizer's noise)
SAME = 0.01  # [RMS radii] a primitive's view is dropped within this of its own floor to one kept
# [RMS radii] a view reads as its own shape beyond this from any other's: twice the floor (a
# contour is 0.025-0.04 from its own shifted templates), above a drawn trace's 0.04-0.05
READ = 0.06
AXIS = np.cos(np.radians(3.0))  # a view within 3 degrees of an object axis is a principal one
REVOLVED = ("sphere", "cylinder", "cone", "torus")  # primitives turned about their z axis
STEP = 5  # the search's walks start at every 5th point: 7 starts of 32, as $P (sqrt(n))
_CACHE: dict[tuple, Typical] = {}
_FIXED: dict[tuple, tuple] = {}
_CATALOG: dict[tuple, dict] = {}


@dataclass(frozen=True)
class Typical(View):
    """The chosen view (:class:`View`), read by the recognizer.

    ``score`` is the recognizer's margin of the view's silhouette, read as a trace, against
    the nearest other shape [-]; ``distinct`` its $P distance to it [RMS radii];
    ``area`` the silhouette's hull area over the largest candidate's [-].

    Attributes:
        nearest: the other primitive or catalog shape the silhouette reads closest to.

    """

    nearest: str


def _camera_of(toward: np.ndarray) -> np.ndarray:
    """(3, 3) ``R_cam_base`` of a viewer along ``toward`` (from the object to the viewer)."""
    return camera(toward, np.zeros(3))[0].T


def _same(trace: np.ndarray, own: np.ndarray, other: np.ndarray) -> bool:
    """Whether a silhouette (its trace cloud and own templates) is another's (its templates).

    The same when the trace is no farther from the other's templates than :data:`SAME` beyond
    its own (the recognizer's floor: a contour is about 0.03 from its own shifted templates).
    """
    floor = batch_distance(trace, own[None], STEP)[0]
    return bool(batch_distance(trace, other.reshape(-1, *own.shape), STEP).min() < floor + SAME)


@functools.lru_cache(maxsize=1)
def _references() -> dict[str, np.ndarray]:
    """Per primitive, (R, P, n, 2) template clouds of its silhouettes along the 13 directions.

    Seen as the typical view's candidates are (the default viewer's camera); a view whose
    silhouette is one already kept is dropped (:func:`_same`: a sphere keeps one), and a solid
    of revolution is seen once per angle to its axis (upright, it shows the same silhouette).
    """
    C = _camera_of(np.array([1.0, 0.0, 0.0])) @ _basis(np.array([1.0, 0.0, 0.0]))
    out = {}
    for name in PRIMITIVES:
        c = Candidate(name, make_primitive(name), True, True)
        kept: list[np.ndarray] = []
        polar: set[float] = set()
        for d in _directions():
            if name in REVOLVED:  # one silhouette per angle to the axis: skip its repeats
                if round(abs(d[2]), 6) in polar:
                    continue
                polar.add(round(abs(d[2]), 6))
            unit, clouds = _seen(c, C @ _basis(d).T)
            if clouds is not None and not (
                kept and _same(cloud(unit, closed=True), clouds, np.stack(kept))
            ):
                kept.append(clouds)
        out[name] = np.stack(kept)
        out[name].flags.writeable = False  # cached: shared by every caller
    return out


def _catalog(R_cam_base: np.ndarray) -> dict[str, np.ndarray]:
    """The catalog's shapes, upright, seen by the camera: name -> (1, P, n, 2) template clouds."""
    key = tuple(np.round(R_cam_base, 6).ravel())
    if key not in _CATALOG:
        out = {}
        for c in _catalog_shapes():
            unit, clouds = _seen(c, R_cam_base)
            if clouds is not None:
                out[c.name] = clouds[None]
        _remember(_CATALOG, key, out)
    return _CATALOG[key]


@dataclass(frozen=True)
class _Reading:
    """One candidate view's silhouette, read as a trace, against the primitives.

    Attributes:
        area: its convex hull's area [m^2].
        trace: (n, 2) its contour's cloud, as a trace's.
        clouds: (P, n, 2) its contour's template clouds.
        floor: the trace's distance to its own templates [RMS radii].
        distances: each other primitive's distance (its nearest view) [RMS radii].

    """

    area: float
    trace: np.ndarray
    clouds: np.ndarray
    floor: float
    distances: dict[str, float]


def _read(mesh: trimesh.Trimesh, R_cam_object: np.ndarray, exclude: str | None) -> _Reading | None:
    """A view's silhouette and how it reads (``R_cam_object``: the camera's axes as rows)."""
    unit, clouds = _seen(Candidate("object", mesh, True, False), R_cam_object)
    if clouds is None:
        return None
    trace = cloud(unit, closed=True)
    area = float(ConvexHull(np.concatenate(unit)).volume)
    floor = float(batch_distance(trace, clouds[None], STEP)[0])
    distances = {
        name: float(batch_distance(trace, refs, STEP).min())
        for name, refs in _references().items()
        if name != exclude
    }
    return _Reading(area, trace, clouds, floor, distances)


def _fixed(mesh: trimesh.Trimesh, C: np.ndarray, exclude: str | None, digest: str) -> tuple:
    """The fixed candidates' readings (kept per mesh, the camera's basis and ``exclude``)."""
    key = (digest, tuple(np.round(C, 6).ravel()), exclude)
    if key not in _FIXED:
        readings = tuple(_read(mesh, C @ _basis(d).T, exclude) for d in _directions())
        _remember(_FIXED, key, readings)
    return _FIXED[key]


def typical_view(mesh: trimesh.Trimesh, toward: np.ndarray, exclude: str | None = None) -> Typical:
    """The view whose silhouette is most typical of a mesh, turned towards a direction.

    The primitives' silhouettes take about 1.6 s once per process; a new mesh about 0.5 s
    (2.5 s for a torus, whose silhouettes are unions of triangles); the 13 fixed views'
    readings are kept per mesh, so another direction costs the unrotated view's reading and
    the catalog's silhouettes from it (0.05-0.3 s). The result is kept per process for the
    last 64 meshes and directions.

    Args:
        mesh: the object (object frame).
        toward: unit direction, base frame, from the object towards the viewers.
        exclude: the primitive the object is (not compared with itself), or None.

    """
    toward = np.asarray(toward, float) / np.linalg.norm(toward)
    digest = _digest(mesh)
    key = (digest, toward.tobytes(), exclude)
    return cached_view(_CACHE, key, lambda: _typical_view(mesh, toward, exclude, digest))


def _typical_view(
    mesh: trimesh.Trimesh, toward: np.ndarray, exclude: str | None, digest: str
) -> Typical:
    R_cam_base = _camera_of(toward)
    C = R_cam_base @ _basis(toward)  # the camera's axes in the basis around `toward`
    readings = [_read(mesh, R_cam_base, exclude), *_fixed(mesh, C, exclude, digest)]
    cands = np.vstack([toward, _directions()])  # the unrotated object shows `toward`
    catalog = _catalog(R_cam_base)
    n = len(readings)
    areas, dist, nearest, margin = np.zeros(n), np.full(n, -np.inf), [""] * n, np.full(n, -1.0)
    for i, r in enumerate(readings):
        if r is None:
            continue
        others = dict(r.distances)
        others.update({k: float(batch_distance(r.trace, v, STEP)[0]) for k, v in catalog.items()})
        areas[i] = r.area
        if not others:
            dist[i], margin[i] = 1.0, 1.0
            continue
        nearest[i] = min(others, key=lambda k: (others[k], k))
        dist[i] = others[nearest[i]]
        margin[i] = (dist[i] - r.floor) / max(dist[i], r.floor, 1e-12)
    if not np.isfinite(dist.max()):
        return Typical(toward, np.eye(3), -1.0, 0.0, 0.0, "")  # no silhouette in any view
    principal = np.abs(cands).max(axis=1) >= AXIS  # along one of the object's axes
    pool = principal & (dist >= READ)
    pool = pool if pool.any() else np.isfinite(dist)
    best = dist[pool].max()
    tied = np.flatnonzero(pool & (dist >= best - TIE))
    k = int(tied[np.argmax(areas[tied])])
    first, best = readings[0], readings[k]
    if k and pool[0] and first is not None and _same(first.trace, first.clouds, best.clouds):
        k = 0  # the unrotated object already shows this silhouette: not turned
    R = _basis(toward) @ _basis(cands[k]).T if k else np.eye(3)
    area = areas[k] / max(areas.max(), 1e-12)
    return Typical(cands[k], R, float(margin[k]), float(area), float(dist[k]), nearest[k])
