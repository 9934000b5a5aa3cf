"""Strokes that fit the speech: over its budget, the stroke is made faster, then smaller.

When a solve fails only on its stroke budget (:func:`optgesture.degrade.classify` says
``budget``), :func:`next_fit` gives the next re-solve before degradation may drop points:

- **faster**: raise ``timing.comfort`` (both fractions) towards ``timing.fit.max_comfort``
  (never past 1, the hardware limits). An acceleration-bound stroke's duration scales with
  ``comfort^(-1/2)``, a velocity-bound one's with ``comfort^(-1)`` (the path is the same,
  only its timing changes), so the factor is ``(D / T)^2`` or ``D / T`` for a stroke of
  ``D`` [s] against its target ``T`` = :data:`MARGIN` x the budget;
- **smaller**: scale ``object.size`` down, predicted the same way (a stroke's length scales
  with the size: ``size^(1/2)`` acceleration-bound, ``size`` velocity-bound), not below
  ``timing.fit.min_size`` of the original size.

Which bound holds is read from the stroke's peaks: the larger share of its comfort limit.
Each step is re-measured: a lever is applied again while its prediction fell short and it has
room left, up to ``timing.fit.attempts`` re-solves in all. Then the degradation policy
(:mod:`optgesture.degrade`) takes over. Every step is recorded as a :class:`FitStep`.

The stroke's joint path does not always scale with the object: a traced contour's hands turn
to face the surface however small it is (the PR2's traced rugby ball took 4.38 s at comfort
0.8, 4.33 s at 0.7 x its size), which the re-measure shows and the record says.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass
from typing import Any, Literal

from optgesture.errors import TrajectoryFormatError
from optgesture.robot.config import ComfortConfig
from optgesture.spec import LoadedSpec
from optgesture.spec.schema import ComfortSpec
from optgesture.timing.comfort import comfort_of
from optgesture.timing.phases import Schedule

log = logging.getLogger(__name__)

#: The stroke is aimed at this share of its budget, so a prediction a little short still fits.
MARGIN = 0.95
#: A lever whose change is smaller than this (relative) has no room left.
MIN_CHANGE = 1e-3
#: A step is kept when its re-solve gains at least this share of the predicted gain [-].
EFFECTIVE = 0.25

Lever = Literal["faster", "smaller"]
Bound = Literal["acceleration", "velocity"]


@dataclass(frozen=True)
class FitStep:
    """One re-solve of the fitting rule.

    Attributes:
        lever: ``faster`` (``timing.comfort``) or ``smaller`` (``object.size``).
        key: the spec key changed.
        before: its value before: ``(velocity, acceleration)`` fractions, or a size [m].
        after: its value after.
        bound: the prediction used: ``acceleration`` (duration ~ x^(-1/2)) or ``velocity``
            (~ x^(-1)).
        stroke_before: the stroke's duration that failed [s].
        predicted: the stroke's duration the bound predicts after the step [s].
        stroke_after: the re-solved stroke's duration [s] (None until it is measured).
        budget: the stroke budget [s].
        why: one line for people.
        kept: False when the re-solve gained less than :data:`EFFECTIVE` of the predicted
            gain: the step is undone (a smaller object that is not faster is only smaller)
            and its lever not tried again.

    """

    lever: Lever
    key: str
    before: float | tuple[float, float]
    after: float | tuple[float, float]
    bound: Bound
    stroke_before: float
    predicted: float
    stroke_after: float | None
    budget: float
    why: str
    kept: bool = True

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (tuples as lists)."""
        out = dataclasses.asdict(self)
        for k in ("before", "after"):
            out[k] = list(out[k]) if isinstance(out[k], tuple) else out[k]
        return out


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


