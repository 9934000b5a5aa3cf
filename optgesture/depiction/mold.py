"""``mold``: the palms sweep over the surface along curves that show its 3D form.

First the silhouette's rim (as :func:`~optgesture.depiction.trace.trace` draws it, the palms
facing into it), then the front half of the horizontal cross-section through the object's
centre (a ball's equator), the palms on the surface: each hand from its side of the object
round the front towards the middle, stopping where the hands would come closer than their
separation. The cross-section is what shows depth: it comes towards the viewer and back.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .assign import _assign_two, _closest, _trim_mirror, split_knots
from .contours import contours
from .enclose import axes
from .strokes import Canvas, DepictionError, Strokes, resample_stroke


def _front_section(scene: Canvas) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """The front half of the horizontal section, as two quarters from the sides inwards."""
    side, up = axes(scene)
    section = scene.mesh.section(plane_origin=np.zeros(3), plane_normal=up)
    if section is None:
        raise DepictionError("the object has no horizontal cross-section through its centre")
    loop = max(section.discrete, key=lambda p: float(np.ptp(p @ side)))
    loop = np.asarray(loop, float)
    if np.allclose(loop[0], loop[-1]):
        loop = loop[:-1]
    across, toward = loop @ side - scene.plane_offset, loop @ scene.view
    front = int(np.argmax(toward - np.abs(across)))  # the middle of the front
    quarters = []
    for sign in (1.0, -1.0):
        extreme = int(np.argmax(sign * across))
        n = len(loop)
        forward = (extreme + np.arange((front - extreme) % n + 1)) % n
        backward = (extreme - np.arange((extreme - front) % n + 1)) % n
        path = max(forward, backward, key=lambda i: float(np.mean(toward[i])))
        pts = loop[path]
        _, _, faces = scene.mesh.nearest.on_surface(pts)
        quarters.append((pts, np.asarray(scene.mesh.face_normals, float)[faces]))
    return tuple(quarters)


def mold(scene: Canvas, hands: str = "auto") -> Strokes:
    """The rim, then the front of the horizontal cross-section, palms on the surface.

    Args:
        scene: the object, viewer and hands (object frame); two hands.
        hands: how the hands share the rim (``auto``, ``rotate``, ``mirror``).

    Raises:
        DepictionError: not two hands, no cross-section, or the hands cannot keep apart.

    """
    if scene.n_hands != 2:
        raise DepictionError(f"mold needs two hands; the robot has {scene.n_hands}")
    rim = contours(scene)[0]
    a, b = _front_section(scene)
    a, b = _trim_mirror(a, b, scene.separation)
    lengths = [rim.length / 2, float(np.linalg.norm(np.diff(a[0], axis=0), axis=1).sum())]
    rim_knots, cross_knots = split_knots(scene.knots, lengths, least=3)
    way = "rotate" if hands == "auto" else hands
    tried = [way, "mirror"] if way == "rotate" else [way]
    for attempt in tried:
        try:
            rim_strokes = _assign_two([rim], dataclasses.replace(scene, knots=rim_knots), [attempt])
            break
        except DepictionError:
            if attempt == tried[-1]:
                raise
    sa, sb = resample_stroke(*a, cross_knots), resample_stroke(*b, cross_knots)
    first = int(np.argmax(scene.sides))
    cross = (sa, sb) if first == 0 else (sb, sa)
    hands_out = tuple((*rim_strokes[e], cross[e]) for e in range(2))
    gap = _closest(hands_out)  # on the strokes and on the way from the rim to the section
    if gap < scene.separation:
        raise DepictionError(f"mold: the hands come {gap * 1000:.0f} mm apart")
    why = f"the rim ({attempt}), then the front of the horizontal section"
    return Strokes(hands_out, "mold", why, scene.view.copy(), "surface")
