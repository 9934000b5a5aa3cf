"""Reachable stroke assignment: closed contours split into strokes the hands do together.

Two hands split each contour where it crosses the robot's sagittal plane (its top-most and
bottom-most crossing; a contour that does not cross it, at its top and bottom), and each hand
takes the half on its own side:

- ``rotate``: both halves in the same sense around the contour (one hand goes down its side
  while the other goes up the other side), so the hands stay on opposite sides of the contour
  and together close it, with no gap (a ball: always a diameter apart).
- ``mirror``: both halves from the top to the bottom, mirror images of each other. Where they
  would meet (at the top and bottom) the hands stop at the separation, so the drawn shape is
  closed to within the separation.
- ``alternate``: one hand after the other (:mod:`optgesture.depiction.alternate`): each hand
  draws its half while the other holds still beside the object, then they swap; the contour
  closes, in twice the strokes. A hole is drawn whole by one hand while the other holds.
- ``auto``: per contour, ``alternate`` for a hole narrower than :data:`HOLE_HANDS`
  separations (both arms in a torus's opening collide), else ``rotate`` if it keeps the
  hands apart, else ``mirror`` if it leaves at most :data:`MIRROR_OPEN` of the contour
  undrawn, else ``alternate``.

One hand traces each contour whole, from its top back to its top. Every assignment is checked
at and between its knots: no two hands come closer than the separation, or it is refused.
"""

from __future__ import annotations

import numpy as np

from .alternate import alternate, in_plane, pieces
from .contours import Contour
from .strokes import Canvas, DepictionError, Stroke, cut, resample_stroke

ASSIGNMENTS = ("auto", "rotate", "mirror", "alternate")
#: ``auto`` refuses mirror strokes that leave more than this share of a contour undrawn.
MIRROR_OPEN = 0.15
#: ``auto`` draws a hole narrower than this many hand separations one hand after the other.
HOLE_HANDS = 2.0
#: Knots per stroke of the trial assignments by which ``auto`` chooses.
TRIAL_KNOTS = 64
#: Mirror strokes stop this much farther apart than the separation [m], so that knots
#: resampled along two slightly different halves (a mesh's facets) still keep it.
SLACK = 1e-3


def split_knots(total: int, lengths: list[float], least: int = 2) -> list[int]:
    """Share ``total`` knots among curves in proportion to their lengths, each >= ``least``.

    Raises:
        DepictionError: fewer than ``least`` knots per curve.

    """
    count = len(lengths)
    if total < least * count:
        raise DepictionError(
            f"{total} targets per hand cannot draw {count} strokes of {least} knots each; "
            f"raise sampling.n to at least {least * count} per hand"
        )
    spare = total - least * count
    share = np.asarray(lengths, float) / max(sum(lengths), 1e-300) * spare
    knots = np.floor(share).astype(int)
    order = np.argsort(-(share - knots), kind="stable")
    knots[order[: spare - int(knots.sum())]] += 1
    return [int(k) + least for k in knots]


def _split(contour: Contour, scene: Canvas) -> tuple[int, int]:
    """Indices of the contour's top and bottom split points (on the sagittal plane if crossed)."""
    p = contour.points
    up = scene.up - (scene.up @ scene.view) * scene.view
    height = p @ up
    side = p @ scene.lateral - scene.plane_offset
    crossing = np.flatnonzero(np.sign(side) != np.sign(np.roll(side, -1)))
    if len(crossing) >= 2:
        return int(crossing[np.argmax(height[crossing])]), int(
            crossing[np.argmin(height[crossing])]
        )
    return int(np.argmax(height)), int(np.argmin(height))


def _walk(contour: Contour, start: int, stop: int) -> tuple[np.ndarray, np.ndarray]:
    """The contour's points and normals from ``start`` forward to ``stop``, both included."""
    n = len(contour.points)
    index = (start + np.arange((stop - start) % n + 1)) % n
    return contour.points[index], contour.normals[index]


