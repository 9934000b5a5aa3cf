"""What a solve produced: the scene's parts, the joint path, the timed trajectory, its report."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from optgesture.goals import GoalSet
from optgesture.legibility.viewers import Audience
from optgesture.nlp.solve import JointPath
from optgesture.robot.model import Robot
from optgesture.shapes import Samples
from optgesture.shapes.placed import PlacedObject
from optgesture.spec import LoadedSpec
from optgesture.timing import TimedPath
from optgesture.timing.fit_step import FitStep
from optgesture.timing.phases import Schedule
from optgesture.verify.report import Report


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
        degradation: the degradation steps taken, in order
            (:mod:`optgesture.pipeline.degrade`): step, failure, why, key, from, to.
            ``loaded`` is the spec as finally solved;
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
    degradation: list[dict[str, Any]] = field(default_factory=list)
    fit: tuple[FitStep, ...] = ()
    stage_times: dict[str, float] = field(default_factory=dict)

    @property
    def verified(self) -> bool:
        """True when the trajectory passed every verification check."""
        return self.report.passed

    @property
    def target_times(self) -> np.ndarray:
        """(M,) time at which each goal tuple is reached [s]."""
        return np.asarray(self.timed.knot_times[self.path.knot_of_tuple])
