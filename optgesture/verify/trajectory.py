"""Independent verification of a timed trajectory: every check, in order, and the figures.

Never calls the optimizer and never reads its constraint values: it takes the sampled
trajectory as exported (times, positions, velocities, accelerations) and re-checks the samples
(:mod:`~optgesture.verify.limits`), the joint torques (:mod:`~optgesture.verify.dynamics`),
the distance between the hands and the tracking of the goals by Pinocchio's forward kinematics
(:mod:`~optgesture.verify.tracking`), and the duration.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from optgesture.goals.goalset import GoalSet
from optgesture.robot.model import Robot
from optgesture.stopwatch import timed
from optgesture.timing.timed import sample_count
from optgesture.verify.dynamics import effort_check
from optgesture.verify.limits import finite_check, limit_checks
from optgesture.verify.names import CheckName
from optgesture.verify.report import Check, Metrics, Report
from optgesture.verify.sampled import Sampled
from optgesture.verify.tracking import Tolerances, distance_check, target_errors, tracking_checks


@timed("verify")
def verify(
    robot: Robot,
    trajectory: Sampled,
    goals: GoalSet,
    target_times: np.ndarray,
    tolerances: Tolerances,
    image_projectors: np.ndarray | None = None,
) -> Report:
    """Check a sampled trajectory against the robot's limits and the goals.

    Args:
        robot: the robot (limits, kinematics).
        trajectory: the samples (a :class:`~optgesture.timing.TimedPath`, or any object with
            ``times``, ``positions``, ``velocities``, ``accelerations``).
        goals: the goal tuples.
        target_times: (M,) time at which each tuple should be reached [s].
        tolerances: what is allowed (:class:`~optgesture.verify.tracking.Tolerances`).
        image_projectors: (M, n, 3, 3) the viewers' across-the-line-of-sight projectors per
            goal, when the optimizer weighed errors in the image planes (legibility): a
            constrained goal may then give way along the lines of sight, and is judged on its
            image-plane error ``sqrt(e^T Q e)`` (``image_error_mm``; also reported for every
            goal), the 3D error being reported.

    Returns:
        The report: checks in :class:`~optgesture.verify.names.CheckName` order, per-target
        errors, figures. Samples that are not finite get the ``finite`` check alone.

    """
    first = finite_check(trajectory)
    if not first.passed:  # nothing else can be judged on such samples
        return Report((first,), (), {"duration_s": float("nan")})
    checks: list[Check] = [first, *limit_checks(robot, trajectory)]
    T = np.asarray(trajectory.times, float)
    Q, V, A = (
        np.asarray(x, float)
        for x in (trajectory.positions, trajectory.velocities, trajectory.accelerations)
    )
    spline = CubicHermiteSpline(T, Q, V, axis=0)
    dense_t = dense_times(T, tolerances.rate)
    dense_q = spline(dense_t)
    # torques on the trajectory's samples and the dense ones between (their velocities and
    # accelerations as resample() takes them): the peak may be at either
    dense_a = CubicHermiteSpline(T, V, A, axis=0)(dense_t, 1)
    dense_v = spline(dense_t, 1)
    both = [np.concatenate(x) for x in ((T, dense_t), (Q, dense_q), (V, dense_v), (A, dense_a))]
    checks.append(effort_check(robot, *both))
    distance, dmin = distance_check(robot, dense_t, dense_q, tolerances)
    if distance is not None:
        checks.append(distance)
    at_targets = spline(np.asarray(target_times, float))
    targets, allowance = target_errors(
        robot, goals, target_times, at_targets, tolerances, image_projectors
    )
    tracking, figures = tracking_checks(targets, allowance, tolerances)
    checks.extend(tracking)
    duration = float(T[-1] - T[0])
    if tolerances.requested_duration is not None:
        checks.append(duration_check(duration, tolerances.requested_duration))
    dmin = float(dmin) if robot.n_effectors > 1 else float("nan")
    return Report(tuple(checks), tuple(targets), _metrics(checks, duration, figures, dmin))


def _metrics(checks: list[Check], duration: float, figures: Metrics, dmin: float) -> Metrics:
    """The report's figures: duration [s], tracking, closest hands [m], peak limit shares."""
    share = {c.name: c.value for c in checks}
    return {
        "duration_s": duration,
        **figures,
        "min_effector_distance_m": dmin,
        "peak_velocity_ratio": float(share[CheckName.VELOCITY_LIMITS]),
        "peak_acceleration_ratio": float(share[CheckName.ACCELERATION_LIMITS]),
        "peak_effort_ratio": float(share[CheckName.EFFORT]),
    }


def dense_times(times: np.ndarray, rate: float) -> np.ndarray:
    """Uniform times over the trajectory's span at ``rate`` [Hz] (its count checked first)."""
    T = times
    sample_count(T[-1] - T[0], rate, "the trajectory's duration x verify.rate")  # fits in memory
    return np.linspace(T[0], T[-1], max(2, int(np.ceil((T[-1] - T[0]) * rate)) + 1))


def duration_check(duration: float, requested: float) -> Check:
    """``duration``: the trajectory lasts the requested time (1 us tolerance) [s]."""
    return Check(
        CheckName.DURATION,
        abs(duration - requested) <= 1e-6,
        duration,
        requested,
        f"lasts {duration:.4f} s, {requested:.4f} s requested"
        + (
            f" (too short: the shortest feasible trajectory lasts {duration:.4f} s)"
            if duration > requested + 1e-6
            else ""
        ),
    )
