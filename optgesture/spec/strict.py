"""The spec's shared strict base model and its number types, in metres, seconds and radians.

Unknown keys are errors, so a typo in a weight name does not silently fall back to a default.
Every number is finite (``.nan`` and ``.inf`` are refused) and within a physical range, so
that a value like ``size: 1e308`` is refused at its own key instead of overflowing a later
stage: positions within :data:`REACH` of the robot's base, object sizes up to
:data:`MAX_SIZE`, a stroke of at most :data:`MAX_DURATION`, weights up to :data:`MAX_WEIGHT`.
"""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field


def _not_bool(value: Any) -> Any:
    # pydantic's lax mode reads true/false as 1/0; in a spec that is always a mistake
    if isinstance(value, bool):
        raise ValueError("expected a number, not true/false")
    return value


REACH = 10.0
"""[m] the largest coordinate of a position in the robot's base frame (centre, viewers)."""
MAX_SIZE = 5.0
"""[m] the largest object size (and audience area side: twice it)."""
MAX_DURATION = 120.0
"""[s] the longest stroke, stroke budget and utterance (word timings: ten times it)."""
MAX_WEIGHT = 1e9
"""The largest cost weight (the default position weight is 1e5)."""

NO_BOOL = BeforeValidator(_not_bool)  # after the Field constraints, so they stay in the schema
Coordinate = Annotated[float, Field(ge=-REACH, le=REACH), NO_BOOL]
Point = tuple[Coordinate, Coordinate, Coordinate]  # a position, base frame [m]
Component = Annotated[float, Field(ge=-1e3, le=1e3), NO_BOOL]
Direction = tuple[Component, Component, Component]  # normalized: only its direction counts
Angle = Annotated[float, Field(ge=-360, le=360), NO_BOOL]  # [deg]
Ratio = Annotated[float, Field(gt=0, le=1e3), NO_BOOL]  # a primitive's shape ratio
Weight = Annotated[float, Field(ge=0, le=MAX_WEIGHT), NO_BOOL]
Seconds = Annotated[float, Field(gt=0, le=MAX_DURATION), NO_BOOL]
Side = Annotated[float, Field(ge=0, le=2 * MAX_SIZE), NO_BOOL]  # of an audience area [m]
Onset = Annotated[float, Field(ge=0, le=10 * MAX_DURATION), NO_BOOL]  # a word's time [s]
Index = Annotated[int, Field(ge=0, le=4095), NO_BOOL]  # of a sample or tuple (n <= 4096)


class Strict(BaseModel):
    """The base of every spec model: unknown keys, NaN and infinity refused; frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
