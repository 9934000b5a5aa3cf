"""The human profile's pieces, rest-to-rest motions and holds, played one after the other.

A :class:`Timeline` is a trajectory ``traj(t, order)`` as toppra's are, over the pieces'
summed duration; each piece knows when it passes its knots (:func:`knot_times`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from optgesture.timing.clock import ClockedPath
from optgesture.timing.minjerk import inverse


@dataclass(frozen=True)
class Piece:
    """One rest-to-rest motion (``path``) or a stillness at ``still``, for ``duration`` [s]."""

    duration: float
    path: ClockedPath | None = None
    still: np.ndarray | None = None
    params: np.ndarray | None = None  # the knots' path parameters (None: a hold)


class Timeline:
    """Consecutive pieces as one trajectory ``traj(t, order)``."""

    def __init__(self, pieces: list[Piece], offsets: np.ndarray, nv: int) -> None:
        self.pieces, self.offsets, self.nv = pieces, offsets, nv
        self.duration = float(offsets[-1] + pieces[-1].duration)

    def __call__(self, t: np.ndarray, order: int = 0) -> np.ndarray:
        """(T, nv) positions, velocities or accelerations (``order`` 0, 1, 2) at times ``t`` [s]."""
        t = np.clip(np.atleast_1d(np.asarray(t, float)), 0.0, self.duration)
        which = np.searchsorted(self.offsets, t, side="right") - 1
        which = np.clip(which, 0, len(self.pieces) - 1)
        out = np.zeros((len(t), self.nv))
        for i, p in enumerate(self.pieces):
            mask = which == i
            if not mask.any():
                continue
            if p.path is None or p.duration <= 0.0:
                out[mask] = p.still if order == 0 else 0.0
                continue
            tau = np.clip((t[mask] - self.offsets[i]) / p.duration, 0.0, 1.0)
            out[mask] = p.path.state(tau, p.duration)[order]
        return out


def piece(
    path: ClockedPath | None, params: np.ndarray, start: np.ndarray, length: Callable
) -> Piece:
    """A motion along ``path`` lasting ``length(path)`` [s], or a stillness at ``start``."""
    if path is None:
        return Piece(0.0, still=start, params=params)
    return Piece(float(length(path)), path=path, params=params)


def knot_times(piece: Piece, offset: float) -> np.ndarray:
    """When a piece passes its knots [s]."""
    assert piece.params is not None
    if piece.path is None:
        return offset + piece.duration * piece.params
    tau = inverse(piece.path.knot_shares(piece.params), piece.path.ramp)
    return offset + piece.duration * tau