def next_fit(
    loaded: LoadedSpec,
    original: LoadedSpec,
    plan: Schedule,
    metrics: dict[str, float],
    robot_comfort: ComfortConfig,
    gesture_size: float,
    taken: int,
    skip: frozenset[str] = frozenset(),
) -> tuple[LoadedSpec, FitStep] | None:
    """The spec of the next fitting re-solve and its record; None when no lever is left.

    Args:
        loaded: the spec whose stroke was over its budget.
        original: the spec as given (for ``min_size``).
        plan: the failed attempt's schedule (its stroke and budget).
        metrics: the failed attempt's report metrics.
        robot_comfort: the robot config's ``comfort`` (when ``timing.comfort`` is unset).
        gesture_size: the robot's default object size [m] (when ``object.size`` is unset).
        taken: fitting steps taken so far.
        skip: levers not to try (undone before: :attr:`FitStep.kept`).

    """
    s = loaded.spec
    f = s.timing.fit
    if not f.enabled or taken >= f.attempts or plan.budget is None:
        return None
    if s.timing.duration is not None:  # a requested stroke duration: the levers cannot move it
        return None
    stroke = plan.stroke[1] - plan.stroke[0]
    budget = plan.budget
    if stroke <= budget:
        return None
    comfort = comfort_of(s.timing, robot_comfort)
    bound = stroke_bound(metrics, comfort)
    k = predicted_factor(stroke, MARGIN * budget, bound)
    head = f"stroke {stroke:.2f} s over its {budget:.2f} s budget ({_budget_source(s.timing)})"
    law = f"({stroke:.2f}/{MARGIN * budget:.2f})" + ("^2" if bound == "acceleration" else "")
    facts = (bound, stroke, budget)
    if s.timing.profile == "human" and "faster" not in skip:
        step = _faster(loaded, comfort, k, f.max_comfort, f"{head}: comfort", law, facts)
        if step is not None:
            return step
    if s.object.keyframes is None and "smaller" not in skip:
        first = original.spec.object.size or gesture_size
        size = s.object.size or gesture_size
        return _smaller(loaded, size, k, first, f.min_size, f"{head}: size", law, facts)
    return None


def _faster(
    loaded: LoadedSpec,
    comfort: tuple[float, float],
    k: float,
    ceiling: float,
    head: str,
    law: str,
    facts: tuple[Bound, float, float],
) -> tuple[LoadedSpec, FitStep] | None:
    """The ``faster`` step: both comfort fractions x ``k``, capped at ``ceiling``; or None."""
    new = tuple(round(max(c, min(ceiling, c * k)), 4) for c in comfort)
    if not any(n > c * (1 + MIN_CHANGE) for n, c in zip(new, comfort, strict=True)):
        return None
    capped = f" capped at {ceiling:g}" if any(c * k > ceiling for c in comfort) else ""
    why = f"{head} {_pair(comfort)} -> {_pair(new)} ({facts[0]}-bound: x{law}{capped})"
    timing = loaded.spec.timing.model_copy(
        update={"comfort": ComfortSpec(velocity=new[0], acceleration=new[1])}
    )
    bound, stroke, budget = facts
    i = 1 if bound == "acceleration" else 0
    gain = comfort[i] / new[i]
    predicted = stroke * (gain**0.5 if bound == "acceleration" else gain)
    step = FitStep(
        "faster", "timing.comfort", comfort, new, bound, stroke, predicted, None, budget, why
    )
    return _apply(loaded, "timing", timing, step)


def _smaller(
    loaded: LoadedSpec,
    size: float,
    k: float,
    first: float,
    min_size: float,
    head: str,
    law: str,
    facts: tuple[Bound, float, float],
) -> tuple[LoadedSpec, FitStep] | None:
    """The ``smaller`` step: the size / ``k``, not below ``min_size`` x ``first``; or None."""
    floor = min_size * first
    new = round(max(floor, size / k), 4)
    if new >= size * (1 - MIN_CHANGE):
        return None
    floored = f" floored at {min_size:g} of {first:.4g} m" if size / k < floor else ""
    why = f"{head} {size:.4g} -> {new:.4g} m ({facts[0]}-bound: /{law}{floored})"
    obj = loaded.spec.object.model_copy(update={"size": new})
    bound, stroke, budget = facts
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


