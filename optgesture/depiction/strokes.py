"""The typed output of a depiction technique: per hand, ordered strokes along curves."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from optgesture.errors import OptGestureError
from optgesture.shapes.samples import Samples


class DepictionError(OptGestureError):
    """A technique cannot depict this object with these hands (the message says why)."""


@dataclass(frozen=True)
class Canvas:
    """What a technique draws from: the object, the viewer and the hands, in the object frame.

    Attributes:
        mesh: the object mesh (object frame) [m].
        view: unit vector from the object towards the viewer.
        up: the viewer's up direction (need not be perpendicular to ``view``).
        sides: each hand's signed offset from the sagittal plane along ``lateral`` (n,) [m].
        lateral: unit normal of the robot's sagittal plane (towards the first hand's side).
        plane_offset: the sagittal plane is ``x . lateral = plane_offset`` [m].
        separation: least distance the hands keep (the minimum plus the margin) [m].
        knots: targets per hand (>= 2).
        span: an upper bound on how far apart the hands can be (the shoulders' distance plus
            both arms' reach) [m]; inf: unknown.

    """

    mesh: trimesh.Trimesh
    view: np.ndarray
    up: np.ndarray
    sides: np.ndarray
    lateral: np.ndarray
    plane_offset: float
    separation: float
    knots: int
    span: float = float("inf")

    @property
    def n_hands(self) -> int:
        """Number of hands."""
        return len(self.sides)


@dataclass(frozen=True)
class Stroke:
    """One continuous stroke of one hand: positions and the normals the palm faces into.

    Attributes:
        points: (M, 3) positions along the curve, sampled by arc length [m].
        normals: (M, 3) unit outward normals (the palm's approach axis maps onto ``-normal``).
        drawing: whether the hand draws; False for a hand that holds still out of the way
            while another draws (every knot at its hold point).
        stops: indices of the knots on the curve's corners: the hand stops there, so that
            the path turns the corner instead of swinging past it.

    """

    points: np.ndarray
    normals: np.ndarray
    drawing: bool = True
    stops: tuple[int, ...] = ()

    def reversed(self) -> Stroke:
        """The same stroke drawn the other way."""
        last = len(self.points) - 1
        stops = tuple(sorted(last - k for k in self.stops))
        return Stroke(
            self.points[::-1].copy(), self.normals[::-1].copy(), self.drawing, stops=stops
        )

    @property
    def length(self) -> float:
        """Length of the polyline through the points [m]."""
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())


@dataclass(frozen=True)
class Strokes:
    """Per hand, an ordered list of strokes; stroke ``j`` of every hand has the same knots.

    Knot ``k`` of stroke ``j`` is one simultaneous target of all hands.

    Attributes:
        hands: ``hands[e][j]`` is hand ``e``'s stroke ``j``.
        technique: the technique that drew them.
        reason: why this technique (``auto``) or how the hands share the curves.
        view: unit vector from the object towards the viewer (object frame).
        mode: ``outline`` when every stroke lies in the silhouette plane, else ``surface``.

    """

    hands: tuple[tuple[Stroke, ...], ...]
    technique: str
    reason: str
    view: np.ndarray
    mode: str = "outline"

    def __post_init__(self) -> None:
        counts = {tuple(len(s.points) for s in strokes) for strokes in self.hands}
        if len(counts) != 1:
            raise ValueError(f"the hands' strokes must have the same knots, got {counts}")

    def lengths(self) -> list[float]:
        """Each hand's total stroke length, transits between strokes excluded [m]."""
        return [sum(s.length for s in strokes) for strokes in self.hands]

    def to_samples(self) -> Samples:
        """The targets as samples, knot-major: sample ``k * n + e`` is hand ``e``'s knot ``k``.

        A holding hand's knots are samples too (they are reached), marked as not drawing.
        """
        per_knot = list(zip(*self.hands, strict=True))  # stroke j of every hand
        points = np.concatenate([np.stack([s.points for s in js], 1) for js in per_knot])
        normals = np.concatenate([np.stack([s.normals for s in js], 1) for js in per_knot])
        drawing = np.concatenate(
            [np.tile([s.drawing for s in js], (len(js[0].points), 1)) for js in per_knot]
        )
        mode = "outline" if self.mode == "outline" else "surface"
        view = self.view.copy() if mode == "outline" else None
        note = f"{self.technique}: {self.reason}"
        return Samples(
            points.reshape(-1, 3),
            normals.reshape(-1, 3),
            mode,
            view,
            note,
            drawing.ravel(),
            self.stops(),
        )

    def stops(self) -> tuple[int, ...]:
        """The knots (simultaneous targets, in order) at which some hand is on a corner."""
        out: set[int] = set()
        offset = 0
        for js in zip(*self.hands, strict=True):
            out.update(offset + k for s in js for k in s.stops)
            offset += len(js[0].points)
        return tuple(sorted(out))


#: A polyline vertex that turns by more than this is a corner: a knot is moved onto it [deg].
CORNER_DEG = 25.0


def corners(points: np.ndarray) -> np.ndarray:
    """Indices of an open polyline's inner vertices that turn by more than CORNER_DEG."""
    d = np.diff(points, axis=0)
    a, b = d[:-1], d[1:]
    norms = np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1)
    cos = np.einsum("ij,ij->i", a, b) / np.maximum(norms, 1e-300)
    turn = np.where(norms > 0, cos < np.cos(np.radians(CORNER_DEG)), False)
    return np.flatnonzero(turn) + 1


def resample(points: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """``count`` points evenly by arc length along an open polyline, both ends included.

    The knot nearest each corner (:func:`corners`) is moved onto it, so that a spline through
    the knots keeps the corner (a box's outline) instead of cutting it.

    Args:
        points: (P, 3) polyline vertices [m].
        count: number of points (>= 2).

    Returns:
        The points (count, 3) [m]; for each, the index of the polyline segment it lies on
        and its fraction along it, as one float array (count,) (``index + fraction``); and
        the indices of the points moved onto corners.

    """
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    targets = np.linspace(0.0, cum[-1], count)
    moved = np.zeros(count, dtype=bool)
    moved[[0, -1]] = True
    on_corner = []
    for corner in cum[corners(points)]:
        k = int(np.argmin(np.abs(targets - corner)))
        if not moved[k]:
            targets[k], moved[k] = corner, True
            on_corner.append(k)
    idx = np.clip(np.searchsorted(cum, targets, side="right") - 1, 0, len(seg) - 1)
    frac = np.where(seg[idx] > 0, (targets - cum[idx]) / np.where(seg[idx] > 0, seg[idx], 1), 0.0)
    out = points[idx] + frac[:, None] * (points[idx + 1] - points[idx])
    return out, idx + np.clip(frac, 0.0, 1.0), tuple(sorted(on_corner))


def cut(
    points: np.ndarray, normals: np.ndarray, start: float, stop: float
) -> tuple[np.ndarray, np.ndarray]:
    """The part of a polyline (with vertex normals) between two shares of its length (0..1)."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    share = np.concatenate([[0.0], np.cumsum(seg)]) / max(float(seg.sum()), 1e-300)
    inner = np.flatnonzero((share > start) & (share < stop))

    def at(x: float) -> tuple[np.ndarray, np.ndarray]:
        where = float(np.interp(x, share, np.arange(len(points))))
        i = min(int(where), len(points) - 2)
        f = where - i
        return (1 - f) * points[i] + f * points[i + 1], (1 - f) * normals[i] + f * normals[i + 1]

    (p0, n0), (p1, n1) = at(start), at(stop)
    return np.vstack([p0, points[inner], p1]), np.vstack([n0, normals[inner], n1])


def resample_stroke(points: np.ndarray, normals: np.ndarray, count: int) -> Stroke:
    """A stroke of ``count`` knots evenly by arc length along a polyline with vertex normals.

    The knots moved onto the polyline's corners are the stroke's stops.
    """
    pts, where, stops = resample(points, count)
    i = np.minimum(where.astype(int), len(points) - 2)
    f = (where - i)[:, None]
    nrm = (1.0 - f) * normals[i] + f * normals[i + 1]
    nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-12)
    return Stroke(pts, nrm, stops=stops)
