"""How the gesture reads, per viewer: boundary F against the silhouette, and what it reads as.

For every viewer, the hands' stroke paths are projected into its image plane and compared
with the object's silhouette contour there (:mod:`optgesture.legibility.contour`), and the
$P recognizer (:mod:`optgesture.legibility.recognize`) ranks the candidate shapes
(:mod:`optgesture.legibility.candidates`), each seen by the same viewer, by how closely
their silhouette matches the trace.

Combined over the audience (``audience.combine``): ``weighted`` averages the boundary
figures and each candidate's distance with the viewers' weights; ``worst`` takes the lowest
boundary figures, the longest stroke, and the identification of the viewer for whom the
object leads the least.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull

from optgesture.legibility.candidates import Candidate, Candidates
from optgesture.legibility.contour import (
    BoundaryScore,
    Rings,
    boundary_f,
    region_rings,
    resample,
    ring_length,
    viewer_contour,
)
from optgesture.legibility.drawn import drawn_pieces
from optgesture.legibility.recognize import (
    Identification,
    N,
    cloud,
    greedy_distance,
    identify,
    template_clouds,
)
from optgesture.legibility.viewers import Audience, Viewer

__all__ = ["ALIKE", "ViewerReading", "reading_metrics", "viewer_reading"]

ALIKE = 0.95  # boundary F of two contours above which a viewer cannot tell them apart
CACHED = 512  # candidate templates kept (per process)
I3 = np.eye(3)
_TEMPLATES: dict[tuple, tuple[Rings, np.ndarray | None]] = {}


@dataclass(frozen=True)
class ViewerReading:
    """What one viewer sees of the gesture.

    Attributes:
        rings: the object's silhouette contour [image-plane m].
        boundary: the paths' boundary score against it.
        length_ratio: the paths' length over the contour's, both in the image plane [-].
        distances: each candidate's $P distance to the trace.
        primitives: the candidates among which "first among primitives" is judged (the
            primitives and the object).
        alike: the candidates whose contour is the object's to this viewer (boundary F of
            one contour against the other >= :data:`ALIKE`): reading the trace as one of
            them is reading it right.

    """

    rings: Rings
    boundary: BoundaryScore
    length_ratio: float
    distances: dict[str, float]
    primitives: tuple[str, ...]
    alike: frozenset[str]


def _seen(c: Candidate, R_cam_object: np.ndarray) -> tuple[Rings, np.ndarray | None]:
    """A candidate's unit contour and template clouds, seen along the camera's forward axis.

    Orthographic (the shape only matters: clouds are normalized for position and scale);
    cached by the mesh and the rotation rounded to 0.05 (about 3 degrees: the shape read does
    not change), so that a batch's solves of one object for one audience build each
    template once.
    """
    mesh = c.mesh
    digest = hashlib.blake2b(mesh.vertices.tobytes() + mesh.faces.tobytes(), digest_size=16)
    key = (digest.hexdigest(), tuple(np.round(R_cam_object / 0.05).astype(int).ravel()))
    if key not in _TEMPLATES:
        V = np.asarray(mesh.vertices, float) @ R_cam_object.T  # (right, up, forward)
        faces = np.asarray(mesh.faces)
        if mesh.is_convex:  # a convex body's silhouette: the hull of its vertices
            unit = [V[ConvexHull(V[:, :2]).vertices, :2]]
        else:
            if mesh.is_watertight:  # a closed surface's silhouette: its front faces
                tri = V[faces]
                normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
                sign = np.sign(np.linalg.det(R_cam_object))
                faces = faces[sign * normals[:, 2] < 0]
            unit = region_rings(V[:, :2][faces])
        if len(_TEMPLATES) >= CACHED:
            _TEMPLATES.clear()
        _TEMPLATES[key] = (unit, template_clouds(unit) if unit else None)
    return _TEMPLATES[key]


def _normalized(unit: Rings) -> Rings:
    """A contour moved and scaled as the recognizer's clouds are: centroid 0, RMS radius 1.

    Two candidates whose silhouettes are one shape at different sizes (a box and a domino
    seen face-on, a cube and a cylinder from the side) then coincide, as they do for the
    recognizer, which cannot tell them apart either.
    """
    if not unit:
        return []
    spacing = sum(ring_length(r) for r in unit) / (4 * N)
    pts = np.concatenate([resample(r, spacing, closed=True) for r in unit])
    centre = pts.mean(axis=0)
    scale = float(np.sqrt(((pts - centre) ** 2).sum(axis=1).mean()))
    return [(r - centre) / max(scale, 1e-12) for r in unit]


def viewer_reading(
    viewer: Viewer,
    paths: list[np.ndarray],
    obj_mesh,  # noqa: ANN001 - trimesh.Trimesh
    T_base_object: np.ndarray,
    candidates: Candidates,
) -> ViewerReading:
    """One viewer's reading of the hands' paths.

    Args:
        viewer: the viewer.
        paths: the drawn paths (per hand, or its drawn pieces), each (T, 3) positions over
            the stroke, base frame [m].
        obj_mesh: the traced object's mesh (object frame) [m].
        T_base_object: (4, 4) its pose.
        candidates: the shapes it may read as.

    """
    rings = viewer_contour(viewer, obj_mesh, T_base_object)
    drawn = [viewer.project(p) for p in paths]
    score = boundary_f(drawn, rings)
    drawn_len = sum(ring_length(d[np.isfinite(d).all(axis=1)], closed=False) for d in drawn)
    ratio = drawn_len / max(sum(ring_length(r) for r in rings), 1e-12)
    trace = cloud(drawn)
    distances, alike = {}, set()
    seen = {
        c.name: _seen(c, viewer.R_base_cam.T @ (T_base_object[:3, :3] if c.turned else I3))
        for c in candidates.shapes
    }
    own = _normalized(seen[candidates.true][0]) if candidates.true in seen else []
    for c in candidates.shapes:
        unit, clouds = seen[c.name]
        distances[c.name] = greedy_distance(trace, clouds) if unit else np.inf
        if c.name == candidates.true or not unit or not own:
            continue
        shape = [np.vstack([r, r[:1]]) for r in _normalized(unit)]
        if boundary_f(shape, own).f >= ALIKE:
            alike.add(c.name)
    prims = tuple(c.name for c in candidates.shapes if c.primitive or c.name == candidates.true)
    return ViewerReading(rings, score, float(ratio), distances, prims, frozenset(alike))


def _combined(audience: Audience, per: list[ViewerReading], true: str, names) -> Identification:  # noqa: ANN001
    idents = [identify({k: r.distances[k] for k in names}, true, r.alike) for r in per]
    if audience.combine == "worst":
        return min(idents, key=lambda i: i.margin)
    w = audience.weights
    mean = {k: float(sum(wi * r.distances[k] for wi, r in zip(w, per, strict=True))) for k in names}
    return identify(mean, true, frozenset.intersection(*(r.alike for r in per)))


def reading_metrics(
    audience: Audience,
    hands: np.ndarray,
    obj_mesh,  # noqa: ANN001 - trimesh.Trimesh
    T_base_object: np.ndarray,
    candidates: Candidates,
    drawn: np.ndarray | None = None,
) -> dict[str, float | int | str]:
    """The boundary and identification figures, combined and per viewer.

    Args:
        audience: the viewers.
        hands: (T, n, 3) the hands' positions over the stroke, base frame [m].
        obj_mesh: the traced object's mesh (object frame) [m].
        T_base_object: (4, 4) its pose.
        candidates: the shapes it may read as.
        drawn: (T, n) whether each hand draws at each sample
            (:func:`optgesture.legibility.drawn.drawn_mask`): only the drawn pieces of the
            paths are read (a hand holding still while the other draws is not); None reads
            every sample.

    Returns:
        ``boundary_precision``, ``boundary_recall``, ``boundary_f`` [-],
        ``stroke_length_ratio`` [-], ``identified_as``, ``true_rank`` (1: the object reads
        first), ``identification_margin`` [-] (positive iff it reads first), each also as
        ``<key>_viewer_<i>``; and, combined only, ``true_rank_primitives`` (the object's rank
        among the primitives) and ``alike_shapes`` (the candidates every viewer sees with the
        object's contour, space-separated).

    """
    if drawn is None:
        paths = [hands[:, e] for e in range(hands.shape[1])]
    else:
        paths = [p for e in range(hands.shape[1]) for p in drawn_pieces(hands[:, e], drawn[:, e])]
    per = [viewer_reading(v, paths, obj_mesh, T_base_object, candidates) for v in audience.viewers]
    out: dict[str, float | int | str] = {}
    figures = {
        "boundary_precision": ([r.boundary.precision for r in per], "min"),
        "boundary_recall": ([r.boundary.recall for r in per], "min"),
        "boundary_f": ([r.boundary.f for r in per], "min"),
        "stroke_length_ratio": ([r.length_ratio for r in per], "max"),
    }
    for key, (values, worst) in figures.items():
        out[key] = audience.reduce(np.array(values), worst=worst)
    true = candidates.true
    names = [c.name for c in candidates.shapes]
    ident = _combined(audience, per, true, names)
    out.update(
        identified_as=ident.identified_as,
        true_rank=ident.true_rank,
        identification_margin=ident.margin,
        true_rank_primitives=_combined(audience, per, true, per[0].primitives).true_rank,
        alike_shapes=" ".join(sorted(frozenset.intersection(*(r.alike for r in per)))),
    )
    out.update(_per_viewer(per, {k: v for k, (v, _) in figures.items()}, true))
    return out


def _per_viewer(
    per: list[ViewerReading], figures: dict[str, list[float]], true: str
) -> dict[str, float | int | str]:
    """Each viewer's figures and identification, as ``<key>_viewer_<i>``."""
    out: dict[str, float | int | str] = {}
    for i, r in enumerate(per):
        for key, values in figures.items():
            out[f"{key}_viewer_{i}"] = float(values[i])
        one = identify(r.distances, true, r.alike)
        out[f"identified_as_viewer_{i}"] = one.identified_as
        out[f"true_rank_viewer_{i}"] = one.true_rank
        out[f"identification_margin_viewer_{i}"] = one.margin
    return out
