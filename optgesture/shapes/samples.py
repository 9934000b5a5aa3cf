"""Points sampled on an object, in the object's own frame."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

SampleMode = Literal["surface", "outline"]


@dataclass(frozen=True)
class Samples:
    """Points sampled on an object and their outward normals, in the object frame.

    Attributes:
        points: sample positions, shape (N, 3) [m].
        normals: outward unit normals, shape (N, 3). In ``outline`` mode they lie in the
            silhouette plane (perpendicular to ``view_direction``).
        mode: ``"surface"`` (3D gesture) or ``"outline"`` (2D gesture).
        view_direction: unit vector from the object towards the viewer (outline mode), or
            ``None`` for surface samples.
        depiction: the strokes these targets come from: the technique and why (empty for
            plain samples, see :mod:`optgesture.depiction`).
        drawing: (N,) bool, whether the hand draws at each sample (a stroke technique's hand
            that holds still while the other draws does not), or ``None``: every sample is
            drawn.
        stops: the strokes' knots (tuples, in order) on a corner, where the hands stop
            (empty for plain samples).

    """

    points: np.ndarray
    normals: np.ndarray
    mode: SampleMode
    view_direction: np.ndarray | None = None
    depiction: str = ""
    drawing: np.ndarray | None = None
    stops: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float)
        nrm = np.asarray(self.normals, dtype=float)
        if pts.ndim != 2 or pts.shape[1] != 3 or nrm.shape != pts.shape:
            raise ValueError(f"points {pts.shape} and normals {nrm.shape} must both be (N, 3)")
        pts.setflags(write=False)
        nrm.setflags(write=False)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "normals", nrm)
        if self.drawing is not None:
            drawing = np.array(self.drawing, dtype=bool)
            if drawing.shape != (len(pts),):
                raise ValueError(f"drawing {drawing.shape} must be ({len(pts)},)")
            drawing.setflags(write=False)
            object.__setattr__(self, "drawing", drawing)

    def drawn(self, indices: np.ndarray) -> np.ndarray:
        """Whether the hand draws at each of these samples (same shape as ``indices``)."""
        idx = np.asarray(indices, dtype=int)
        if self.drawing is None:
            return np.ones(idx.shape, dtype=bool)
        return self.drawing[idx]

    def __len__(self) -> int:
        return int(self.points.shape[0])
