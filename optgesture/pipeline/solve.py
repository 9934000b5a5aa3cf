"""From a gesture spec to a verified, timed trajectory, degrading or fitting until it is.

spec -> scene (robot, object, audience, samples or strokes, goal tuples) -> joint path
(Ipopt) -> timed path -> verification report: one attempt is
:func:`~optgesture.pipeline.once.solve_once`. When it fails only on the stroke budget, the
stroke is fitted to the speech (:mod:`optgesture.timing.fit`); when the shape cannot be
traced (out of reach, past the limits), the spec's degradation policy traces less of it
(:mod:`optgesture.pipeline.degrade`), and the attempt is made again.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Mapping
from pathlib import Path
from typing import Any, cast

import numpy as np

from optgesture.errors import SolveError, SolverStatistics, SpecError, UnreachableTargetsError
from optgesture.pipeline.degrade import Body, classify, next_step, with_steps
from optgesture.pipeline.objects import resolve_robot
from optgesture.pipeline.once import solve_once
from optgesture.pipeline.result import Result
from optgesture.robot.dynamics import up_in_base
from optgesture.robot.reach import arm_reach
from optgesture.spec import LoadedSpec, load_spec, spec_from_dict
from optgesture.stopwatch import recording, stage
from optgesture.timing.fit import measured, next_fit
from optgesture.timing.fit_step import FitStep
from optgesture.verify import CheckName

log = logging.getLogger(__name__)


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
    (:mod:`optgesture.pipeline.degrade`); ``result.degradation`` lists the steps and why.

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
        run = _Run(_loaded(spec))
    while True:
        try:
            result = solve_once(run.loaded, initial)
        except (UnreachableTargetsError, SolveError) as exc:  # (before SpecError: a subclass)
            step = run.failed(exc)
        except SpecError as exc:
            result = run.undrawable(exc)
            break
        else:
            result, after = run.solved(result)
            if after is None:
                break
            step = after
        run.take(step)
    return run.finish(result)


def _loaded(spec: LoadedSpec | str | Path | Mapping[str, Any]) -> LoadedSpec:
    """The spec loaded (a file's path, a mapping, or a loaded spec as it is)."""
    if isinstance(spec, LoadedSpec):
        return spec
    if isinstance(spec, Mapping):
        return spec_from_dict(dict(spec))
    if isinstance(spec, str | Path):
        return load_spec(spec)
    raise TypeError(
        f"spec must be a LoadedSpec, a spec file's path or a mapping, not {type(spec).__name__}"
    )


#: A change to the spec: the spec after it, and its record (a fitting step or a degradation's).
Step = tuple[LoadedSpec, FitStep | dict[str, Any]]


class _Run:
    """The attempts of one solve: the steps taken, the attempt before, the work discarded."""

    def __init__(self, loaded: LoadedSpec) -> None:
        self.loaded = self.original = self.before = loaded  # before: the spec before a change
        self.steps: list[dict[str, Any]] = []
        self.fits: list[FitStep] = []
        self.fitting = False  # whether the last change was a fitting step (its stroke to measure)
        self.discarded: dict[str, float] = {"iterations": 0, "solve_time": 0.0}  # Ipopt's
        self.last: tuple[Result, dict[str, float]] | Exception | None = None  # the attempt before

    def failed(self, exc: UnreachableTargetsError | SolveError) -> Step:
        """The next degradation step after a failed attempt; raises when none is left."""
        self.last = exc
        _count(self.discarded, getattr(exc, "stats", None))
        kind = "workspace" if isinstance(exc, UnreachableTargetsError) else "limits"
        step = _degrade(self.loaded, self.original, kind, str(exc))
        if step is None:
            final = with_steps(exc, self.steps)
            if final is exc:
                raise exc
            raise final from exc
        return step

    def undrawable(self, exc: SpecError) -> Result:
        """The attempt before a changed spec its technique cannot draw; raises without one.

        (A smaller contour than the hands' separation allows: degrading ends there.)
        """
        if not (self.fitting and self.fits) and not self.steps:
            raise exc
        key = self.fits[-1].key if self.fitting else self.steps[-1]["key"]
        log.info("degradation stops: %s cannot be drawn: %s", key, exc)
        (self.fits if self.fitting else self.steps).pop()
        if isinstance(self.last, Exception):
            raise with_steps(self.last, self.steps) from self.last
        assert self.last is not None
        result, self.discarded = self.last
        return result

    def solved(self, result: Result) -> tuple[Result, Step | None]:
        """The attempt to keep, and the next step (None: this one is the answer)."""
        if self.fitting:
            self.fits[-1] = measured(self.fits[-1], result.schedule)
            if not self.fits[-1].kept and isinstance(self.last, tuple):
                # undone: go on from the attempt before it, counting this one's work
                undone = result.path.stats
                (result, self.discarded), self.loaded = self.last, self.before
                _count(self.discarded, undone)
        failed = [c.name for c in result.report.failures]
        if result.verified or CheckName.KEYWORD_SYNC in failed:
            return result, None
        kind = classify(failed)
        fit: tuple[LoadedSpec, FitStep] | None = None
        if kind == "budget" and not self.steps and result.schedule is not None:
            fit = next_fit(
                self.loaded,
                self.original,
                result.schedule,
                cast("dict[str, float]", result.report.metrics),  # the figures it reads
                result.robot.config.comfort,
                result.robot.config.gesture_space.size,
                len(self.fits),
                frozenset(f.lever for f in self.fits if not f.kept),
            )
        step = fit or _degrade(self.loaded, self.original, kind, result.report.summary())
        if step is not None:
            self.last = (result, dict(self.discarded))
            _count(self.discarded, result.path.stats)
        return result, step

    def take(self, step: Step) -> None:
        """Go on with the spec after a step, recorded."""
        self.before, self.loaded, record = self.loaded, step[0], step[1]
        self.fitting = isinstance(record, FitStep)
        if isinstance(record, FitStep):
            self.fits.append(record)
        else:
            self.steps.append(record)

    def finish(self, result: Result) -> Result:
        """The result, with the steps taken and the Ipopt work they discarded."""
        stats = dataclasses.replace(
            result.path.stats,
            discarded_iterations=int(self.discarded["iterations"]),
            discarded_solve_time=self.discarded["solve_time"],
        )
        path = dataclasses.replace(result.path, stats=stats)
        result = dataclasses.replace(result, fit=tuple(self.fits), path=path)
        result.degradation.extend(self.steps)
        return result


def _count(total: dict[str, float], stats: SolverStatistics | None) -> None:
    """Add a solve's Ipopt iterations and time [s] (all its attempts) to a running total."""
    if stats is not None:
        total["iterations"] += stats.total_iterations
        total["solve_time"] += stats.total_solve_time


def _degrade(
    loaded: LoadedSpec, original: LoadedSpec, kind: str, why: str
) -> tuple[LoadedSpec, dict[str, Any]] | None:
    """The next degradation step (:func:`optgesture.pipeline.degrade.next_step`), or None."""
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
