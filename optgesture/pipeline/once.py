"""One solve of one spec: the scene, the optimizer's terms, retries, then the figures.

No degradation here (:mod:`optgesture.pipeline.solve` owns that): the scene is prepared
(:func:`~optgesture.pipeline.scene.prepare_scene`), the optimizer's extra terms are made from
it (:func:`optimizer_terms`), the path is solved, retimed and verified
(:func:`~optgesture.pipeline.retries.solve_with_retries`), and the schedule, the timing and
collision checks and the comfort, legibility and motion figures complete the report
(:func:`finish`).
"""

from __future__ import annotations

import logging

import numpy as np

from optgesture.legibility.fidelity import keyframe_path, shape_points
from optgesture.legibility.metrics import legibility_metrics
from optgesture.legibility.typical import Typical
from optgesture.nlp.solve import JointPath
from optgesture.pipeline.result import Result
from optgesture.pipeline.retries import Collisions, Problem, solve_with_retries
from optgesture.pipeline.scene import Scene, prepare_scene
from optgesture.pipeline.terms import Terms, optimizer_terms
from optgesture.spec import LoadedSpec
from optgesture.stopwatch import stage
from optgesture.timing import TimedPath
from optgesture.timing.comfort import comfort_metrics
from optgesture.timing.motion import motion_metrics
from optgesture.timing.phases import schedule
from optgesture.timing.smoothness import trajectory_jerk
from optgesture.verify import Report, stroke_interval, timing_checks, verify_collisions
from optgesture.verify.report import Metrics

log = logging.getLogger(__name__)


def solve_once(loaded: LoadedSpec, initial: np.ndarray | None = None) -> Result:
    """One solve of one spec: every stage, verification included (no degradation).

    Args:
        loaded: the spec.
        initial: (K, nv) the knots to start from [rad]; ignored (logged) when the knots'
            shape differs.

    """
    with stage("prepare"):
        scene = prepare_scene(loaded)
        terms = optimizer_terms(scene)
    robot = scene.robot
    if initial is not None and np.shape(initial) != (terms.knots, robot.nv):
        log.info(
            "%s: the initial guess is %s, not (%d, %d); not used",
            scene.loaded.name,
            np.shape(initial),
            terms.knots,
            robot.nv,
        )
        initial = None
    problem = Problem(scene.loaded, robot, scene.goals, terms, scene.samples.stops)
    path, timed, report, checked = solve_with_retries(problem, initial)
    return finish(scene, terms, path, timed, report, checked)


def finish(
    scene: Scene,
    terms: Terms,
    path: JointPath,
    timed: TimedPath,
    report: Report,
    checked: Collisions | None,
) -> Result:
    """The schedule, the timing and collision checks, the figures: the result.

    Args:
        scene: the prepared scene.
        terms: the optimizer's terms (comfort, drawn).
        path: the optimized knots.
        timed: the verified trajectory.
        report: its verification report.
        checked: its collision check, when the retries ran it already (else run here).

    """
    s, robot = scene.loaded.spec, scene.robot
    target_times = timed.knot_times[path.knot_of_tuple]
    with stage("legibility"):  # the schedule: what is said when
        plan = schedule(
            timed,
            stroke_interval(timed, path.knot_of_tuple),
            target_times,
            scene.speech,
            s.timing.stroke_budget,
        )
    metrics = _phase_figures(scene, terms, timed, report, plan.phases)
    checks = list(report.checks) + timing_checks(s.timing, plan, target_times, timed)
    if s.verify.collisions != "off":
        with stage("collisions"):  # unless solve_with_retries checked this trajectory already
            check, found = checked or verify_collisions(
                robot, timed.times, timed.positions, s.verify.collisions, s.verify.collision_rate
            )
        checks.append(check)
        metrics.update(found)
    with stage("legibility"):
        metrics.update(_figures(scene, timed, plan.stroke, (target_times, terms.drawn)))
    report = Report(tuple(checks), report.targets, metrics)
    log.info("%s: %s", scene.loaded.name, report.summary())
    return Result(
        scene.loaded,
        robot,
        scene.obj,
        scene.samples,
        scene.goals,
        path,
        timed,
        report,
        scene.audience,
        plan,
    )


def _phase_figures(
    scene: Scene, terms: Terms, timed: TimedPath, report: Report, phases: dict[str, float]
) -> Metrics:
    """The report's figures, with the phases' durations, the comfort shares and the view's."""
    robot = scene.robot
    metrics: Metrics = dict(report.metrics)
    metrics.update({f"{k}_s": v for k, v in phases.items()})
    metrics.update(
        comfort_metrics(
            timed.velocities,
            timed.accelerations,
            robot.velocity_limits,
            robot.acceleration_limits,
            terms.comfort,
        )
    )
    view = scene.view
    if view is not None:
        metrics.update(
            viewpoint_score=view.score, viewpoint_area=view.area, viewpoint_distinct=view.distinct
        )
        if isinstance(view, Typical):  # a stroke technique's view: the shape it reads nearest
            metrics["viewpoint_nearest"] = view.nearest
    return metrics


def _figures(
    scene: Scene,
    timed: TimedPath,
    stroke: tuple[float, float],
    drawing: tuple[np.ndarray, np.ndarray],
) -> Metrics:
    """The legibility and motion figures of the stroke (and the dimensionless jerk)."""
    s, obj, goals = scene.loaded.spec, scene.obj, scene.goals
    if s.object.keyframes is not None:  # a use gesture: its shape is the keyframes' path
        shape = keyframe_path(goals.positions)
    else:
        mode = "surface" if s.technique == "points" else "outline"
        shape = shape_points(obj.mesh, obj.T_base_object, mode, scene.audience.direction)
    out: Metrics = {}
    out.update(
        legibility_metrics(
            scene.robot,
            scene.audience,
            timed.times,
            timed.positions,
            stroke,
            shape,
            obj,
            scene.candidates,
            drawing,
        )
    )
    out["dimensionless_jerk"] = trajectory_jerk(timed)
    out.update(motion_metrics(scene.robot, timed, stroke, drawing))
    return out
