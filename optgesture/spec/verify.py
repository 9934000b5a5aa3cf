"""The spec's verification thresholds and what to give up when the shape cannot be traced."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from optgesture.spec.strict import NO_BOOL, Strict


class VerifySpec(Strict):
    """Thresholds of the independent verification.

    Attributes:
        position_mm: largest allowed position error at any target [mm].
        orientation_deg: largest allowed approach-axis error at any target [deg]; unset: the
            error is reported but not judged (a hand cannot face every point of a shape).
        rate: rate of the dense limit check [Hz] (>= 100).
        collisions: check the arms against each other and the body with Coal, judging
            penetration on the collision ``mesh``es, on their convex ``hull``s (proxies:
            hulls, convex parts of concave body links, capsules), or ``off``.
        collision_rate: rate of the collision check [Hz] (>= 100).

    """

    position_mm: Annotated[float, Field(gt=0, le=1000), NO_BOOL] = 5.0
    orientation_deg: Annotated[float, Field(gt=0, le=180), NO_BOOL] | None = None
    collisions: Literal["mesh", "hull", "off"] = "mesh"
    collision_rate: Annotated[float, Field(ge=100.0, le=1000.0)] = 100.0
    rate: Annotated[float, Field(ge=100.0, le=5000.0), NO_BOOL] = 500.0


class DegradationSpec(Strict):
    """What to give up when the shape cannot be traced (``optgesture.degrade``).

    Attributes:
        enabled: degrade instead of failing.
        steps: the order of the steps: ``fewer_points`` (halve ``sampling.n``),
            ``simplify`` (a mesh: its convex hull, then its bounding box), ``smaller``
            (``object.size`` x 0.8), ``closer`` (the object's horizontal distance from the
            shoulders x 0.8: less of the arms' weight to hold). Out of reach, only ``smaller``
            helps; over the effort limits, ``closer`` is tried first, and only there.
        min_points: ``fewer_points`` stops here.
        min_scale: ``smaller`` stops at this fraction of the original size, ``closer`` at
            this fraction of the original distance.

    """

    enabled: bool = True
    steps: list[Literal["fewer_points", "simplify", "smaller", "closer"]] = [
        "fewer_points",
        "simplify",
        "smaller",
        "closer",
    ]
    min_points: Annotated[int, Field(ge=1, le=4096), NO_BOOL] = 8
    min_scale: Annotated[float, Field(gt=0, le=1), NO_BOOL] = 0.5
