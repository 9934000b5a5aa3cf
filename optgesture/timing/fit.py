"""Strokes that fit the speech: over its budget, the stroke is made faster, then smaller.

When a solve fails only on its stroke budget (:func:`optgesture.pipeline.degrade.classify` says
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
(:mod:`optgesture.pipeline.degrade`) takes over. Every step is recorded as a
:class:`~optgesture.timing.fit_step.FitStep`; the levers are in :mod:`optgesture.timing.levers`.

The stroke's joint path does not always scale with the object: a traced contour's hands turn
to face the surface however small it is (the PR2's traced rugby ball took 4.38 s at comfort
0.8, 4.33 s at 0.7 x its size), which the re-measure shows and the record says.
"""

from __future__ import annotations

import dataclasses
import logging
from typing import Any

from optgesture.robot.config import ComfortConfig
from optgesture.spec import LoadedSpec
from optgesture.timing.comfort import comfort_of
from optgesture.timing.fit_step import FitStep
from optgesture.timing.levers import (
    Overrun,
    faster,
    pair,
    predicted_factor,
    smaller,
    stroke_bound,
)
from optgesture.timing.phases import Schedule

log = logging.getLogger(__name__)

#: The stroke is aimed at this share of its budget, so a prediction a little short still fits.
MARGIN = 0.95
#: A step is kept when its re-solve gains at least this share of the predicted gain [-].
EFFECTIVE = 0.25


def next_fit(  # 8 parameters: the failed attempt, the spec as given, the robot's defaults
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
    over = Overrun(head, bound, stroke, budget, k, law)
    if s.timing.profile == "human" and "faster" not in skip:
        step = faster(loaded, comfort, f.max_comfort, over)
        if step is not None:
            return step
    if s.object.keyframes is None and "smaller" not in skip:
        first = original.spec.object.size or gesture_size
        size = s.object.size or gesture_size
        return smaller(loaded, size, first, f.min_size, over)
    return None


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


def _budget_source(timing: Any) -> str:
    """Where the budget comes from, for people."""
    if timing.stroke_budget is not None:
        return "timing.stroke_budget"
    return f"'{timing.keyword}' to the end of the utterance"


def _value(v: Any) -> str:
    return pair(v) if isinstance(v, tuple) else f"{v:.4g}"
