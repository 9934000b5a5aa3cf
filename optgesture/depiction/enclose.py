"""``enclose``: both hands hold the object's extent, palms facing each other (a size gesture).

Each hand slides a short way down the silhouette's side at its widest point (a fifth of the
silhouette's height above and below it), palms turned to each other, so the hands show how
wide the object is and follow its side. When the object is narrower than the hands may come
together, both strokes move out to the separation: the hands show the least size they can.
"""

from __future__ import annotations

import numpy as np

from .contours import Contour, contours
from .strokes import Canvas, DepictionError, Stroke, Strokes, resample_stroke

#: Half the height of each hand's stroke along the side, as a share of the silhouette height.
REACH = 0.2
#: Points this close to the widest (a share of the width) belong to the widest part.
WIDEST = 0.01
#: Heights at which a hand's stroke takes the silhouette's outermost point.
ROWS = 40


def axes(scene: Canvas) -> tuple[np.ndarray, np.ndarray]:
    """The silhouette plane's lateral axis (towards the first hand's side) and its up axis."""
    side = scene.lateral - (scene.lateral @ scene.view) * scene.view
    if np.linalg.norm(side) < 1e-6:
        raise DepictionError(
            "the viewer looks along the line between the hands (from the robot's side): "
            "held apart, the hands show no extent; use trace or another view direction"
        )
    side /= np.linalg.norm(side)
    up = np.cross(scene.view, side)
    return side, up if up @ scene.up >= 0 else -up


def enclose(scene: Canvas, hands: str = "auto", *, seen: list[Contour] | None = None) -> Strokes:
    """Both hands at the sides of the silhouette's widest point, palms facing each other.

    Args:
        scene: the object, viewer and hands (object frame); two hands.
        hands: ignored (the hands are placed, not assigned).
        seen: the scene's contours (:func:`contours`), when the caller has them already.

    Raises:
        DepictionError: not two hands, a degenerate silhouette, or an object wider than the
            hands can be apart (``scene.span``).

    """
    del hands
    if scene.n_hands != 2:
        raise DepictionError(f"enclose needs two hands; the robot has {scene.n_hands}")
    outer = (contours(scene) if seen is None else seen)[0]
    side, up = axes(scene)
    p = outer.points
    across, height = p @ side, p @ up
    reach = REACH * float(np.ptp(height))
    strokes = []
    for sign in (1.0, -1.0):
        out = sign * across
        widest = out >= out.max() - WIDEST * float(np.ptp(across))  # a box: its whole side
        middle = 0.5 * (height[widest].max() + height[widest].min())
        pts = _side(p, out, height, middle - reach, middle + reach)
        nrm = np.tile(sign * side, (len(pts), 1))  # outward: the palm faces the other hand
        strokes.append(resample_stroke(pts, nrm, scene.knots))
    gap = float(np.min((strokes[0].points - strokes[1].points) @ side))
    width = float(np.max((strokes[0].points - strokes[1].points) @ side))
    if width > scene.span:
        raise DepictionError(
            f"enclose: the object is {width * 1000:.0f} mm wide, wider than the hands can be "
            f"apart (at most {scene.span * 1000:.0f} mm, the shoulders' distance plus both "
            "arms' reach); use trace or a smaller object.size"
        )
    if gap < scene.separation:  # narrower than the hands may come: both move out
        shift = 0.5 * (scene.separation - gap) * (1.0 + 1e-6)
        strokes = [
            Stroke(s.points + sign * shift * side, s.normals)
            for s, sign in zip(strokes, (1.0, -1.0), strict=True)
        ]
        why = f"{gap * 1000:.0f} mm wide, held {scene.separation * 1000:.0f} mm apart"
    else:
        why = f"held {gap * 1000:.0f} mm apart, the object's width"
    first = int(np.argmax(scene.sides))
    ordered = (strokes[0], strokes[1]) if first == 0 else (strokes[1], strokes[0])
    return Strokes(tuple((s,) for s in ordered), "enclose", why, scene.view.copy(), "outline")


def _side(
    points: np.ndarray, out: np.ndarray, height: np.ndarray, low: float, high: float
) -> np.ndarray:
    """The silhouette's side: its outermost points between two heights, top to bottom.

    At each of :data:`ROWS` heights between ``low`` and ``high``, the contour point with the
    largest ``out`` (the side, not a box's top edge).
    """
    edges = np.linspace(high, low, ROWS + 1)
    rows = []
    for top, bottom in zip(edges[:-1], edges[1:], strict=True):
        inside = np.flatnonzero((height <= top) & (height >= bottom))
        if len(inside):
            rows.append(int(inside[np.argmax(out[inside])]))
    rows = list(dict.fromkeys(rows))  # a point met twice (a short contour) once
    if len(rows) < 2:
        raise DepictionError("enclose: the silhouette has no side to hold (zero height)")
    return points[rows]
