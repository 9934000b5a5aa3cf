"""Solve, retime, verify; re-solve while what failed between knots can be tightened.

The optimizer constrains the knots; the path between them can swing a little further. When
the dense verification finds the hands too close, or a joint past its limit, between knots,
the NLP is re-solved from the previous solution with the matching margin widened (a parameter
or a bound: the same NLP, no rebuild). Every attempt is recorded in ``path.stats["attempts"]``.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import numpy as np

from optgesture.goals import GoalSet
from optgesture.legibility.cost import ImageTerm
from optgesture.optimize.avoid import avoid_collisions
from optgesture.optimize.sequential import plan_sequential
from optgesture.optimize.solve import JointPath, optimize
from optgesture.optimize.transitions import PhaseGuide
from optgesture.robot.model import Robot
from optgesture.spec import LoadedSpec
from optgesture.spec.schema import OptimizationSpec
from optgesture.stopwatch import stage
from optgesture.timing import TimedPath, retime
from optgesture.timing.phases import with_phases
from optgesture.verify import Report, verify

log = logging.getLogger(__name__)


MAX_ATTEMPTS = 3


def solve_with_retries(
    loaded: LoadedSpec,
    robot: Robot,
    goals: GoalSet,
    step: np.ndarray | None,
    image: ImageTerm | None = None,
    sight: Callable[[np.ndarray], tuple[dict, float]] | None = None,
    initial: np.ndarray | None = None,
    guide: PhaseGuide | None = None,
) -> tuple[JointPath, TimedPath, Report]:
    """Optimize, retime, verify; re-solve while what failed between knots can be tightened.

    The optimizer constrains the knots; the path between them (a C2 cubic through the knots)
    can swing a little further. When the dense verification finds the hands too close, or a
    joint past its limit, between knots, the NLP is re-solved from the previous solution with
    the matching margin widened (a parameter or a bound: the same NLP, no rebuild): the
    separation margin doubled, the limit margin grown by twice the overshoot. The third
    attempt also constrains the separation half-way between knots. Every attempt is recorded
    in ``path.stats["attempts"]``. ``initial`` (K, nv) [rad], if given, is the first attempt's
    initial guess instead of ``optimization.warm_start`` (not with the sequential planner,
    which holds the other arms at its initial guess). ``guide`` is the phases' guide
    (:mod:`optgesture.optimize.transitions`), or None.
    """
    opt = loaded.spec.optimization
    phases = loaded.spec.timing.phases
    midpoints = False
    attempts: list[dict] = []
    # the sequential planner holds the other arms at its initial guess: not a mere warm start
    given = initial is not None and opt.planner != "sequential"
    previous = np.asarray(initial, float) if given else None
    for attempt in range(1, MAX_ATTEMPTS + 1):
        avoid = opt.avoid_collisions and loaded.spec.verify.collisions != "off"
        if opt.planner == "sequential":
            with stage("avoidance"):  # the arms' solves count to "optimize"
                path = plan_sequential(
                    robot, goals, opt, step, midpoints, previous, avoid, image, phases, guide
                )
        else:
            path = optimize(
                robot,
                goals,
                opt,
                step_limit=step,
                midpoints=midpoints,
                initial=previous,
                image=image,
                phases=phases,
                guide=guide,
            )
            if avoid or sight is not None:
                with stage("avoidance"):
                    path = avoid_collisions(
                        robot,
                        goals,
                        opt,
                        path,
                        step_limit=step,
                        midpoints=midpoints,
                        image=image,
                        phases=phases,
                        pairs=None if avoid else np.zeros(0, int),
                        extra=sight,
                        guide=guide,
                    )
        timed, report = _retime_and_verify(loaded, robot, goals, path, opt, image)
        attempts.append(
            {
                "separation_margin": opt.separation_margin,
                "limit_margin": opt.limit_margin,
                "midpoints": midpoints,
                "iterations": path.stats["iterations"],
                "warm_start": path.stats.get("warm_start"),
                "solve_time": path.stats["solve_time"],
                "failed": [c.name for c in report.failures],
            }
        )
        failed = {c.name: c for c in report.failures}
        update: dict[str, float] = {}
        if "effector_distance" in failed:
            update["separation_margin"] = 2 * max(opt.separation_margin, 0.01)
            midpoints = midpoints or attempt == MAX_ATTEMPTS - 1
        if "position_limits" in failed:
            overshoot = -failed["position_limits"].value
            update["limit_margin"] = min(opt.limit_margin + 2 * overshoot + 0.01, 0.5)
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
    path.stats["attempts"] = attempts
    path.stats["total_iterations"] = sum(a["iterations"] for a in attempts)
    path.stats["total_solve_time"] = sum(a["solve_time"] for a in attempts)
    return path, timed, report


def _retime_and_verify(
    loaded: LoadedSpec,
    robot: Robot,
    goals: GoalSet,
    path: JointPath,
    opt: OptimizationSpec,
    image: ImageTerm | None = None,
) -> tuple[TimedPath, Report]:
    s = loaded.spec
    v, a = robot.velocity_limits, robot.acceleration_limits
    if s.timing.phases:
        kt = path.knot_of_tuple
        timed, _ = with_phases(
            path.angles,
            int(kt[0]),
            int(kt[-1]),
            v,
            a,
            s.timing.duration,
            s.timing.rate,
            s.timing.interpolation,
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
    report = verify(
        robot,
        timed.times,
        timed.positions,
        timed.velocities,
        timed.accelerations,
        goals,
        timed.knot_times[path.knot_of_tuple],
        position_tol_mm=s.verify.position_mm,
        orientation_tol_deg=s.verify.orientation_deg,
        min_effector_distance=dmin,
        requested_duration=None if s.timing.phases else s.timing.duration,
        rate=s.verify.rate,
        separation_target=dmin + opt.separation_margin,
        image_projectors=image.goal_projectors if image is not None and image.weight else None,
    )
    return timed, report
