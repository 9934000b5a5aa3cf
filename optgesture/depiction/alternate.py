"""``alternate``: one hand after the other, the idle hand holding still beside the object.

For a contour too narrow for both hands at once (NAO's 76 mm box with a 70 mm separation:
counter-rotating hands come within its 51 mm height, mirror hands stop short of its top
and bottom edges), each hand draws the half of the contour on its own side while the other
holds still out of the way, then they swap: two strokes, the contour closed where the halves
meet. A hole too small for both arms (a torus's opening) is drawn whole by the first hand
while the other holds outside the object: one stroke, no swap inside the opening (the
PR2's forearm met the other gripper there).

The idle hand holds outside the object's outline (by :data:`CLEAR` at least), on its own side
of the object's middle, the separation away from every point the other hand draws meanwhile
and from the other hand on the way there, as near the object's middle as that allows
(:func:`hold_point`). Its knots are targets like any (the hand must be there), marked as not
drawing (:attr:`Stroke.drawing`).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .contours import Contour
from .strokes import Canvas, DepictionError, Stroke, resample_stroke

#: How far the idle hand holds outside the object's outline, at least [m].
CLEAR = 0.02
#: Steps outwards from the outline between the candidate holds [m].
STEP = 0.0025
#: Candidate holds per ring round the outline.
RING = 180


def in_plane(scene: Canvas) -> tuple[np.ndarray, np.ndarray]:
    """Unit lateral and up directions in the silhouette plane (lateral towards the first hand)."""
    view = scene.view / np.linalg.norm(scene.view)
    up = scene.up - (scene.up @ view) * view
    up /= np.linalg.norm(up)
    side = np.cross(up, view)  # perpendicular to both, in the plane
    return (side if side @ scene.lateral >= 0 else -side), up


def hold_point(
    outline: Contour,
    drawn: np.ndarray,
    scene: Canvas,
    sign: float,
    slack: float,
    way_in: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Where a hand holds while the other draws ``drawn``, and the normal its palm faces into.

    The candidates are the object's outline pushed out along its normals by :data:`CLEAR`
    and more (in steps of :data:`STEP`), on the hand's side of the object's middle by half
    the separation at least. Of those the separation (and ``slack``) away from every drawn
    point, the hold is the one nearest the middle, a point off the middle height counted as
    half again as far (beside the object rather than over it, unless that is much nearer).

    Args:
        outline: the object's outer contour (the hold is outside it).
        drawn: (P, 3) the points the other hand passes through meanwhile [m].
        scene: the plane, the hands' sides and the separation.
        sign: +1 for a hand on the lateral side, -1 for the other.
        slack: kept beyond the separation [m].
        way_in: where the idle hand and the drawing hand come from, and where the drawing
            hand starts: the idle hand goes to its hold meanwhile (in a straight line, as
            the drawing hand does), keeping the separation too; None at the first stroke.

    Returns:
        The hold point (3,) [m] and its outward normal (3,).

    Raises:
        DepictionError: no candidate keeps the separation.

    """
    side, up = in_plane(scene)
    x, y = outline.points @ side, outline.points @ up
    middle = 0.5 * (x.max() + x.min()) * side + 0.5 * (y.max() + y.min()) * up
    step = max(1, len(outline.points) // RING)
    ring, normals = outline.points[::step], outline.normals[::step]
    keep = scene.separation + slack
    far = CLEAR + STEP * np.arange(int(np.ceil(4 * keep / STEP)) + 1)
    q = (ring[None] + far[:, None, None] * normals[None]).reshape(-1, 3)
    off = q - middle
    gap, _ = cKDTree(drawn).query(q)
    ok = (sign * (off @ side) >= 0.5 * scene.separation) & (gap >= keep)
    if way_in is not None:  # |u + t (v - u)| over t in [0, 1], u and v the offsets at each end
        idle, drawer, start = way_in
        u, v = idle - drawer, q - start
        w = v - u
        t = np.clip(-(w @ u) / np.maximum(np.einsum("ij,ij->i", w, w), 1e-300), 0.0, 1.0)
        ok &= np.linalg.norm(u + t[:, None] * w, axis=1) >= keep
    if not ok.any():
        raise DepictionError(
            f"alternate: no place beside the object keeps the hands "
            f"{scene.separation * 1000:.0f} mm apart"
        )
    score = np.linalg.norm(off, axis=1) + 0.5 * np.abs(off @ up)
    best = int(np.flatnonzero(ok)[np.argmin(score[ok])])
    return q[best], normals[best % len(ring)]


def pieces(
    contour: Contour,
    halves: list[tuple[np.ndarray, np.ndarray]],
    scene: Canvas,
    ends: list[np.ndarray] | None,
) -> list[tuple[np.ndarray, np.ndarray, int]]:
    """What each hand draws of a contour, in order: polyline, normals and the hand (index).

    An outer contour: the first hand's half, then the other's, starting where the first
    did. A hole: the first hand draws it whole, round from the point nearest where it is
    (from its top at the start), so that the other arm stays out of the opening.
    """
    first = int(np.argmax(scene.sides))
    if contour.hole:
        p, n = contour.points, contour.normals
        _, up = in_plane(scene)
        at = (
            int(np.argmax(p @ up))
            if ends is None
            else int(np.argmin(np.linalg.norm(p - ends[first], axis=1)))
        )
        index = (at + np.arange(len(p) + 1)) % len(p)
        return [(p[index], n[index], first)]
    (pa, na), (pb, nb) = halves
    if ends is not None and np.linalg.norm(ends[first] - pa[-1]) < np.linalg.norm(
        ends[first] - pa[0]
    ):
        pa, na = pa[::-1], na[::-1]  # start the first half where the first hand is
    if np.linalg.norm(pb[-1] - pa[0]) < np.linalg.norm(pb[0] - pa[0]):
        pb, nb = pb[::-1], nb[::-1]  # the second half starts where the first one did
    return [(pa, na, first), (pb, nb, 1 - first)]


def alternate(
    outline: Contour,
    parts: list[tuple[np.ndarray, np.ndarray, int]],
    scene: Canvas,
    knots: list[int],
    ends: list[np.ndarray] | None,
    slack: float,
) -> list[list[Stroke]]:
    """The two hands' strokes of one contour's parts, each drawn while the other hand holds.

    Args:
        outline: the object's outer contour (the holds are outside it).
        parts: what each hand draws, in order (:func:`pieces`).
        scene: the hands and the separation.
        knots: knots of each part's stroke.
        ends: where each hand (hand order) ended the previous stroke, or None.
        slack: kept beyond the separation [m].

    Returns:
        Per hand (hand order), one stroke per part: drawn or held.

    Raises:
        DepictionError: for a robot without a hand on each side of its sagittal plane, or no
            hold keeps the separation.

    """
    signs = np.sign(scene.sides)
    if signs[0] * signs[1] >= 0:
        raise DepictionError("alternate: the hands are not on either side of the sagittal plane")
    hands: list[list[Stroke]] = [[], []]
    for (pts, nrm, drawer), k in zip(parts, knots, strict=True):
        stroke = resample_stroke(pts, nrm, k)
        idle = 1 - drawer
        seen = np.vstack([pts, stroke.points])  # the part, and the chords between its knots
        if hands[0]:
            way_in = (hands[idle][-1].points[-1], hands[drawer][-1].points[-1], stroke.points[0])
        elif ends is not None:
            way_in = (ends[idle], ends[drawer], stroke.points[0])
        else:
            way_in = None
        hold, normal = hold_point(outline, seen, scene, float(signs[idle]), slack, way_in)
        hands[drawer].append(stroke)
        hands[idle].append(Stroke(np.tile(hold, (k, 1)), np.tile(normal, (k, 1)), drawing=False))
    return hands
