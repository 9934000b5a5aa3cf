"""The fitting levers (faster: ``timing.comfort``; smaller: ``object.size``), predicted.

Each lever's step is predicted by the limit the stroke is bound by (:func:`stroke_bound`);
:func:`optgesture.timing.fit.next_fit` chooses the lever (the rule is in its module).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass
from typing import Any, cast

from optgesture.spec import LoadedSpec
from optgesture.spec.timing import ComfortSpec
from optgesture.timing.fit_step import Bound, FitStep

log = logging.getLogger(__name__)

#: A lever whose change is smaller than this (relative) has no room left.
MIN_CHANGE = 1e-3


@dataclass(frozen=True)
class Overrun:
    """A stroke over its budget, and how much faster its limits must be to fit.

    Attributes:
        head: the overrun for people (the stroke, its budget and where that comes from).
        bound: the limit the stroke is bound by.
        stroke: the stroke's duration [s].
        budget: its budget [s].
        factor: how much faster the limits must be (:func:`predicted_factor`) [-].
        law: the factor's formula, for people.

    """

    head: str
    bound: Bound
    stroke: float
    budget: float
    factor: float
    law: str


def predicted_factor(stroke: float, target: float, bound: Bound) -> float:
    """How much faster the limits must be for a stroke of ``stroke`` [s] to take ``target`` [s].

    Returns:
        ``(stroke / target)^2`` acceleration-bound, ``stroke / target`` velocity-bound (> 1
        when the stroke is over its target).

    """
    r = stroke / target
    return r * r if bound == "acceleration" else r


def stroke_bound(metrics: dict[str, float], comfort: tuple[float, float]) -> Bound:
    """Which comfort limit the stroke reaches first: the larger share of its limit.

    Args:
        metrics: the report's metrics (``stroke_velocity_ratio``, ``stroke_acceleration_ratio``:
            the stroke's peaks as shares of the hardware limits).
        comfort: the ``(velocity, acceleration)`` fractions it was timed within.

    """
    v = metrics.get("stroke_velocity_ratio", 0.0) / comfort[0]
    a = metrics.get("stroke_acceleration_ratio", 0.0) / comfort[1]
    return "velocity" if v > a else "acceleration"


def faster(
    loaded: LoadedSpec, comfort: tuple[float, float], ceiling: float, over: Overrun
) -> tuple[LoadedSpec, FitStep] | None:
    """The ``faster`` step: both comfort fractions x the factor, capped at ``ceiling``; or None."""
    k, law = over.factor, over.law
    new = cast(tuple[float, float], tuple(round(max(c, min(ceiling, c * k)), 4) for c in comfort))
    if not any(n > c * (1 + MIN_CHANGE) for n, c in zip(new, comfort, strict=True)):
        return None
    capped = f" capped at {ceiling:g}" if any(c * k > ceiling for c in comfort) else ""
    why = (
        f"{over.head}: comfort {pair(comfort)} -> {pair(new)} ({over.bound}-bound: x{law}{capped})"
    )
    timing = loaded.spec.timing.model_copy(
        update={"comfort": ComfortSpec(velocity=new[0], acceleration=new[1])}
    )
    bound, stroke, budget = over.bound, over.stroke, over.budget
    i = 1 if bound == "acceleration" else 0
    gain = comfort[i] / new[i]
    predicted = stroke * (gain**0.5 if bound == "acceleration" else gain)
    step = FitStep(
        "faster", "timing.comfort", comfort, new, bound, stroke, predicted, None, budget, why
    )
    return _apply(loaded, "timing", timing, step)


def smaller(
    loaded: LoadedSpec, size: float, first: float, min_size: float, over: Overrun
) -> tuple[LoadedSpec, FitStep] | None:
    """The ``smaller`` step: the size / the factor, not below ``min_size`` x ``first``; or None."""
    k, law = over.factor, over.law
    floor = min_size * first
    new = round(max(floor, size / k), 4)
    if new >= size * (1 - MIN_CHANGE):
        return None
    floored = f" floored at {min_size:g} of {first:.4g} m" if size / k < floor else ""
    why = f"{over.head}: size {size:.4g} -> {new:.4g} m ({over.bound}-bound: /{law}{floored})"
    obj = loaded.spec.object.model_copy(update={"size": new})
    bound, stroke, budget = over.bound, over.stroke, over.budget
    predicted = stroke * ((new / size) ** 0.5 if bound == "acceleration" else new / size)
    step = FitStep("smaller", "object.size", size, new, bound, stroke, predicted, None, budget, why)
    return _apply(loaded, "object", obj, step)


def _apply(
    loaded: LoadedSpec, section: str, part: Any, step: FitStep
) -> tuple[LoadedSpec, FitStep]:
    """The spec with ``section`` replaced, and the step; logged."""
    log.info("%s: fitting (%s): %s", loaded.name, step.lever, step.why)
    spec = loaded.spec.model_copy(update={section: part})
    return dataclasses.replace(loaded, spec=spec), step


def pair(c: tuple[float, float]) -> str:
    """Comfort fractions: one number when they are equal."""
    return f"{c[0]:g}" if math.isclose(c[0], c[1]) else f"({c[0]:g}, {c[1]:g})"
