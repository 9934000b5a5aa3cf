"""``trace``: the silhouette as the audience sees it, drawn as continuous strokes.

The outer contour and the holes that carry the object's identity (a torus's opening), each
split between the hands by :mod:`optgesture.depiction.assign`. The strokes lie in the
silhouette plane through the object's centre, so the hands never move in depth while they
draw; the palms face into the contour.
"""

from __future__ import annotations

from .assign import assign
from .contours import Contour, contours
from .strokes import Canvas, Strokes


def trace(scene: Canvas, hands: str = "auto", *, seen: list[Contour] | None = None) -> Strokes:
    """The silhouette's contours, traced by the hands.

    Args:
        scene: the object, viewer and hands (object frame).
        hands: how two hands share a contour: ``auto``, ``rotate``, ``mirror`` or
            ``alternate``.
        seen: the scene's contours (:func:`contours`), when the caller has them already.

    Returns:
        The strokes: per hand, one stroke per contour (outer first, then the holes), two
        for a contour drawn one hand after the other (``alternate``).

    Raises:
        DepictionError: a degenerate silhouette, or no assignment keeps the hands apart.

    """
    items = contours(scene) if seen is None else seen
    strokes, way = assign(items, scene, hands)
    holes = sum(c.hole for c in items)
    what = "the outline" + (f" and {holes} hole{'s' * (holes > 1)}" if holes else "")
    return Strokes(strokes, "trace", f"{what}; {way}", scene.view.copy(), "outline")
