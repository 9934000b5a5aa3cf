"""``auto``: the technique chosen from the object and the hands, with the reason.

People depicting an object mostly trace its outline, and show the size between two flat hands
when the object is too small to draw. So ``auto`` traces whenever the hands can draw the
silhouette: one hand always traces (it cannot hold an extent); two hands trace when an
assignment (:mod:`optgesture.depiction.assign`) keeps them apart while they draw at least
:data:`TRACE_COVERS` of the contours' length (a mirror pair that stops short of meeting at the
top and bottom of a small object leaves the outline open). Otherwise both hands enclose the
object, palms facing each other: a size gesture.
"""

from __future__ import annotations

import numpy as np

from .contours import contours
from .enclose import axes, enclose
from .strokes import DepictionError, Scene, Strokes
from .trace import trace

#: Trace when the hands draw at least this share of the contours' length.
TRACE_COVERS = 0.9


def _shape(scene: Scene) -> str:
    """The silhouette's size as seen, and its depth, in a few words."""
    side, up = axes(scene)
    p = contours(scene)[0].points
    width, height = float(np.ptp(p @ side)), float(np.ptp(p @ up))
    depth = float(np.ptp(np.asarray(scene.mesh.vertices) @ scene.view))
    return f"{width * 1000:.0f} x {height * 1000:.0f} mm seen, {depth * 1000:.0f} mm deep"


def covered(strokes: Strokes, scene: Scene) -> float:
    """The share of the silhouette's contours' length that the strokes draw (0..1)."""
    total = sum(c.length for c in contours(scene))
    return min(1.0, sum(strokes.lengths()) / max(total, 1e-300))


def decide(scene: Scene, hands: str = "auto") -> tuple[Strokes, str]:
    """The chosen technique's strokes and why, in a few words.

    Raises:
        DepictionError: a degenerate silhouette, or neither technique can depict it.

    """
    shape = _shape(scene)
    if scene.n_hands == 1:
        return trace(scene, hands), f"{shape}; one hand: it traces the outline"
    try:
        drawn = trace(scene, hands)
    except DepictionError as exc:
        share, why = 0.0, str(exc)
    else:
        share = covered(drawn, scene)
        if share >= TRACE_COVERS:
            return drawn, f"{shape}; the hands trace {share:.0%} of its outline"
        why = f"the hands could trace only {share:.0%} of its outline"
    strokes = enclose(scene, hands)
    return strokes, (
        f"{shape}; {why} (less than {TRACE_COVERS:.0%}, hands {scene.separation * 1000:.0f} mm "
        "apart at least): they show its size"
    )


def choose(scene: Scene, hands: str = "auto") -> tuple[str, str]:
    """The technique for this scene (``trace`` or ``enclose``) and why, in a few words."""
    strokes, why = decide(scene, hands)
    return strokes.technique, why


def auto(scene: Scene, hands: str = "auto") -> Strokes:
    """The strokes of the chosen technique; their ``reason`` says which and why."""
    strokes, why = decide(scene, hands)
    return Strokes(
        strokes.hands,
        strokes.technique,
        f"auto: {why}; {strokes.reason}",
        strokes.view,
        strokes.mode,
    )
