"""The goal tuples: the samples grouped, ordered and oriented, checked against the arms' reach."""

from __future__ import annotations

from optgesture.errors import (
    SpecError,
    UnreachableTargetsError,
)
from optgesture.goals import GoalSet, build_goalset
from optgesture.goals.goalset import GoalError
from optgesture.pipeline.drawing import effector_sides, uses_strokes
from optgesture.robot.model import Robot
from optgesture.robot.reach import unreachable
from optgesture.shapes import (
    Samples,
)
from optgesture.shapes.placed import PlacedObject
from optgesture.spec import LoadedSpec

#: The YAML key of each :func:`~optgesture.goals.build_goalset` argument a GoalError names.
GOAL_KEYS = {
    "manual_tuples": "goals.tuples",
    "order": "goals.order",
    "points": "sampling.n",
    "grouping": "goals.grouping",
}


def make_goals(loaded: LoadedSpec, robot: Robot, obj: PlacedObject, samples: Samples) -> GoalSet:
    """Group, order and orient the goals; check the knots and the arms' reach.

    Raises:
        SpecError: on the key of what cannot be built (``goals.tuples``, ``goals.order``,
            ``sampling.n``, ``goals.grouping``, ``optimization.knots``).
        UnreachableTargetsError: targets out of the arms' reach (on ``object.centre`` or
            ``object.size``).

    """
    manual, order = _tuples_and_order(loaded, robot, len(samples))
    g, sag, opt = loaded.spec.goals, robot.config.sagittal, loaded.spec.optimization
    # [m] how far apart the optimization keeps the hands
    separation = opt.hand_distance(robot.config.min_effector_distance) + opt.separation_margin
    try:
        goals = build_goalset(
            samples,
            obj.T_base_object,
            robot.approach_axes,
            robot.n_effectors,
            effector_sides(robot),
            sag.point,
            sag.normal,
            grouping=g.grouping,
            manual_tuples=manual,
            order=order,
            separation=separation,
        )
    except GoalError as exc:
        key = GOAL_KEYS.get(exc.argument or "", "goals")
        raise SpecError(loaded.source, key, str(exc)) from None
    _check_knots(loaded, robot, goals)
    _check_reach(loaded, robot, goals)
    return goals


def _tuples_and_order(
    loaded: LoadedSpec, robot: Robot, count: int
) -> tuple[list[list[int]] | None, str | list[int]]:
    """The manual tuples and order: the spec's, or the knots in order (strokes, keyframes)."""
    g = loaded.spec.goals
    manual, order = g.tuples, g.order
    if uses_strokes(loaded) and (manual is not None or order != "auto"):
        technique = loaded.spec.technique
        key = "goals.tuples" if manual is not None else "goals.order"
        raise SpecError(
            loaded.source,
            key,
            f"depiction.technique {technique} draws its strokes in order, hand by hand; "
            "manual tuples and orders apply to the points and outline techniques",
        )
    if loaded.spec.object.keyframes is not None or uses_strokes(loaded):  # knots in order
        n = robot.n_effectors
        M = count // n
        return [[m * n + e for e in range(n)] for m in range(M)], list(range(M))
    return manual, order


def _check_knots(loaded: LoadedSpec, robot: Robot, goals: GoalSet) -> None:
    """At least two tuples, and no more than ``optimization.knots`` (SpecError)."""
    if goals.n_tuples < 2:  # a stroke goes from one tuple to the next (keyframes: >= 2)
        n = robot.n_effectors
        raise SpecError(
            loaded.source,
            "sampling.n",
            f"{n} points make a single {n}-tuple: a stroke needs at least 2; use N >= {2 * n}",
        )
    K = loaded.spec.optimization.knots
    if K is not None and K < goals.n_tuples:
        raise SpecError(
            loaded.source,
            "optimization.knots",
            f"{K} knots cannot carry {goals.n_tuples} goal tuples; use at least {goals.n_tuples}",
        )


def _check_reach(loaded: LoadedSpec, robot: Robot, goals: GoalSet) -> None:
    """Every target within the arms' reach (UnreachableTargetsError, listing the first 5)."""
    far = unreachable(robot, goals.positions)
    if not far:
        return
    listed = ", ".join(
        f"{t['end_effector']} #{t['tuple']} ({t['excess'] * 100:.0f} cm too far)" for t in far[:5]
    )
    more = f" and {len(far) - 5} more" if len(far) > 5 else ""
    raise UnreachableTargetsError(
        loaded.source,
        "object.centre" if loaded.spec.object.centre else "object.size",
        f"{len(far)} of {goals.positions[:, :, 0].size} targets are out of the arms' reach: "
        f"{listed}{more}",
        far,
    )
