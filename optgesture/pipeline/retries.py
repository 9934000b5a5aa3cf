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
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from optgesture.errors import DurationError
from optgesture.goals import GoalSet
from optgesture.legibility.cost import ImageTerm
from optgesture.nlp.avoid import avoid_collisions
from optgesture.nlp.sequential import plan_sequential
from optgesture.nlp.solve import Features, JointPath, optimize
from optgesture.nlp.stats import Attempt
from optgesture.nlp.transitions import PhaseGuide
from optgesture.robot.model import Robot
from optgesture.spec import LoadedSpec
from optgesture.spec.schema import OptimizationSpec
from optgesture.stopwatch import stage
from optgesture.timing import TimedPath, retime
from optgesture.timing.comfort import comfort_of
from optgesture.timing.human import human_timing
from optgesture.timing.phases import stopping, with_phases
from optgesture.verify import Check, CheckName, Report, Tolerances, verify, verify_collisions
from optgesture.verify.report import Metrics

log = logging.getLogger(__name__)


MAX_ATTEMPTS = 3
#: A trajectory's collision check and its metrics, as :func:`verify_collisions` returns them.
Collisions = tuple[Check, Metrics]
#: [m] the least distance a re-solve keeps the convex proxies apart when their margin held a
#: target off (iCub's hands, whose hulls take in the fingers, 100 mm apart on its 0.10 m ball)
MIN_COLLISION_DISTANCE = 0.005


def solve_with_retries(
    loaded: LoadedSpec,
    robot: Robot,
    goals: GoalSet,
    step: np.ndarray | None,
    image: ImageTerm | None = None,
    sight: Callable[[np.ndarray], tuple[dict[Any, Any], float]] | None = None,
    initial: np.ndarray | None = None,
    stops: tuple[int, ...] = (),
    guide: PhaseGuide | None = None,
    drawing: np.ndarray | None = None,
) -> tuple[JointPath, TimedPath, Report, Collisions | None]:
    """Optimize, retime, verify; re-solve while what failed between knots can be tightened.

    The optimizer constrains the knots; the path between them (a C2 cubic through the knots)
    can swing a little further. When the dense verification finds the hands too close, or a
    joint past its limit, between knots, the NLP is re-solved from the previous solution with
    the matching margin widened (a parameter or a bound: the same NLP, no rebuild): the
    separation margin doubled, the limit margin grown by twice the overshoot. The third
    attempt also constrains the separation half-way between knots. A free target missed after
    the collision avoidance moved the knots (and no collision found) is re-solved with the
    convex proxies' distance a third (at least ``MIN_COLLISION_DISTANCE``): the proxies are
    hulls around the meshes, which the verification checks. Every attempt is recorded
    in ``path.stats.attempts``. ``initial`` (K, nv) [rad], if given, is the first attempt's
    initial guess instead of ``optimization.warm_start`` (not with the sequential planner,
    which holds the other arms at its initial guess). ``stops`` are the tuples at which the
    hands stop (a traced contour's corners, see :func:`optgesture.timing.phases.with_phases`).
    ``guide`` is the phases' guide (:mod:`optgesture.nlp.transitions`), or None.
    ``drawing`` (M, n): whether each hand draws at each tuple (the human profile's pace
    follows the hands that draw), or None.

    Returns:
        The path, the trajectory, its verification, and the trajectory's collision check
        (:func:`optgesture.verify.verify_collisions`) when it was run here (with ``stops``:
        see :func:`_unless_stops_collide`), else None.

    """
    opt = loaded.spec.optimization
    phases = loaded.spec.timing.phases
    midpoints = False
    attempts: list[Attempt] = []
    # the sequential planner holds the other arms at its initial guess: not a mere warm start
    given = initial is not None and opt.planner != "sequential"
    previous = np.asarray(initial, float) if given else None
    for attempt in range(1, MAX_ATTEMPTS + 1):
        avoid = opt.avoid_collisions and loaded.spec.verify.collisions != "off"
        features = Features(step, midpoints, image, phases, guide)
        if opt.planner == "sequential":
            with stage("avoidance"):  # the arms' solves count to "optimize"
                path = plan_sequential(robot, goals, opt, features, previous, avoid)
        else:
            path = optimize(robot, goals, opt, features, initial=previous)
            if avoid or sight is not None:
                with stage("avoidance"):
                    pairs = None if avoid else np.zeros(0, int)
                    path = avoid_collisions(robot, goals, opt, path, features, None, pairs, sight)
        timed, report = _retime_and_verify(loaded, robot, goals, path, opt, image, stops, drawing)
        attempts.append(
            Attempt(
                separation_margin=opt.separation_margin,
                limit_margin=opt.limit_margin,
                collision_distance=opt.collision_distance,
                midpoints=midpoints,
                iterations=path.stats.iterations,
                warm_start=path.stats.warm_start,
                solve_time=path.stats.solve_time,
                failed=tuple(str(c.name) for c in report.failures),
            )
        )
        failed = {c.name: c for c in report.failures}
        update: dict[str, float] = {}
        if CheckName.EFFECTOR_DISTANCE in failed:
            update["separation_margin"] = 2 * max(opt.separation_margin, 0.01)
            midpoints = midpoints or attempt == MAX_ATTEMPTS - 1
        if CheckName.POSITION_LIMITS in failed:
            overshoot = -failed[CheckName.POSITION_LIMITS].value
            update["limit_margin"] = min(opt.limit_margin + 2 * overshoot + 0.01, 0.5)
        if (
            "position_tracking" in failed
            and "collisions" not in failed
            and path.stats.avoidance is not None
            and path.stats.avoidance.iterations > 0
            and opt.collision_distance > MIN_COLLISION_DISTANCE
        ):  # the convex proxies' margin held a target off; the meshes judge the collisions
            update["collision_distance"] = max(opt.collision_distance / 3, MIN_COLLISION_DISTANCE)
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
    if stops and loaded.spec.verify.collisions != "off":
        with stage("collisions"):
            path, timed, report, collisions = _unless_stops_collide(
                loaded, robot, goals, path, opt, image, timed, report, drawing
            )
    path = replace(path, stats=replace(path.stats, attempts=tuple(attempts)))
    return path, timed, report, collisions


