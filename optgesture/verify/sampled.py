"""What verification reads of a trajectory: its samples, as exported."""

from __future__ import annotations

from typing import Protocol

import numpy as np


class Sampled(Protocol):
    """A sampled trajectory (:class:`optgesture.timing.TimedPath` is one)."""

    @property
    def times(self) -> np.ndarray:
        """(T,) sample times [s]."""
        ...

    @property
    def positions(self) -> np.ndarray:
        """(T, nv) joint angles [rad]."""
        ...

    @property
    def velocities(self) -> np.ndarray:
        """(T, nv) joint velocities [rad/s]."""
        ...

    @property
    def accelerations(self) -> np.ndarray:
        """(T, nv) joint accelerations [rad/s^2]."""
        ...
