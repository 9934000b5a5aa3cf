"""Joints that (nearly) never move, eased from start to end beside a retimed path.

TOPP-RA fails on joints whose motion is noise against the others' (under :data:`STILL` of the
largest); :func:`optgesture.timing.retime.retime` times the moving joints alone and
:func:`widen` puts the still ones back, eased along by a smoothstep over the same duration.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from optgesture.timing.timed import TimedPath, frozen

STILL = 1e-3  # joints moving less than this share of the largest motion are eased apart


class _Held:
    """A trajectory of some joints; the others ease from start to end (smoothstep)."""

    def __init__(
        self, inner: Any, q0: np.ndarray, q1: np.ndarray, moving: np.ndarray, total: float
    ) -> None:
        self.inner, self.q0, self.dq, self.moving = inner, q0, q1 - q0, moving
        self.total = max(total, 1e-12)

    def __call__(self, t: np.ndarray, order: int = 0) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t, float))
        u = np.clip(t / self.total, 0.0, 1.0)[:, None]
        T = self.total
        if order == 0:
            out = self.q0 + self.dq * (3 * u**2 - 2 * u**3)
        elif order == 1:
            out = self.dq * (6 * u * (1 - u)) / T
        else:
            out = self.dq * (6 - 12 * u) / T**2
        if self.inner is None:
            return out
        out[:, self.moving] = np.asarray(self.inner(t, order)).reshape(len(t), -1)
        return out


def widen(part: TimedPath, q0: np.ndarray, q1: np.ndarray, moving: np.ndarray) -> TimedPath:
    """A retimed path of the moving joints; the others (moving by noise) eased along."""
    eased = _Held(None, q0, q1, moving, part.duration)

    def full(values: np.ndarray, order: int) -> np.ndarray:
        out = eased(part.times, order)
        out[:, moving] = values
        return frozen(out)

    return dataclasses.replace(
        part,
        positions=full(part.positions, 0),
        velocities=full(part.velocities, 1),
        accelerations=full(part.accelerations, 2),
        trajectory=_Held(part.trajectory, q0, q1, moving, part.duration),
    )