def _retime_and_verify(
    loaded: LoadedSpec,
    robot: Robot,
    goals: GoalSet,
    path: JointPath,
    opt: OptimizationSpec,
    image: ImageTerm | None = None,
    stops: tuple[int, ...] = (),
    drawing: np.ndarray | None = None,
) -> tuple[TimedPath, Report]:
    s = loaded.spec
    v, a = robot.velocity_limits, robot.acceleration_limits
    kt = path.knot_of_tuple
    held = tuple(int(kt[m]) for m in stops)
    if s.timing.profile == "human":
        timed = _human(loaded, robot, path, held, drawing)
    elif s.timing.phases:
        timed, _ = with_phases(
            path.angles,
            int(kt[0]),
            int(kt[-1]),
            v,
            a,
            s.timing.duration,
            s.timing.rate,
            s.timing.interpolation,
            held,
        )
    elif held:
        timed = stopping(
            path.angles, held, v, a, s.timing.duration, s.timing.rate, s.timing.interpolation
        )
    else:
        timed = retime(
            path.angles,
            v,
            a,
            duration=s.timing.duration,
            rate=s.timing.rate,
            interpolation=s.timing.interpolation,
        )
    dmin = s.optimization.hand_distance(robot.config.min_effector_distance)
    tolerances = Tolerances(
        position_mm=s.verify.position_mm,
        orientation_deg=s.verify.orientation_deg,
        min_effector_distance=dmin,
        requested_duration=None if s.timing.phases else s.timing.duration,
        rate=s.verify.rate,
        separation_target=dmin + opt.separation_margin,
    )
    report = verify(
        robot,
        timed,
        goals,
        timed.knot_times[path.knot_of_tuple],
        tolerances,
        image.goal_projectors if image is not None and image.weight else None,
    )
    return timed, report


def _human(
    loaded: LoadedSpec,
    robot: Robot,
    path: JointPath,
    held: tuple[int, ...],
    drawing: np.ndarray | None,
) -> TimedPath:
    """The path timed by the human profile within the comfort limits.

    Args:
        loaded: the spec.
        robot: the robot.
        path: the optimized knots.
        held: the stroke knots where the hands stop.
        drawing: (M, n) whether each hand draws at each tuple, or None (all draw).

    Raises:
        DurationError: ``timing.duration`` is shorter than the profile can do (the spec's
            file named).

    """
    s = loaded.spec
    cv, ca = comfort_of(s.timing, robot.config.comfort)
    X, kt = path.angles, path.knot_of_tuple
    first, last = (int(kt[0]), int(kt[-1])) if s.timing.phases else (0, len(X) - 1)
    knots_drawing = None
    if drawing is not None:  # per knot; a phase's knots (not read) draw
        knots_drawing = np.ones((len(X), robot.n_effectors), bool)
        knots_drawing[kt] = drawing
    try:
        timed, _ = human_timing(
            X,
            first,
            last,
            held,
            cv * robot.velocity_limits,
            ca * robot.acceleration_limits,
            robot.effector_positions,
            knots_drawing,
            s.timing.duration,
            s.timing.rate,
            s.timing.interpolation,
        )
    except DurationError as exc:
        raise DurationError(loaded.source, exc.key, exc.reason, exc.shortest) from None
    return timed


def _unless_stops_collide(
    loaded: LoadedSpec,
    robot: Robot,
    goals: GoalSet,
    path: JointPath,
    opt: OptimizationSpec,
    image: ImageTerm | None,
    timed: TimedPath,
    report: Report,
    drawing: np.ndarray | None = None,
) -> tuple[JointPath, TimedPath, Report, Collisions]:
    """The stroke timed with its corner stops, unless they collide and the one-piece path not.

    Each piece between corner stops is a spline of its own, a little off the path that the
    collision avoidance kept clear; when the pieces collide (NAO's hands, one after the other
    at a small box), the path is timed in one piece, as the avoidance saw it. The collision
    check of the trajectory returned comes with it (the pipeline does not run it again), and
    the path, its statistics saying when the stops were dropped.
    """
    v = loaded.spec.verify
    checked = verify_collisions(robot, timed.times, timed.positions, v.collisions, v.collision_rate)
    if checked[0].passed:
        return path, timed, report, checked
    smooth, smooth_report = _retime_and_verify(
        loaded, robot, goals, path, opt, image, drawing=drawing
    )
    again = verify_collisions(robot, smooth.times, smooth.positions, v.collisions, v.collision_rate)
    if not again[0].passed:
        return path, timed, report, checked
    log.info("%s: the corner stops' pieces collide; the stroke is timed without them", loaded.name)
    path = replace(path, stats=replace(path.stats, corner_stops_dropped=True))
    return path, smooth, smooth_report, again
