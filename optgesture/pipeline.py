"""From a gesture spec to a verified, timed trajectory: the stages composed in order.

spec -> robot + object -> samples -> goal tuples -> joint path (Ipopt) -> timed path (TOPP-RA)
-> verification report. Each stage is a function of the previous stages' values; errors in the
spec's content are re-raised as :class:`SpecError` naming the file and the YAML key.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from optgesture.degrade import Body, classify, next_step, with_steps
from optgesture.errors import SolveError, SpecError, UnreachableTargetsError
from optgesture.goals import GoalSet
from optgesture.legibility.candidates import shape_candidates
from optgesture.legibility.cost import image_term
from optgesture.legibility.fidelity import keyframe_path, shape_points
from optgesture.legibility.metrics import legibility_metrics
from optgesture.legibility.occlusion import sight_rows
from optgesture.legibility.stages import audience_of, orient_object, resolve_view, view_direction
from optgesture.legibility.typical import Typical
from optgesture.legibility.viewers import Audience
from optgesture.nlp.solve import JointPath, knot_layout
from optgesture.nlp.stats import SolveStats
from optgesture.nlp.transitions import phase_guide
from optgesture.prepare import (
    PlacedObject,
    effector_sides,
    make_goals,
    mirror_plane,
    place_object,
    resolve_robot,
    sample_object,
    speech_of,
)
from optgesture.retries import solve_with_retries
from optgesture.robot.dynamics import up_in_base
from optgesture.robot.model import Robot
from optgesture.robot.reach import arm_reach
from optgesture.shapes import Samples
from optgesture.spec import LoadedSpec, load_spec, spec_from_dict
from optgesture.stopwatch import recording, stage
from optgesture.timing import TimedPath
from optgesture.timing.checks import stroke_interval, timing_checks
from optgesture.timing.comfort import comfort_metrics, comfort_of
from optgesture.timing.fit import FitStep, measured, next_fit
from optgesture.timing.motion import motion_metrics
from optgesture.timing.phases import Schedule, schedule
from optgesture.timing.smoothness import trajectory_jerk
from optgesture.verify import Report, verify_collisions

log = logging.getLogger(__name__)

__all__ = [
    "PlacedObject",
    "Result",
    "effector_sides",
    "make_goals",
    "mirror_plane",
    "place_object",
    "resolve_robot",
    "sample_object",
    "solve",
    "speech_of",
]


@dataclass(frozen=True)
class Result:
    """Everything a solve produced.

    Attributes:
        loaded: the spec as loaded.
        robot: the robot.
        obj: the placed object.
        samples: the sampled points (object frame).
        goals: the ordered goal tuples (base frame).
        path: the optimized joint path at the knots.
        timed: the retimed trajectory.
        report: the verification report.
        audience: the viewers.
        schedule: the phases and sync points (times in the trajectory).
        degradation: the degradation steps taken, in order (``optgesture.degrade``): step,
            failure, why, key, from, to. ``loaded`` is the spec as finally solved;
            ``path.stats`` counts the final solve, and ``discarded_iterations`` and
            ``discarded_solve_time`` [s] the Ipopt work of the attempts degradation replaced.
        fit: the fitting steps taken over the stroke budget, in order, before any
            degradation (:mod:`optgesture.timing.fit`): lever, key, before, after, the
            stroke's duration before and after [s], the budget [s], why.
        stage_times: wall time per stage [s] (:mod:`optgesture.stopwatch`), over every
            attempt, degraded ones included.

    """

    loaded: LoadedSpec
    robot: Robot
    obj: PlacedObject
    samples: Samples
    goals: GoalSet
    path: JointPath
    timed: TimedPath
    report: Report
    audience: Audience | None = None
    schedule: Schedule | None = None
    degradation: list[dict] = field(default_factory=list)
    fit: tuple[FitStep, ...] = ()
    stage_times: dict[str, float] = field(default_factory=dict)

    @property
    def verified(self) -> bool:
        """True when the trajectory passed every verification check."""
        return self.report.passed

    @property
    def target_times(self) -> np.ndarray:
        """(M,) time at which each goal tuple is reached [s]."""
        return self.timed.knot_times[self.path.knot_of_tuple]


def solve(
    spec: LoadedSpec | str | Path | Mapping[str, Any], initial: np.ndarray | None = None
) -> Result:
    """Solve a gesture problem: optimize, retime and verify.

    Args:
        spec: a loaded spec, the path of a spec file, or a spec as a mapping (as parsed from
            YAML; its relative paths start from the current folder, errors name ``<spec>``).
        initial: (K, nv) joint angles at the knots to start the optimization from, overriding
            ``optimization.warm_start`` [rad] (a batch passes a similar problem's solution,
            :mod:`optgesture.batch.warm`); ignored where the knots' shape differs (after a
            degradation step, say). The result's ``path.stats.warm_start`` says ``given``
            where it was used.

    Returns:
        The result; check ``result.verified`` before using the trajectory.

    When the shape cannot be traced (out of reach, over the stroke budget, past the limits),
    the spec's ``degradation`` policy traces less of it and tries again
    (:mod:`optgesture.degrade`); ``result.degradation`` lists the steps and why.

    Raises:
        SpecError: the spec is invalid (file and key named), or its targets are out of reach
            even after degrading.
        SolveError: the optimization did not converge, even after degrading.

    """
    with recording() as times:
        result = _solve(spec, initial)
    result.stage_times.update(times)
    return result


def _solve(spec: LoadedSpec | str | Path | Mapping[str, Any], initial: np.ndarray | None) -> Result:
    """:func:`solve` (see there), in a recording of its stages' times."""
    with stage("prepare"):
        if isinstance(spec, LoadedSpec):
            loaded = spec
        elif isinstance(spec, Mapping):
            loaded = spec_from_dict(dict(spec))
        elif isinstance(spec, str | Path):
            loaded = load_spec(spec)
        else:
            raise TypeError(
                f"spec must be a LoadedSpec, a spec file's path or a mapping, not "
                f"{type(spec).__name__}"
            )
    original, steps, fits = loaded, [], []
    fitting = False  # whether the last change was a fitting step (its stroke to measure)
    before = loaded  # the spec before the last change (a fitting step without gain is undone)
    discarded = {"iterations": 0, "solve_time": 0.0}  # the Ipopt work of degraded attempts
    last: tuple[Result, dict] | Exception | None = None  # the attempt before this one
    while True:
        try:
            result = _solve_once(loaded, initial)
        except (UnreachableTargetsError, SolveError) as exc:  # (before SpecError: a subclass)
            last = exc
            _count(discarded, getattr(exc, "stats", None))
            kind = "workspace" if isinstance(exc, UnreachableTargetsError) else "limits"
            step = _degrade(loaded, original, kind, str(exc))
            if step is None:
                final = with_steps(exc, steps)
                if final is exc:
                    raise
                raise final from exc
        except SpecError as exc:
            if not (fitting and fits) and not steps:
                raise
            # a degraded (or fitted) spec its technique cannot draw (a smaller contour than the
            # hands' separation allows): degrading ends with the attempt before it
            key = fits[-1].key if fitting else steps[-1]["key"]
            log.info("degradation stops: %s cannot be drawn: %s", key, exc)
            (fits if fitting else steps).pop()
            if isinstance(last, Exception):
                raise with_steps(last, steps) from last
            assert last is not None
            result, discarded = last
            break
        else:
            if fitting:
                fits[-1] = measured(fits[-1], result.schedule)
                if not fits[-1].kept and isinstance(last, tuple):
                    # undone: go on from the attempt before it, counting this one's work
                    undone = result.path.stats
                    (result, discarded), loaded = last, before
                    _count(discarded, undone)
            failed = [c.name for c in result.report.failures]
            if result.verified or "keyword_sync" in failed:
                break
            kind = classify(failed)
            fit = None
            if kind == "budget" and not steps and result.schedule is not None:
                fit = next_fit(
                    loaded,
                    original,
                    result.schedule,
                    result.report.metrics,
                    result.robot.config.comfort,
                    result.robot.config.gesture_space.size,
                    len(fits),
                    frozenset(f.lever for f in fits if not f.kept),
                )
            step = fit or _degrade(loaded, original, kind, result.report.summary())
            if step is None:
                break
            last = (result, dict(discarded))
            _count(discarded, result.path.stats)
        before, loaded, fitting = loaded, step[0], isinstance(step[1], FitStep)
        (fits if fitting else steps).append(step[1])
    stats = dataclasses.replace(
        result.path.stats,
        discarded_iterations=discarded["iterations"],
        discarded_solve_time=discarded["solve_time"],
    )
    path = dataclasses.replace(result.path, stats=stats)
    result = dataclasses.replace(result, fit=tuple(fits), path=path)
    result.degradation.extend(steps)
    return result


