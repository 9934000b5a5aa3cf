"""The names of the verification checks: one enum, so no caller matches a check by its spelling.

:class:`CheckName` is a :class:`~enum.StrEnum`: a check's name compares equal to, prints as and
is written to files as its plain value (``"effort"``), so the trajectory file format is
unchanged.
"""

from __future__ import annotations

from enum import StrEnum


class CheckName(StrEnum):
    """Every check verification can run, in the order it runs them."""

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
