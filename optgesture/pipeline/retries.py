"""Solve, retime, verify; re-solve while what failed between knots can be tightened.

The optimizer constrains the knots; the path between them can swing a little further. When
the dense verification finds the hands too close, or a joint past its limit, between knots,
the NLP is re-solved from the previous solution with the matching margin widened (a parameter
or a bound: the same NLP, no rebuild); when the collision avoidance held a target off, with
the convex proxies closer (the meshes are verified). Every attempt is recorded in
``path.stats.attempts``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np

from optgesture.goals import GoalSet
from optgesture.nlp.avoid import avoid_collisions
from optgesture.nlp.sequential import plan_sequential
from optgesture.nlp.solve import Features, JointPath, optimize
from optgesture.nlp.stats import Attempt
from optgesture.pipeline.retime import timed_path
from optgesture.pipeline.terms import Terms
from optgesture.robot.model import Robot
from optgesture.spec import LoadedSpec
from optgesture.spec.optimization import OptimizationSpec
from optgesture.stopwatch import stage
from optgesture.timing import TimedPath
from optgesture.verify import Check, CheckName, Report, Tolerances, verify, verify_collisions
from optgesture.verify.report import Metrics

log = logging.getLogger(__name__)


MAX_ATTEMPTS = 3
#: A trajectory's collision check and its metrics, as :func:`verify_collisions` returns them.
Collisions = tuple[Check, Metrics]
#: [m] the least distance a re-solve keeps the convex proxies apart when their margin held a
#: target off (iCub's hands, whose hulls take in the fingers, 100 mm apart on its 0.10 m ball)
MIN_COLLISION_DISTANCE = 0.005


@dataclass(frozen=True)
class Problem:
    """What every attempt solves.

    Attributes:
        loaded: the spec.
        robot: the robot.
        goals: the goal tuples.
        terms: the optimizer's terms beyond the goals (:mod:`optgesture.pipeline.terms`).
        stops: the tuples at which the hands stop (a traced contour's corners, see
            :func:`optgesture.timing.phases.with_phases`).

    """

    loaded: LoadedSpec
    robot: Robot
    goals: GoalSet
    terms: Terms
    stops: tuple[int, ...] = ()


def solve_with_retries(
    problem: Problem, initial: np.ndarray | None = None
) -> tuple[JointPath, TimedPath, Report, Collisions | None]:
    """Optimize, retime, verify; re-solve while what failed between knots can be tightened.

    See the module's docstring; :func:`_widened` says what each failure widens: the
    separation margin doubled, the limit margin grown by twice the overshoot, the convex
    proxies' distance a third (at least ``MIN_COLLISION_DISTANCE``); the third attempt also
    keeps the hands apart half-way between knots.

    Args:
        problem: what to solve.
        initial: (K, nv) the first attempt's initial guess instead of
            ``optimization.warm_start`` [rad] (not with the sequential planner, which holds
            the other arms at its initial guess).

    Returns:
        The path, the trajectory, its verification, and the trajectory's collision check
        (:func:`optgesture.verify.verify_collisions`) when it was run here (with stops: see
        :func:`_unless_stops_collide`), else None.

    """
    loaded = problem.loaded
    opt = loaded.spec.optimization
    midpoints = False
    attempts: list[Attempt] = []
    # the sequential planner holds the other arms at its initial guess: not a mere warm start
    given = initial is not None and opt.planner != "sequential"
    previous = np.asarray(initial, float) if given else None
    for attempt in range(1, MAX_ATTEMPTS + 1):
        path = _solve(problem, opt, midpoints, previous)
        timed = timed_path(loaded, problem.robot, path, problem.stops, problem.terms.drawn)
        report = _verified(problem, path, timed, opt)
        attempts.append(_attempt(opt, midpoints, path, report))
        failed = {c.name: c for c in report.failures}
        update = _widened(opt, failed, path)
        if CheckName.EFFECTOR_DISTANCE in failed:
            midpoints = midpoints or attempt == MAX_ATTEMPTS - 1
        if not update or attempt == MAX_ATTEMPTS:
            break
        log.info(
            "%s: %s between knots; re-solving (attempt %d)",
            loaded.name,
            ", ".join(sorted(failed)),
            attempt + 1,
        )
        opt = opt.model_copy(update=update)
        previous = path.angles
    collisions = None
    if problem.stops and loaded.spec.verify.collisions != "off":
        with stage("collisions"):
            path, timed, report, collisions = _unless_stops_collide(
                problem, path, opt, timed, report
            )
    path = replace(path, stats=replace(path.stats, attempts=tuple(attempts)))
    return path, timed, report, collisions


def _solve(
    problem: Problem, opt: OptimizationSpec, midpoints: bool, previous: np.ndarray | None
) -> JointPath:
    """One attempt's path: the joint NLP (then the collision avoidance), or arm after arm."""
    loaded, robot, goals, t = problem.loaded, problem.robot, problem.goals, problem.terms
    avoid = opt.avoid_collisions and loaded.spec.verify.collisions != "off"
    features = Features(t.step, midpoints, t.image, loaded.spec.timing.phases, t.guide)
    if opt.planner == "sequential":
        with stage("avoidance"):  # the arms' solves count to "optimize"
            return plan_sequential(robot, goals, opt, features, previous, avoid)
    path = optimize(robot, goals, opt, features, initial=previous)
    if avoid or t.sight is not None:
        with stage("avoidance"):
            pairs = None if avoid else np.zeros(0, int)
            path = avoid_collisions(robot, goals, opt, path, features, None, pairs, t.sight)
    return path


