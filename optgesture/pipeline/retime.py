"""The joint path timed as the spec says: the human profile, or TOPP-RA's time-optimal one.

``timing.profile: human`` (the default) is :func:`optgesture.timing.human.human_timing`
within the comfort limits; ``optimal`` is TOPP-RA: with the phases on one grid
(:func:`~optgesture.timing.phases.with_phases`), stopping at corner stops
(:func:`~optgesture.timing.phases.stopping`), or the whole path at once
(:func:`~optgesture.timing.retime`).
"""

from __future__ import annotations

import numpy as np

from optgesture.errors import DurationError
from optgesture.nlp.solve import JointPath
from optgesture.robot.model import Robot
from optgesture.spec import LoadedSpec
from optgesture.timing import TimedPath, retime
from optgesture.timing.comfort import comfort_of
from optgesture.timing.human import human_timing
from optgesture.timing.phases import stopping, with_phases


def timed_path(
    loaded: LoadedSpec,
    robot: Robot,
    path: JointPath,
    stops: tuple[int, ...] = (),
    drawing: np.ndarray | None = None,
) -> TimedPath:
    """The path timed by the spec's profile.

    Args:
        loaded: the spec (``timing``).
        robot: the robot (its limits).
        path: the optimized knots.
        stops: the tuples at which the hands stop (a traced contour's corners).
        drawing: (M, n) whether each hand draws at each tuple, or None (all draw).

    Raises:
        DurationError: ``timing.duration`` is shorter than the profile can do.
        RetimingError: TOPP-RA found no parametrization.

    """
    s = loaded.spec
    v, a = robot.velocity_limits, robot.acceleration_limits
    kt = path.knot_of_tuple
    held = tuple(int(kt[m]) for m in stops)
    if s.timing.profile == "human":
        return _human(loaded, robot, path, held, drawing)
    if s.timing.phases:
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
        return timed
    if held:
        return stopping(
            path.angles, held, v, a, s.timing.duration, s.timing.rate, s.timing.interpolation
        )
    return retime(
        path.angles,
        v,
        a,
        duration=s.timing.duration,
        rate=s.timing.rate,
        interpolation=s.timing.interpolation,
    )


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
