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

from optgesture.errors import SolveError, SpecError, UnreachableTargetsError
from optgesture.nlp.stats import SolveStats
from optgesture.pipeline.degrade import Body, classify, next_step, with_steps
from optgesture.pipeline.objects import resolve_robot
from optgesture.pipeline.once import solve_once
from optgesture.pipeline.result import Result
from optgesture.robot.dynamics import up_in_base
from optgesture.robot.reach import arm_reach
from optgesture.spec import LoadedSpec, load_spec, spec_from_dict
from optgesture.stopwatch import recording, stage
from optgesture.timing.fit import FitStep, measured, next_fit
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
    original = loaded
    steps: list[dict[str, Any]] = []
    fits: list[FitStep] = []
    fitting = False  # whether the last change was a fitting step (its stroke to measure)
    before = loaded  # the spec before the last change (a fitting step without gain is undone)
    discarded: dict[str, float] = {"iterations": 0, "solve_time": 0.0}  # degraded attempts
    last: tuple[Result, dict[str, float]] | Exception | None = None
    step: tuple[LoadedSpec, FitStep | dict[str, Any]] | None  # the attempt before this one
    while True:
        try:
            result = solve_once(loaded, initial)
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
            if result.verified or CheckName.KEYWORD_SYNC in failed:
                break
            kind = classify(failed)
            fit: tuple[LoadedSpec, FitStep] | None = None
            if kind == "budget" and not steps and result.schedule is not None:
                fit = next_fit(
                    loaded,
                    original,
                    result.schedule,
                    cast("dict[str, float]", result.report.metrics),  # the figures it reads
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
        before, loaded, record = loaded, step[0], step[1]
        fitting = isinstance(record, FitStep)
        if isinstance(record, FitStep):
            fits.append(record)
        else:
            steps.append(record)
    stats = dataclasses.replace(
        result.path.stats,
        discarded_iterations=int(discarded["iterations"]),
        discarded_solve_time=discarded["solve_time"],
    )
    path = dataclasses.replace(result.path, stats=stats)
    result = dataclasses.replace(result, fit=tuple(fits), path=path)
    result.degradation.extend(steps)
    return result


def _count(total: dict[str, float], stats: SolveStats | None) -> None:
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
