"""Retimed pieces played one after the other: one trajectory, sampled on one grid.

The phases (:mod:`optgesture.timing.phases`) time each piece on its own, from rest to rest;
the shared grid samples a piece at other times than its own dense check did, so
:func:`worst_ratios` measures each piece there against the limits.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from optgesture.timing.timed import TimedPath, frozen, sample_times


class Piecewise:
    """Consecutive timed paths as one continuous trajectory (``traj(t, order)``)."""

    def __init__(self, pieces: list[TimedPath], offsets: np.ndarray) -> None:
        self.pieces, self.offsets = pieces, offsets

    def __call__(self, t: np.ndarray, order: int = 0) -> np.ndarray:
        """(T, nv) positions, velocities or accelerations (``order`` 0, 1, 2) at ``t`` [s]."""
        t = np.atleast_1d(np.asarray(t, float))
        which = np.clip(np.searchsorted(self.offsets, t, side="right") - 1, 0, len(self.pieces) - 1)
        out = np.empty((len(t), self.pieces[0].positions.shape[1]))
        for i, piece in enumerate(self.pieces):
            mask = which == i
            if mask.any():
                out[mask] = piece.evaluate(t[mask] - self.offsets[i], order)
        return out


class Sampled(NamedTuple):
    """Retimed pieces one after the other, sampled on one grid."""

    pieces: list[TimedPath]
    offsets: np.ndarray  # (n,) each piece's start [s]
    total: float  # [s]
    traj: Piecewise
    times: np.ndarray  # (T,) [s]
    vel: np.ndarray  # (T, nv)
    acc: np.ndarray  # (T, nv)


def sampled(pieces: list[TimedPath], rate: float) -> Sampled:
    """The pieces joined and sampled at ``rate`` [Hz]."""
    offsets = np.cumsum([0.0] + [p.duration for p in pieces[:-1]])
    total = float(offsets[-1] + pieces[-1].duration)
    traj = Piecewise(pieces, offsets)
    times = sample_times(total, rate)
    vel, acc = traj(times, 1), traj(times, 2)
    return Sampled(pieces, offsets, total, traj, times, vel, acc)


def worst_ratios(run: Sampled, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """(n,) per piece, the worst ratio of its samples on the shared grid to the limits [-]."""
    n = len(run.pieces)
    # the shared grid samples each piece at other times than its own (dense-checked) one
    which = np.clip(np.searchsorted(run.offsets, run.times, side="right") - 1, 0, n - 1)
    ratio = np.maximum(np.abs(run.vel) / v, np.sqrt(np.abs(run.acc) / a)).max(axis=1)
    return np.array([ratio[which == i].max(initial=0.0) for i in range(n)])


def joined(run: Sampled, stroke_ids: range, duration: float | None, scale: np.ndarray) -> TimedPath:
    """The joined pieces as one :class:`TimedPath` (the stroke's durations and feasibility)."""
    pieces, offsets = run.pieces, run.offsets
    strokes = [pieces[i] for i in stroke_ids]
    knot_times = [pieces[0].knot_times] + [
        p.knot_times[1:] + offsets[i] for i, p in enumerate(pieces) if i > 0
    ]
    requested = None if duration is None else float(duration)
    return TimedPath(
        times=frozen(run.times),
        positions=frozen(run.traj(run.times, 0)),
        velocities=frozen(run.vel),
        accelerations=frozen(run.acc),
        knot_times=frozen(np.concatenate(knot_times)),
        duration=run.total,
        minimal_duration=float(sum(p.minimal_duration for p in strokes)),
        requested_duration=requested,
        duration_feasible=all(p.duration_feasible for p in strokes),
        limit_scale=max(p.limit_scale for p in pieces) * float(scale.min()),
        trajectory=run.traj,
    )