def _attempt(opt: OptimizationSpec, midpoints: bool, path: JointPath, report: Report) -> Attempt:
    """The record of one attempt: its margins, its Ipopt work, what failed."""
    return Attempt(
        separation_margin=opt.separation_margin,
        limit_margin=opt.limit_margin,
        collision_distance=opt.collision_distance,
        midpoints=midpoints,
        iterations=path.stats.iterations,
        warm_start=path.stats.warm_start,
        solve_time=path.stats.solve_time,
        failed=tuple(str(c.name) for c in report.failures),
    )


def _widened(
    opt: OptimizationSpec, failed: dict[CheckName, Check], path: JointPath
) -> dict[str, float]:
    """The settings the next attempt widens for what failed ({}: nothing to widen)."""
    update: dict[str, float] = {}
    if CheckName.EFFECTOR_DISTANCE in failed:
        update["separation_margin"] = 2 * max(opt.separation_margin, 0.01)
    if CheckName.POSITION_LIMITS in failed:
        overshoot = -failed[CheckName.POSITION_LIMITS].value
        update["limit_margin"] = min(opt.limit_margin + 2 * overshoot + 0.01, 0.5)
    avoidance = path.stats.avoidance
    if (
        CheckName.POSITION_TRACKING in failed
        and CheckName.COLLISIONS not in failed
        and avoidance is not None
        and avoidance.iterations > 0
        and opt.collision_distance > MIN_COLLISION_DISTANCE
    ):  # the convex proxies' margin held a target off; the meshes judge the collisions
        update["collision_distance"] = max(opt.collision_distance / 3, MIN_COLLISION_DISTANCE)
    return update


def _verified(problem: Problem, path: JointPath, timed: TimedPath, opt: OptimizationSpec) -> Report:
    """The trajectory verified against the spec's tolerances (:func:`optgesture.verify.verify`).

    The goals of a tuple closer together than the separation this attempt planned for (the
    spec's minimum distance plus ``opt``'s margin) are constrained (see
    :mod:`optgesture.verify.tracking`).
    """
    s, robot, image = problem.loaded.spec, problem.robot, problem.terms.image
    dmin = s.optimization.hand_distance(robot.config.min_effector_distance)
    tolerances = Tolerances(
        position_mm=s.verify.position_mm,
        orientation_deg=s.verify.orientation_deg,
        min_effector_distance=dmin,
        requested_duration=None if s.timing.phases else s.timing.duration,
        rate=s.verify.rate,
        separation_target=dmin + opt.separation_margin,
    )
    return verify(
        robot,
        timed,
        problem.goals,
        timed.knot_times[path.knot_of_tuple],
        tolerances,
        image.goal_projectors if image is not None and image.weight else None,
    )


def _unless_stops_collide(
    problem: Problem, path: JointPath, opt: OptimizationSpec, timed: TimedPath, report: Report
) -> tuple[JointPath, TimedPath, Report, Collisions]:
    """The stroke timed with its corner stops, unless they collide and the one-piece path not.

    Each piece between corner stops is a spline of its own, a little off the path that the
    collision avoidance kept clear; when the pieces collide (NAO's hands, one after the other
    at a small box), the path is timed in one piece, as the avoidance saw it. The collision
    check of the trajectory returned comes with it (the pipeline does not run it again), and
    the path, its statistics saying when the stops were dropped.
    """
    loaded, robot = problem.loaded, problem.robot
    v = loaded.spec.verify
    checked = verify_collisions(robot, timed.times, timed.positions, v.collisions, v.collision_rate)
    if checked[0].passed:
        return path, timed, report, checked
    smooth = timed_path(loaded, robot, path, (), problem.terms.drawn)
    smooth_report = _verified(problem, path, smooth, opt)
    again = verify_collisions(robot, smooth.times, smooth.positions, v.collisions, v.collision_rate)
    if not again[0].passed:
        return path, timed, report, checked
    log.info("%s: the corner stops' pieces collide; the stroke is timed without them", loaded.name)
    path = replace(path, stats=replace(path.stats, corner_stops_dropped=True))
    return path, smooth, smooth_report, again