def _halves(contour: Contour, scene: Canvas) -> list[tuple[np.ndarray, np.ndarray]]:
    """The two halves, top to bottom and bottom to top; the first on the first hand's side."""
    top, bottom = _split(contour, scene)
    down, up = _walk(contour, top, bottom), _walk(contour, bottom, top)
    if np.mean(down[0] @ scene.lateral) < np.mean(up[0] @ scene.lateral):
        return [up, down]
    return [down, up]


def _trim_mirror(
    a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray], separation: float
) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """Two same-direction halves, cut where their hands would come closer than the separation."""
    dense = 400
    sa, sb = resample_stroke(*a, dense), resample_stroke(*b, dense)
    ok = np.linalg.norm(sa.points - sb.points, axis=1) >= separation + SLACK
    if not ok.any():
        raise DepictionError(
            f"the contour is narrower than the hands' separation ({separation * 1000:.0f} mm)"
        )
    first, last = int(np.argmax(ok)), dense - 1 - int(np.argmax(ok[::-1]))
    if not ok[first : last + 1].all():
        raise DepictionError(
            f"the contour narrows below the hands' separation ({separation * 1000:.0f} mm) "
            "between its ends"
        )
    start, stop = first / (dense - 1), last / (dense - 1)
    return cut(*a, start, stop), cut(*b, start, stop)


def assign(
    items: list[Contour], scene: Canvas, how: str
) -> tuple[tuple[tuple[Stroke, ...], ...], str]:
    """Each hand's strokes over the contours (in order), and the assignment used.

    Args:
        items: the contours, in drawing order (the outer contour first).
        scene: the hands and the separation.
        how: ``auto`` (chosen per contour, see the module's docstring), ``rotate``,
            ``mirror`` or ``alternate``; one hand always traces each contour whole.

    Returns:
        Per hand its strokes, and the assignment (one name, or one per contour in order).

    Raises:
        DepictionError: more than two hands, or no assignment keeps the separation.

    """
    n = scene.n_hands
    if n == 1:
        knots = split_knots(scene.knots, [c.length for c in items], least=3)
        strokes = []
        for c, k in zip(items, knots, strict=True):
            top = _split(c, scene)[0]
            pts, nrm = _walk(c, top, top - 1)
            strokes.append(resample_stroke(np.vstack([pts, pts[:1]]), np.vstack([nrm, nrm[:1]]), k))
        return (tuple(strokes),), "one hand traces each contour whole"
    if n != 2:
        raise DepictionError(f"tracing is planned for one or two hands; the robot has {n}")
    if how == "auto":
        tried = [[_auto_way(c, scene) for c in items], ["alternate"] * len(items)]
    else:
        tried = [[how] * len(items)]
    why = ""
    for ways in tried:
        try:
            hands = _assign_two(items, scene, ways)
        except DepictionError as exc:
            why = str(exc)
            continue
        return hands, ways[0] if len(set(ways)) == 1 else ", ".join(ways)
    names = ", ".join(dict.fromkeys(w for ways in tried for w in ways))
    raise DepictionError(f"no stroke assignment keeps the hands apart ({names}): {why}")


def _auto_way(contour: Contour, scene: Canvas) -> str:
    """``auto``'s choice for one contour (see the module's docstring)."""
    side, _ = in_plane(scene)
    if contour.hole and np.ptp(contour.points @ side) < HOLE_HANDS * scene.separation:
        return "alternate"
    for way in ("rotate", "mirror"):
        try:
            a, b = _pair(contour, scene, way)
        except DepictionError:
            continue
        pair = (
            (resample_stroke(*a, TRIAL_KNOTS),),
            (resample_stroke(*b, TRIAL_KNOTS),),
        )
        if _closest(pair) < scene.separation:
            continue
        drawn = sum(float(np.linalg.norm(np.diff(h[0], axis=0), axis=1).sum()) for h in (a, b))
        if way == "rotate" or drawn >= (1.0 - MIRROR_OPEN) * contour.length:
            return way
    return "alternate"