def measured(step: FitStep, plan: Schedule | None) -> FitStep:
    """The step with the re-solved stroke's duration [s] filled in, and whether it is kept."""
    if plan is None:
        return step
    after = plan.stroke[1] - plan.stroke[0]
    kept = step.stroke_before - after >= EFFECTIVE * (step.stroke_before - step.predicted)
    if not kept:
        log.info(
            "fitting: %s undone: the stroke %.3f -> %.3f s, %.3f s predicted",
            step.key,
            step.stroke_before,
            after,
            step.predicted,
        )
    return dataclasses.replace(step, stroke_after=after, kept=kept)


def summary(steps: tuple[FitStep, ...], plan: Schedule | None) -> str | None:
    """One line: whether the stroke fits its budget and what fitting changed; None unbounded.

    Args:
        steps: the fitting steps taken.
        plan: the final schedule (after any degradation).

    """
    if plan is None or plan.budget is None:
        return None
    stroke = plan.stroke[1] - plan.stroke[0]
    if not steps:
        verb = "fits" if stroke <= plan.budget + 1e-6 else "does not fit"
        return f"{verb}: {stroke:.2f} s of {plan.budget:.2f} s"
    first: dict[str, Any] = {}
    last: dict[str, Any] = {}
    for st in steps:
        if st.kept:
            first.setdefault(st.key, st.before)
            last[st.key] = st.after
    changes = ", ".join(f"{k} {_value(first[k])} -> {_value(last[k])}" for k in first)
    changes += "".join(
        f"; {st.key} undone ({st.stroke_after:.2f} s, {st.predicted:.2f} s predicted)"
        for st in steps
        if not st.kept and st.stroke_after is not None
    )
    kept = [st for st in steps if st.kept]
    after = kept[-1].stroke_after if kept else steps[0].stroke_before
    n = f"{len(steps)} step{'s' * (len(steps) > 1)}"
    was = f"{steps[0].stroke_before:.2f}"
    if after is not None and after <= plan.budget + 1e-6:
        return f"fitted: {was} -> {after:.2f} s of {plan.budget:.2f} s in {n} ({changes})"
    got = "unmeasured" if after is None else f"{after:.2f} s"
    return (
        f"fell short: {was} -> {got} of {plan.budget:.2f} s in {n} ({changes}); degradation "
        f"took over ({stroke:.2f} s)"
    )


def steps_from(doc: dict[str, Any], source: str) -> tuple[FitStep, ...]:
    """The fitting steps of a trajectory document (none in files written before them).

    Raises:
        TrajectoryFormatError: the ``fit`` block is malformed.

    """
    block = doc.get("fit")
    if block is None:
        return ()
    names = {f.name for f in dataclasses.fields(FitStep)}
    try:
        out = []
        for rec in block["steps"]:
            if set(rec) != names:
                raise TypeError(rec)
            vals = {k: tuple(v) if isinstance(v, list) else v for k, v in rec.items()}
            out.append(FitStep(**vals))
        return tuple(out)
    except (TypeError, KeyError):
        raise TrajectoryFormatError(
            f"{source}: fit.steps must be a list of fitting steps ({', '.join(sorted(names))})"
        ) from None


def _budget_source(timing: Any) -> str:
    """Where the budget comes from, for people."""
    if timing.stroke_budget is not None:
        return "timing.stroke_budget"
    return f"'{timing.keyword}' to the end of the utterance"


def _pair(c: tuple[float, float]) -> str:
    """Comfort fractions: one number when they are equal."""
    return f"{c[0]:g}" if math.isclose(c[0], c[1]) else f"({c[0]:g}, {c[1]:g})"


def _value(v: Any) -> str:
    return _pair(v) if isinstance(v, tuple) else f"{v:.4g}"
