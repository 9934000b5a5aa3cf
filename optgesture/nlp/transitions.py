"""Where the preparation and the retraction should run: short, and off the object's silhouette.

The preparation takes each hand from its rest position to the stroke's first target, the
retraction from the last target back to rest. Left to joint-space smoothness alone, the hand
swings along whatever arc the joints' straight line makes, often across the object as the
viewer sees it (pepper_ball's retraction cut in from below through 42% of its length). The
guide is the shortest way in task space from one end to the other that keeps off the
object's silhouette as the viewer sees it (grown by a margin, in the image plane; its convex
hull): the straight line where that is clear, else the tangent to the outline and round it,
the shorter way, reaching the stroke's end from outside. Its depth along the line of sight
is interpolated between the two ends.

The optimizer pulls each free phase knot, and the hand half-way between consecutive phase
knots, to the guide point at the same fraction of the guide's length
(``optimization.weights.phase_path``; :mod:`optgesture.nlp.problem`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
import trimesh

from optgesture.errors import MeshError
from optgesture.shapes.sampling import silhouette, view_basis

MARGIN = 0.1  # the silhouette is grown by this share of its largest extent
RING_SAMPLES = 128  # points along a walk round the outline
# How the phase knots close in on the stroke's end (1: evenly along the guide). Traced, the
# longer phase's length over the straight line and share over the object: 1 left the leg
# into the stroke a third of the way, across a small ball's top (pr2_small_ball 1.04x, 14%;
# pr2_ball 1.07x, 1%; pepper_ball 1.03x, 10%); 2 kept off (0%) but the spline through knots
# so uneven swung wide (pr2_ball 1.21x); 1.2: 1.07x 10%, 1.11x 0%, 1.04x 5%; 1.4: 1.10x 2%,
# 1.14x 0%, 1.05x 2%.
CLOSING = 1.4


@dataclass(frozen=True)
class PhaseGuide:
    """The guide points of both phases.

    Attributes:
        points: (2, 2P, n, 3) base frame [m]: phase (preparation, retraction), point in
            order along the phase, hand. The preparation's: the hand half-way from rest to
            knot 1, knot 1, half-way to knot 2, ..., knot P; the retraction's: knot 1, half-way
            to knot 2, ..., knot P, half-way to rest. The chord that joins a stroke knot has no
            point: pulling it would move the stroke's knot (its orientation is softer than
            the guide), and the hands stop there anyway.
        weight: the cost's weight [1/m^2] (a mean over the points).

    """

    points: np.ndarray
    weight: float

    @property
    def phase_knots(self) -> int:
        """The free knots P per phase the guide is for."""
        return int(self.points.shape[1] // 2)


def guide_line(
    a: np.ndarray,
    b: np.ndarray,
    shape: shapely.Polygon | None,
    basis: np.ndarray,
    centre: np.ndarray,
    fractions: np.ndarray,
    margin: float = 0.0,
) -> np.ndarray:
    """Points along the guide from ``a`` to ``b`` at ``fractions`` of its length.

    Args:
        a: (3,) the start (base frame) [m].
        b: (3,) the end [m].
        shape: the grown silhouette in (right, up) coordinates about ``centre`` [m], or None
            (the straight line).
        basis: (3, 3) rows right, up, view.
        centre: (3,) the base-frame point at the image plane's origin [m].
        fractions: (F,) in [0, 1].
        margin: how much ``shape`` was grown [m]: an end inside ``shape`` is reached round
            it only within twice that of its outline (a traced contour's end); a target on
            the object's front, well inside its silhouette, is reached straight.

    Returns:
        (F, 3) points [m].

    """
    xy_a, xy_b = (np.vstack([a, b]) - centre) @ basis[:2].T
    depth = (np.vstack([a, b]) - centre) @ basis[2]
    poly = np.vstack([xy_a, xy_b])
    end = shapely.Point(xy_b)
    if shape is not None and shapely.LineString(poly).intersects(shape):
        inside = shape.contains(end)
        if not inside or shape.exterior.distance(end) <= 2 * margin:
            # the shortest way round the (convex hull of the) silhouette: along the hull of
            # it and the ends, the shorter way, to the end (or the outline's point nearest it)
            ends = [tuple(xy_a)] + ([] if inside else [tuple(xy_b)])
            hull = shapely.MultiPoint([*shape.exterior.coords, *ends]).convex_hull
            ring = getattr(hull, "exterior", None)
            if ring is not None and ring.distance(shapely.Point(xy_a)) < 1e-9:
                d0 = ring.project(shapely.Point(xy_a))
                d1 = ring.project(end)
                forward = (d1 - d0) % ring.length
                step = forward if forward <= ring.length / 2 else forward - ring.length
                walk = [
                    ring.interpolate((d0 + t * step) % ring.length).coords[0]
                    for t in np.linspace(0.0, 1.0, RING_SAMPLES)
                ]
                poly = np.vstack([np.asarray(walk), xy_b])
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s = s / s[-1] if s[-1] > 0 else np.linspace(0.0, 1.0, len(s))
    f = np.asarray(fractions, float)
    xy = np.column_stack([np.interp(f, s, poly[:, 0]), np.interp(f, s, poly[:, 1])])
    d = depth[0] + f * (depth[1] - depth[0])
    return np.asarray(centre + xy @ basis[:2] + d[:, None] * basis[2])


def grown_silhouette(
    mesh: trimesh.Trimesh, T_base_object: np.ndarray, basis: np.ndarray
) -> tuple[shapely.Polygon | None, float]:
    """The object's silhouette about its centre, grown by :data:`MARGIN` of its extent.

    Args:
        mesh: the object mesh (object frame) [m].
        T_base_object: (4, 4) the object's pose in the base frame.
        basis: (3, 3) rows right, up, view (base frame).

    Returns:
        The polygon in (right, up) coordinates [m], or None (a degenerate silhouette), and
        the margin it was grown by [m].

    """
    placed = mesh.copy()
    T = np.asarray(T_base_object, float).copy()
    T[:3, 3] = 0.0  # about the object's centre
    placed.apply_transform(T)
    try:
        shape = silhouette(placed, basis)
    except MeshError:
        return None, 0.0
    minx, miny, maxx, maxy = shape.bounds
    margin = MARGIN * max(maxx - minx, maxy - miny)
    return shape.buffer(margin), margin


def guide_fractions(phase_knots: int) -> np.ndarray:
    """Where along the guide, from rest, its 2P points lie (chord, knot 1, ..., knot P).

    The knots close in on the stroke's end (knot j at ``1 - (1 - j / (P + 1))^CLOSING``), each
    chord point half-way between its knots: the leg into the stroke, which the guide does not
    pull (:class:`PhaseGuide`), is the shortest, so it cannot cut far across a small object.
    """
    P = int(phase_knots)
    u = 1.0 - (1.0 - np.arange(P + 2) / (P + 1)) ** CLOSING
    out = np.empty(2 * P)
    out[0::2] = 0.5 * (u[:-2] + u[1:-1])
    out[1::2] = u[1:-1]
    return out


def phase_guide(
    rest_hands: np.ndarray,
    positions: np.ndarray,
    mesh: trimesh.Trimesh | None,
    T_base_object: np.ndarray,
    view: np.ndarray,
    phase_knots: int,
    weight: float,
) -> PhaseGuide:
    """The guide of both phases for every hand.

    Args:
        rest_hands: (n, 3) the hands at the rest posture (base frame) [m].
        positions: (M, n, 3) the goal positions, in the order reached [m].
        mesh: the object mesh (object frame), or None (straight lines).
        T_base_object: (4, 4) the object's pose in the base frame.
        view: (3,) from the object towards the viewer (base frame).
        phase_knots: free knots P per phase.
        weight: the cost's weight [1/m^2].

    """
    basis = view_basis(np.asarray(view, float))
    centre = np.asarray(T_base_object, float)[:3, 3]
    shape, margin = (None, 0.0) if mesh is None else grown_silhouette(mesh, T_base_object, basis)
    P = int(phase_knots)
    fractions = guide_fractions(P)
    n = len(rest_hands)
    out = np.empty((2, 2 * P, n, 3))
    for e in range(n):
        rest = np.asarray(rest_hands[e], float)
        out[0, :, e] = guide_line(rest, positions[0, e], shape, basis, centre, fractions, margin)
        back = guide_line(rest, positions[-1, e], shape, basis, centre, fractions, margin)
        out[1, :, e] = back[::-1]  # the retraction runs from the stroke's end to rest
    return PhaseGuide(out, float(weight))
