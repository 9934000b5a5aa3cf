"""The robot config's number types, each finite and within a physical range, and its base model.

Positions lie within :data:`REACH` of the base, joint values within 100 rad (or m), limits up to
1000 rad/s (rad/s^2); :class:`StrictModel` refuses unknown keys, ``.nan`` and ``.inf``.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

# every number is finite and within a physical range (positions within REACH of the base)
REACH = 10.0  # [m]
Coordinate = Annotated[float, Field(ge=-REACH, le=REACH)]
Vec3 = tuple[Coordinate, Coordinate, Coordinate]  # a position [m] or a direction
Joint = Annotated[float, Field(ge=-100, le=100)]  # a joint value [rad or m]
Rate = Annotated[float, Field(gt=0, le=1e3)]  # a velocity [rad/s] or acceleration [rad/s^2]
Length = Annotated[float, Field(gt=0, le=5)]  # [m]
Distance = Annotated[float, Field(ge=0, le=1)]  # [m]
Effort = Annotated[float, Field(gt=0, le=1e5)]  # a joint torque [Nm] or force [N]


class StrictModel(BaseModel):
    """A config section: unknown keys refused, frozen, every number finite."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
