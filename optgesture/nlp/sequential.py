"""The seed's sequential planner: one end-effector after the other.

The first arm is planned alone (the other arms held at rest, no hand separation, kept off the
body only). Each next arm is then planned with the earlier arms' knots held fixed, as moving
obstacles at the same knots: the hand separation and the collision constraints apply against
them and the body. Every arm uses the same NLP as the joint planner, with bounds
holding the arms it is not planning, so both planners produce the same output and are
verified the same way.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from optgesture.collision import collision_model
from optgesture.collision.geometry import BODY
from optgesture.collision.linearize import pairs_of_arm
from optgesture.goals.goalset import GoalSet
from optgesture.nlp.avoid import avoid_collisions
from optgesture.nlp.solve import Features, JointPath, knot_layout, optimize
from optgesture.nlp.stats import ArmSolve
from optgesture.robot.model import Robot
from optgesture.spec.optimization import OptimizationSpec


def plan_sequential(
    robot: Robot,
    goals: GoalSet,
    settings: OptimizationSpec,
    features: Features = Features(),  # noqa: B008 - frozen: one default shared is fine
    initial: np.ndarray | None = None,
    avoid: bool = True,
) -> JointPath:
    """Plan the arms one after the other (see the module docstring).

    Args:
        robot: the robot.
        goals: the goal tuples.
        settings: the optimization settings.
        features: as for :func:`optgesture.nlp.solve.optimize`.
        initial: (K, nv) the knots the arms not yet planned are held at [rad] (default: rest).
        avoid: keep each arm off the body and the arms planned before it.

    Returns:
        The joint path of all arms; ``stats.sequential`` lists each arm's iterations and
        solve time [s]; ``stats.iterations`` and ``stats.solve_time`` are their sums.

    """
    K, _, _ = knot_layout(settings, goals.n_tuples, features.phases)
    X = np.tile(robot.rest, (K, 1)) if initial is None else np.array(initial, float)
    per_arm: list[ArmSolve] = []
    path = None
    for e, joints in enumerate(robot.effector_joints):
        fixed = X.copy()
        fixed[:, joints] = np.nan  # free: this arm; held: the others (rest, or planned)
        opt = settings
        if e == 0:  # alone: nothing to keep away from yet
            opt = settings.model_copy(
                update={"min_effector_distance": 0.0, "separation_margin": 0.0}
            )
        path = optimize(robot, goals, opt, features, initial=X, fixed=fixed)
        if avoid:
            arm = robot.effector_names[e]
            against = {BODY, *robot.effector_names[:e]}
            pairs = pairs_of_arm(collision_model(robot), arm, against)
            path = avoid_collisions(robot, goals, opt, path, features, fixed, pairs)
        X = path.angles.copy()
        per_arm.append(
            ArmSolve(robot.effector_names[e], path.stats.iterations, path.stats.solve_time)
        )
    assert path is not None  # a robot has at least one arm
    stats = replace(
        path.stats,
        warm_start="rest" if initial is None else "given",  # the arms' own are "given"
        sequential=tuple(per_arm),
        iterations=sum(a.iterations for a in per_arm),
        solve_time=sum(a.solve_time for a in per_arm),
    )
    return JointPath(X, path.knot_of_tuple, stats)
