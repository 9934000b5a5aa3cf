"""``auto``: the technique chosen from the object and the hands, with the reason.

People depicting an object mostly trace its outline, and show the size between two flat hands
when the object is too small to draw. So ``auto`` traces whenever the hands can draw the
silhouette: one hand always traces (it cannot hold an extent); two hands trace when an
assignment (:mod:`optgesture.depiction.assign`) lets them draw at least :data:`TRACE_COVERS`
of the outer contour *together* (``rotate``, or ``mirror`` stopping short of meeting at the top
and bottom), holes then drawn as ``assign`` sees fit (a ring's opening one hand after the
other). An outer contour only ``alternate`` can close (one hand after the other) is traced that
way when the silhouette is at least :data:`TRACE_WIDER` separations wide (a flat stone seen
edge-on), and enclosed when smaller, palms facing each other: a size gesture.
"""

from __future__ import annotations

import numpy as np

from optgesture.shapes.sampling import view_basis

from .assign import assign, together
from .contours import Contour, contours
from .enclose import enclose
from .strokes import Canvas, DepictionError, Strokes
from .trace import trace

#: Trace when the hands draw at least this share of the contours' length.
TRACE_COVERS = 0.9
#: ... or when the silhouette is at least this many hand separations wide (a flat stone seen
#: edge-on, a bar): one hand after the other traces it; anything smaller is enclosed.
TRACE_WIDER = 2.0


def _shape(scene: Canvas, outer: Contour) -> tuple[str, float]:
    """The silhouette's size as seen, and its depth, in a few words; and its width [m]."""
    side, up, _ = view_basis(scene.view, scene.up)
    p = outer.points
    width, height = float(np.ptp(p @ side)), float(np.ptp(p @ up))
    depth = float(np.ptp(np.asarray(scene.mesh.vertices) @ scene.view))
    text = f"{width * 1000:.0f} x {height * 1000:.0f} mm seen, {depth * 1000:.0f} mm deep"
    return text, width


def together_share(scene: Canvas, hands: str = "auto", outer: Contour | None = None) -> float:
    """The share of the outer contour the hands draw at the same time (0..1; 0: they cannot).

    ``alternate`` (one hand after the other) closes any contour, so it is what the hands draw
    *together* (``rotate`` or ``mirror``) that says whether the object is wide enough to trace.
    ``outer``: the scene's outer contour, when the caller has it already.
    """
    outer = contours(scene)[0] if outer is None else outer
    best = 0.0
    for way in ("rotate", "mirror") if hands == "auto" else (hands,):
        try:
            strokes, _ = assign([outer], scene, way)
        except DepictionError:
            continue
        best = max(best, together(strokes) / max(outer.length, 1e-300))
    return min(1.0, best)


def decide(scene: Canvas, hands: str = "auto") -> tuple[Strokes, str]:
    """The chosen technique's strokes and why, in a few words.

    Raises:
        DepictionError: a degenerate silhouette, or neither technique can depict it.

    """
    seen = contours(scene)  # once: a torus's silhouette takes 40 ms
    shape, width = _shape(scene, seen[0])
    if scene.n_hands == 1:
        return trace(scene, hands, seen=seen), f"{shape}; one hand: it traces the outline"
    if hands == "alternate":
        why = f"{shape}; depiction.hands alternate: the hands trace it"
        return trace(scene, hands, seen=seen), why
    share = together_share(scene, hands, seen[0])
    if share >= TRACE_COVERS:
        why = f"{shape}; the hands trace {share:.0%} of its outline together"
        return trace(scene, hands, seen=seen), why
    short = f"the hands can trace only {share:.0%} of its outline together"
    if width >= TRACE_WIDER * scene.separation:
        return trace(scene, hands, seen=seen), (
            f"{shape}; {short}, but it is {width / scene.separation:.1f} x their separation "
            "wide: they trace it one after the other"
        )
    strokes = enclose(scene, hands, seen=seen)
    return strokes, (
        f"{shape}; {short} (less than {TRACE_COVERS:.0%}, {scene.separation * 1000:.0f} mm "
        f"apart at least) and it is narrower than {TRACE_WIDER:g} x that: they show its size"
    )


def choose(scene: Canvas, hands: str = "auto") -> tuple[str, str]:
    """The technique for this scene (``trace`` or ``enclose``) and why, in a few words."""
    strokes, why = decide(scene, hands)
    return strokes.technique, why


def auto(scene: Canvas, hands: str = "auto") -> Strokes:
    """The strokes of the chosen technique; their ``reason`` says which and why."""
    strokes, why = decide(scene, hands)
    return Strokes(
        strokes.hands,
        strokes.technique,
        f"auto: {why}; {strokes.reason}",
        strokes.view,
        strokes.mode,
    )