def _count(total: dict, stats: SolveStats | None) -> None:
    """Add a solve's Ipopt iterations and time [s] (all its attempts) to a running total."""
    if stats is not None:
        total["iterations"] += stats.total_iterations
        total["solve_time"] += stats.total_solve_time


def _degrade(loaded: LoadedSpec, original: LoadedSpec, kind: str, why: str):
    """The next degradation step (:func:`optgesture.degrade.next_step`), or None."""
    robot = resolve_robot(loaded)
    shoulders, _ = arm_reach(robot)
    body = Body(
        tuple(shoulders.mean(axis=0)), tuple(up_in_base(robot)), robot.config.gesture_space.centre
    )
    return next_step(
        loaded,
        original,
        kind,
        why.splitlines()[0],
        robot.n_effectors,
        robot.config.gesture_space.size,
        body,
    )


def _solve_once(loaded: LoadedSpec, initial: np.ndarray | None = None) -> Result:
    """One solve of one spec: every stage, verification included (no degradation)."""
    with stage("prepare"):
        s = loaded.spec
        speech = speech_of(loaded)
        robot = resolve_robot(loaded)
        obj = place_object(loaded, robot)
        audience = audience_of(loaded, robot, obj)
        obj, view = orient_object(loaded, obj, audience)
        loaded = resolve_view(loaded, obj, audience)  # the output names what was chosen
        s = loaded.spec
        samples = sample_object(loaded, obj, robot)
        goals = make_goals(loaded, robot, obj, samples)  # also checks the knots against the tuples
        candidates = None if s.object.keyframes is not None else shape_candidates(loaded, obj)
        K = s.optimization.knots or goals.n_tuples  # the stroke's
        comfort = comfort_of(s.timing, robot.config.comfort)
        drawn = samples.drawn(goals.indices)  # whether each hand draws at each tuple
        step = None
        if s.timing.duration is not None:
            step = robot.velocity_limits * comfort[0] * s.timing.duration / max(K - 1, 1)
        K_all, _, kt = knot_layout(s.optimization, goals.n_tuples, s.timing.phases)
        image = None
        leg = s.legibility
        if leg.weight > 0 or leg.chord_weight > 0:
            image = image_term(
                audience,
                goals.positions,
                np.array(kt),
                K_all,
                leg.weight * s.optimization.weights.position,
                leg.chord_weight,
                depth_only=True,
            )
        sight = None
        if leg.visibility:  # keep the hands' lines of sight clear at the stroke's knots
            stroke_knots = np.arange(kt[0], kt[-1] + 1)

            def sight(X: np.ndarray) -> tuple[dict, float]:
                rows, worst, _ = sight_rows(robot, audience, X, stroke_knots)
                return rows, worst

        guide = None
        if s.timing.phases and s.optimization.phase_knots and s.optimization.weights.phase_path:
            guide = phase_guide(
                robot.effector_positions(robot.rest[None])[0],
                goals.positions,
                None if s.object.keyframes is not None else obj.mesh,
                obj.T_base_object,
                view_direction(loaded, robot, obj),
                s.optimization.phase_knots,
                s.optimization.weights.phase_path,
            )

    if initial is not None and np.shape(initial) != (K_all, robot.nv):
        log.info(
            "%s: the initial guess is %s, not (%d, %d); not used",
            loaded.name,
            np.shape(initial),
            K_all,
            robot.nv,
        )
        initial = None
    path, timed, report, checked = solve_with_retries(
        loaded,
        robot,
        goals,
        step,
        image,
        sight,
        initial,
        samples.stops,
        guide,
        drawn,
    )
    target_times = timed.knot_times[path.knot_of_tuple]
    with stage("legibility"):  # the schedule: what is said when
        plan = schedule(
            timed,
            stroke_interval(timed, path.knot_of_tuple),
            target_times,
            speech,
            s.timing.stroke_budget,
        )
    metrics = dict(report.metrics)
    metrics.update({f"{k}_s": v for k, v in plan.phases.items()})
    metrics.update(
        comfort_metrics(
            timed.velocities,
            timed.accelerations,
            robot.velocity_limits,
            robot.acceleration_limits,
            comfort,
        )
    )
    if view is not None:
        metrics.update(
            viewpoint_score=view.score, viewpoint_area=view.area, viewpoint_distinct=view.distinct
        )
        if isinstance(view, Typical):  # a stroke technique's view: the shape it reads nearest
            metrics["viewpoint_nearest"] = view.nearest
    checks = list(report.checks) + timing_checks(s.timing, plan, target_times, timed)
    if s.verify.collisions != "off":
        with stage("collisions"):  # unless solve_with_retries checked this trajectory already
            check, found = checked or verify_collisions(
                robot, timed.times, timed.positions, s.verify.collisions, s.verify.collision_rate
            )
        checks.append(check)
        metrics.update(found)
    with stage("legibility"):
        if s.object.keyframes is not None:  # a use gesture: its shape is the keyframes' path
            shape = keyframe_path(goals.positions)
        else:
            mode = "surface" if s.technique == "points" else "outline"
            shape = shape_points(obj.mesh, obj.T_base_object, mode, audience.direction)
        metrics.update(
            legibility_metrics(
                robot,
                audience,
                timed.times,
                timed.positions,
                plan.stroke,
                shape,
                obj,
                candidates,
                (target_times, drawn),
            )
        )
        metrics["dimensionless_jerk"] = trajectory_jerk(timed)
        metrics.update(motion_metrics(robot, timed, plan.stroke, (target_times, drawn)))
    report = Report(tuple(checks), report.targets, metrics)
    log.info("%s: %s", loaded.name, report.summary())
    return Result(loaded, robot, obj, samples, goals, path, timed, report, audience, plan)
