"""Viewer-projected shape fidelity: how closely the traced path draws the shape, as seen.

Both the hands' traced path (every hand, over the stroke) and a dense sampling of the shape
(its surface, or its outline) are projected into each viewer's image plane. The fidelity is
the symmetric Chamfer distance between the two point sets (the mean of both directions' mean
nearest distances) divided by the projected shape's size (its largest extent in the image):
0 is a perfect drawing, and 0.1 means the drawing strays by a tenth of the shape on average.
Lower is better.
"""

from __future__ import annotations

import numpy as np
import trimesh
from scipy.spatial import cKDTree

from optgesture.legibility.viewers import Audience, Viewer
from optgesture.shapes import sample

DENSE = 1500  # shape samples in surface mode
DENSE_OUTLINE = 400  # shape samples in outline mode
MAX_PATH = 2000  # path samples per hand (evenly thinned)


def shape_points(
    mesh: trimesh.Trimesh, T_base_object: np.ndarray, mode: str, direction: np.ndarray
) -> np.ndarray:
    """(N, 3) dense samples of the traced shape in the base frame [m].

    Args:
        mesh: the object mesh (object frame).
        T_base_object: (4, 4) its pose.
        mode: ``surface`` or ``outline``.
        direction: outline mode: unit vector from the object towards the viewer(s), base
            frame.

    """
    R, t = T_base_object[:3, :3], T_base_object[:3, 3]
    if mode == "outline":
        pts = sample(mesh, "outline", DENSE_OUTLINE, 0, view_direction=R.T @ direction).points
    else:
        pts = trimesh.sample.sample_surface(mesh, DENSE, seed=0)[0]
    return pts @ R.T + t


def keyframe_path(positions: np.ndarray, per_segment: int = 20) -> np.ndarray:
    """(N, 3) dense points along each hand's polyline through its goals (a use gesture)."""
    P = np.asarray(positions, float)  # (M, n, 3)
    t = np.linspace(0.0, 1.0, per_segment, endpoint=False)[:, None]
    out = [P[-1]]
    for a, b in zip(P[:-1], P[1:], strict=True):
        out += [a + s * (b - a) for s in t]
    return np.concatenate(out).reshape(-1, 3)


def fidelity(viewer: Viewer, path: np.ndarray, shape: np.ndarray) -> float:
    """Symmetric Chamfer distance in the viewer's image plane over the shape's size [-].

    Args:
        viewer: the viewer.
        path: (P, 3) traced points, base frame [m].
        shape: (S, 3) shape samples, base frame [m].

    """
    a, b = viewer.project(path), viewer.project(shape)
    a, b = a[np.isfinite(a).all(axis=1)], b[np.isfinite(b).all(axis=1)]
    if len(a) == 0 or len(b) == 0:
        return float("inf")
    size = float(np.max(np.ptp(b, axis=0)))
    d_ab = cKDTree(b).query(a)[0].mean()
    d_ba = cKDTree(a).query(b)[0].mean()
    return float(0.5 * (d_ab + d_ba) / max(size, 1e-12))


def thin_rows(n: int, most: int = MAX_PATH) -> np.ndarray:
    """The indices of the rows :func:`thin` keeps of ``n`` rows."""
    if n <= most:
        return np.arange(n)
    return np.linspace(0, n - 1, most).round().astype(int)


def thin(points: np.ndarray, most: int = MAX_PATH) -> np.ndarray:
    """At most ``most`` evenly spaced rows of ``points``."""
    if len(points) <= most:
        return points
    return points[thin_rows(len(points), most)]


def audience_fidelity(
    audience: Audience, hands: np.ndarray, shape: np.ndarray
) -> tuple[float, list[float]]:
    """Fidelity for every viewer, and combined (weighted mean or the worst viewer).

    Args:
        audience: the viewers.
        hands: (T, n, 3) the hands' positions over the stroke, base frame [m].
        shape: (S, 3) shape samples, base frame [m].

    """
    path = np.concatenate([thin(hands[:, e]) for e in range(hands.shape[1])])
    per = [fidelity(v, path, shape) for v in audience.viewers]
    return audience.reduce(np.array(per), worst="max"), per