def _pair(
    contour: Contour, scene: Canvas, way: str
) -> tuple[tuple[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]:
    """The two halves (first hand's side, other), oriented (and trimmed) for rotate or mirror."""
    a, b = _halves(contour, scene)  # a: the first hand's side, top -> bottom or bottom -> top
    if way == "mirror":
        if a[0][0] @ scene.up < a[0][-1] @ scene.up:
            a = (a[0][::-1], a[1][::-1])
        b = (b[0][::-1], b[1][::-1]) if b[0][0] @ scene.up < b[0][-1] @ scene.up else b
        a, b = _trim_mirror(a, b, scene.separation)
    return a, b


def _assign_two(
    items: list[Contour], scene: Canvas, ways: list[str]
) -> tuple[tuple[Stroke, ...], tuple[Stroke, ...]]:
    """Two hands' strokes, one way per contour, checked against the separation."""
    for way in ways:
        if way not in ASSIGNMENTS[1:]:
            raise DepictionError(f"unknown assignment {way!r}; choose from {ASSIGNMENTS}")
    lengths = []  # alternate: one hand, then the other (a hole: one hand, whole)
    for c, w in zip(items, ways, strict=True):
        lengths += (
            [c.length]
            if w == "alternate" and c.hole
            else [c.length / 2] * (2 if w == "alternate" else 1)
        )
    knots = iter(split_knots(scene.knots, lengths))
    first = int(np.argmax(scene.sides))
    hands: list[list[Stroke]] = [[], []]
    for c, way in zip(items, ways, strict=True):
        ends = [h[-1].points[-1] for h in hands] if hands[0] else None
        if way == "alternate":
            parts = pieces(c, _halves(c, scene), scene, ends)
            k = [next(knots) for _ in parts]
            both = alternate(items[0], parts, scene, k, ends, SLACK)
            for h in (0, 1):
                hands[h] += both[h]
            continue
        a, b = _pair(c, scene, way)
        k = next(knots)
        sa, sb = resample_stroke(*a, k), resample_stroke(*b, k)
        if ends is not None:  # start where the last stroke ended: maybe both reversed
            ends = [ends[first], ends[1 - first]]
            keep = np.linalg.norm(ends[0] - sa.points[0]) + np.linalg.norm(ends[1] - sb.points[0])
            turn = np.linalg.norm(ends[0] - sa.points[-1]) + np.linalg.norm(ends[1] - sb.points[-1])
            if turn < keep:
                sa, sb = sa.reversed(), sb.reversed()
        hands[first].append(sa)
        hands[1 - first].append(sb)
    out = (tuple(hands[0]), tuple(hands[1]))
    closest = _closest(out)
    if closest < scene.separation:
        raise DepictionError(
            f"{', '.join(dict.fromkeys(ways))}: the hands come {closest * 1000:.0f} mm apart "
            f"(separation {scene.separation * 1000:.0f} mm)"
        )
    return out


def together(hands: tuple[tuple[Stroke, ...], ...]) -> float:
    """The length the hands draw at the same time: strokes every hand draws, summed [m].

    ``alternate`` closes any contour, one hand after the other; this is what the hands draw
    together (rotate or mirror), so that a technique chooser can tell them apart.
    """
    return sum(
        s.length for js in zip(*hands, strict=True) if all(x.drawing for x in js) for s in js
    )


def _closest(hands: tuple[tuple[Stroke, ...], ...], per_segment: int = 8) -> float:
    """Least distance between the two hands at and between their knots (linear) [m]."""
    path = [np.concatenate([s.points for s in strokes]) for strokes in hands]
    t = np.linspace(0.0, 1.0, per_segment, endpoint=False)[None, :, None]
    a, b = (
        np.vstack([(p[:-1, None] + t * np.diff(p, axis=0)[:, None]).reshape(-1, 3), p[-1:]])
        for p in path
    )
    return float(np.linalg.norm(a - b, axis=1).min())
