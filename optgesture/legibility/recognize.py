"""Which shape a drawn trace reads as: a $P point-cloud recognizer.

After Vatavu, Anthony and Wobbrock, "Gestures as point clouds: a $P recognizer for user
interface prototypes" (ICMI 2012). A trace (one or several strokes: both hands, or the two
rings of a torus) becomes a cloud of :data:`N` points spread evenly by arc length over all its
strokes, translated to its centroid and scaled to unit RMS radius; stroke order and direction
do not matter. Two clouds are compared by greedy matching: each point of one cloud in turn
takes the nearest still-unmatched point of the other, earlier matches weighing more; the
distance is the smallest weighted mean over the starting points and both directions.

Where this departs from $P, to make the ranking of close shapes stable (two listings of one
square, from different vertices, came 9% apart with $P's settings, 1.5% with these): every
point a starting point (not sqrt(n) of them), each template tried at
:data:`PHASES` shifts of its points along its contour, and the RMS radius as the scale (not
the bounding box, which a trace a little short of a hexagon's apexes shrinks by 6%).

No rotation invariance: the audience sees the object in a known orientation, so a box drawn
as a diamond should not read as an upright box. Templates are silhouettes seen from the same
viewer, so they share the trace's orientation.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

N = 32  # points per cloud, as $P
EPSILON = 1.0  # step n ** (1 - EPSILON) = 1: every point starts ($P: 0.5, sqrt(n) starts)
PHASES = 4  # a template's clouds, shifted along its contour (the trace's are where they are)


def cloud(
    strokes: Sequence[np.ndarray], closed: bool = False, n: int = N, phase: float = 0.5
) -> np.ndarray:
    """(n, 2) points evenly by arc length over all strokes, centred and unit-scaled.

    Args:
        strokes: polylines, each (K, 2); NaN rows are dropped.
        closed: the strokes are closed rings (their closing segment counts).
        n: points in the cloud.
        phase: where the points sit in their share of the length, in [0, 1).

    Raises:
        ValueError: the strokes have no length.

    """
    curves = []
    for s in strokes:
        s = np.asarray(s, float)
        s = s[np.isfinite(s).all(axis=1)]
        if closed and len(s):
            s = np.vstack([s, s[:1]])
        if len(s) >= 2:
            curves.append(s)
    seg = [np.linalg.norm(np.diff(c, axis=0), axis=1) for c in curves]
    total = float(sum(x.sum() for x in seg))
    if total <= 0.0:
        raise ValueError("a trace with no length has no shape")
    offsets = np.concatenate([[0.0], np.cumsum([x.sum() for x in seg])])
    t = (np.arange(n) + phase) * (total / n)  # global arc length of each point
    which = np.clip(np.searchsorted(offsets, t, side="right") - 1, 0, len(curves) - 1)
    P = np.empty((n, 2))
    for k, (c, lengths) in enumerate(zip(curves, seg, strict=True)):
        rows = which == k
        s = np.concatenate([[0.0], np.cumsum(lengths)])
        keep = np.concatenate([[True], lengths > 0.0])
        local = t[rows] - offsets[k]
        P[rows] = np.column_stack([np.interp(local, s[keep], c[keep, j]) for j in range(2)])
    P = P - P.mean(axis=0)
    scale = float(np.sqrt((P**2).sum(axis=1).mean()))  # RMS radius
    return P / max(scale, 1e-12)


def template_clouds(rings: Sequence[np.ndarray], n: int = N) -> np.ndarray:
    """(PHASES, n, 2) clouds of a closed contour, its points shifted along it by 1/PHASES."""
    return np.stack([cloud(rings, True, n, (k + 0.5) / PHASES) for k in range(PHASES)])


def greedy_distance(a: np.ndarray, b: np.ndarray) -> float:
    """$P's greedy cloud match distance (0: identical), the best over ``b``'s phases.

    From about sqrt(n) starting points of one cloud, each of its points in turn takes the
    nearest unmatched point of the other, the k-th match weighing ``1 - k / n``; both ways
    round. The distance is the smallest weighted mean of the matched distances [RMS radii].

    Args:
        a: (n, 2) a cloud.
        b: (n, 2) a cloud, or (P, n, 2) the same shape's clouds at several phases.

    """
    b = np.asarray(b, float).reshape(1, -1, *np.shape(a))
    return float(batch_distance(np.asarray(a, float), b)[0])


def batch_distance(a: np.ndarray, templates: np.ndarray, step: int | None = None) -> np.ndarray:
    """$P's greedy distance of one cloud to many templates (:func:`greedy_distance` each).

    Args:
        a: (n, 2) a cloud.
        templates: (T, P, n, 2) each template's clouds at P phases.
        step: walks start at every ``step``-th point (default: every point, as the
            recognizer; :data:`STEP`, about sqrt(n) starts, is $P's own choice).

    Returns:
        (T,) each template's distance, the best over its phases [RMS radii].

    """
    T, P, n = templates.shape[:3]
    if step is None:
        step = max(1, int(np.floor(n ** (1.0 - EPSILON))))
    starts = np.arange(0, n, step)
    D = np.linalg.norm(a[None, None, :, None] - templates[:, :, None, :], axis=-1)  # (T,P,n,n)
    D = np.concatenate([D, D.transpose(0, 1, 3, 2)], axis=1).reshape(-1, n, n)  # both ways
    walks = len(starts)
    which = np.repeat(np.arange(len(D)), walks)
    start = np.tile(starts, len(D))
    rows = np.arange(len(which))
    taken = np.zeros((len(which), n))
    total = np.zeros(len(which))
    weights = 1.0 - np.arange(n) / n
    for k in range(n):
        d = D[which, (start + k) % n] + taken  # (C, n): each walk's k-th point to all
        j = np.argmin(d, axis=1)
        total += weights[k] * d[rows, j]
        taken[rows, j] = np.inf
    return total.reshape(T, -1).min(axis=1) / weights.sum()


@dataclass(frozen=True)
class Identification:
    """What a trace reads as, among named candidate shapes.

    Attributes:
        ranking: ``(name, distance)`` pairs, best (smallest distance) first.
        true_rank: 1-based rank of the true shape, or of the first candidate that looks
            the same (0 when it is not a candidate).
        margin: the true shape's lead over the best other candidate (one that does not look
            the same), relative to the larger of the two distances [-], in [-1, 1]: positive
            iff the true shape is first, and then the gap between the first and the second.

    """

    ranking: tuple[tuple[str, float], ...]
    true_rank: int
    margin: float

    @property
    def identified_as(self) -> str:
        """The best candidate's name."""
        return self.ranking[0][0]


