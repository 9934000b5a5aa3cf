"""The names of the verification checks: one enum, so no caller matches a check by its spelling.

:class:`CheckName` is a string enum (``enum.StrEnum`` of Python 3.11, written out for 3.10): a
check's name compares equal to, prints as and is written to files as its plain value
(``"effort"``), so the trajectory file format is unchanged.
"""

from __future__ import annotations

from enum import Enum


class CheckName(str, Enum):
    """Every check verification can run, in the order it runs them."""

    def __str__(self) -> str:
        return str(self.value)

    def __format__(self, spec: str) -> str:
        return str(self.value).__format__(spec)

    FINITE = "finite"
    TIME_GRID = "time_grid"
    POSITION_LIMITS = "position_limits"
    VELOCITY_LIMITS = "velocity_limits"
    ACCELERATION_LIMITS = "acceleration_limits"
    CONSISTENCY = "consistency"
    EFFORT = "effort"
    EFFECTOR_DISTANCE = "effector_distance"
    POSITION_TRACKING = "position_tracking"
    ORIENTATION_TRACKING = "orientation_tracking"
    DURATION = "duration"
    STROKE_DURATION = "stroke_duration"
    STROKE_BUDGET = "stroke_budget"
    KEYWORD_SYNC = "keyword_sync"
    COLLISIONS = "collisions"
