"""The contours a viewer sees: the silhouette's outer ring and the holes that carry identity."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optgesture.errors import MeshError
from optgesture.shapes.sampling import along_polyline, silhouette, view_basis

from .strokes import Canvas, DepictionError, corners

#: A hole smaller than this share of the outer ring's area is noise, not identity (a torus's
#: opening is 39% of its disc; a mesh's hairline gap well under 1%).
MIN_HOLE_SHARE = 0.02
#: Points per contour, evenly by arc length, before the strokes are resampled to their knots.
DENSE = 1000


@dataclass(frozen=True)
class Contour:
    """A closed contour in the silhouette plane (object frame), evenly sampled by arc length.

    Attributes:
        points: (D, 3) points, the ring not closed (the last point is not the first) [m].
        normals: (D, 3) unit normals in the plane, pointing out of the silhouette's area.
        hole: whether it is an inner contour (a hole's rim).

    """

    points: np.ndarray
    normals: np.ndarray
    hole: bool

    @property
    def length(self) -> float:
        """Length of the closed ring [m]."""
        closed = np.vstack([self.points, self.points[:1]])
        return float(np.linalg.norm(np.diff(closed, axis=0), axis=1).sum())


def contours(scene: Canvas) -> list[Contour]:
    """The silhouette's outer contour, then its holes (largest first), as the viewer sees them.

    Raises:
        DepictionError: the silhouette is degenerate (zero area) from this view.

    """
    basis = view_basis(scene.view, scene.up)
    try:
        polygon = silhouette(scene.mesh, basis, holes=True)
    except MeshError as exc:
        raise DepictionError(str(exc)) from None
    filled = max(float(np.abs(_area(np.asarray(polygon.exterior.coords)))), 1e-300)
    rings = [(np.asarray(polygon.exterior.coords, float), False)]
    holes = [np.asarray(r.coords, float) for r in polygon.interiors]
    holes = [h for h in holes if abs(_area(h)) >= MIN_HOLE_SHARE * filled]
    rings += [(h, True) for h in sorted(holes, key=lambda h: -abs(_area(h)))]
    out = []
    for ring, hole in rings:
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(ring, axis=0), axis=1))])
        total = float(cum[-1])
        turns = corners(np.vstack([ring[-2:-1], ring]))  # the ring's own corners: kept exactly
        at = np.union1d(np.arange(DENSE) * (total / DENSE), cum[turns - 1] % total)
        pts2, nrm2 = along_polyline(ring, at, closed=True)
        normals = nrm2 @ basis[:2]
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        out.append(Contour(pts2 @ basis[:2], normals, hole))
    return out


def _area(ring: np.ndarray) -> float:
    """Signed (shoelace) area of a closed 2D ring whose last vertex repeats the first [m^2]."""
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1]))