def identify(
    distances: Mapping[str, float], true: str, alike: Collection[str] = ()
) -> Identification:
    """Rank candidates by their distance to a trace (ties: by name).

    Args:
        distances: each candidate's distance to the trace.
        true: the true shape's name.
        alike: candidates that look the same as the true shape to this viewer (a cube and
            a box; a cone and a pyramid from the side): reading the trace as one of them is
            reading it right, so the true shape ranks where the first of them does.

    """
    ranking = tuple(sorted(distances.items(), key=lambda kv: (kv[1], kv[0])))
    names = [n for n, _ in ranking]
    if true not in distances:
        return Identification(ranking, 0, -1.0)
    same = {true, *alike}
    rank = next(i for i, n in enumerate(names) if n in same) + 1
    d_true = min(d for n, d in ranking if n in same)
    others = [d for n, d in ranking if n not in same]
    if not others:
        return Identification(ranking, rank, 1.0)
    d_other = others[0]
    margin = (d_other - d_true) / max(d_true, d_other, 1e-12)
    return Identification(ranking, rank, float(margin))


def recognize(
    trace: Sequence[np.ndarray],
    templates: Mapping[str, Sequence[np.ndarray]],
    true: str,
    alike: Collection[str] = (),
) -> Identification:
    """Identify an open trace among closed template contours.

    Args:
        trace: the drawn strokes, each (P, 2) [m].
        templates: name -> the shape's contour rings, each (K, 2) [m], closed.
        true: the true shape's name.
        alike: the candidates that look the same as the true shape (see :func:`identify`).

    """
    c = cloud(trace)
    return identify(
        {k: greedy_distance(c, template_clouds(r)) for k, r in templates.items()}, true, alike
    )
