"""The seed's sequential planner: one end-effector after the other.

The first arm is planned alone (the other arms held at rest, no hand separation, kept off the
body only). Each next arm is then planned with the earlier arms' knots held fixed, as moving
obstacles at the same knots: the hand separation and the collision constraints apply against
them and the body. Every arm uses the same NLP as the joint planner, with bounds
holding the arms it is not planning, so both planners produce the same output and are
verified the same way.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from optgesture.collision import collision_model
from optgesture.collision.geometry import BODY
from optgesture.collision.linearize import pairs_of_arm
from optgesture.goals.goalset import GoalSet
from optgesture.nlp.avoid import avoid_collisions
from optgesture.nlp.solve import JointPath, knot_layout, optimize
from optgesture.nlp.transitions import PhaseGuide
from optgesture.robot.model import Robot
from optgesture.spec.schema import OptimizationSpec


def plan_sequential(
    robot: Robot,
    goals: GoalSet,
    settings: OptimizationSpec,
    step_limit: np.ndarray | None = None,
    midpoints: bool = False,
    initial: np.ndarray | None = None,
    avoid: bool = True,
    image: Any = None,
    phases: bool = False,
    guide: PhaseGuide | None = None,
) -> JointPath:
    """Plan the arms one after the other (see the module docstring).

    Returns:
        The joint path of all arms; ``stats["sequential"]`` lists each arm's iterations and
        solve time [s]; ``iterations`` and ``solve_time`` are their sums.

    """
    K, _, _ = knot_layout(settings, goals.n_tuples, phases)
    X = np.tile(robot.rest, (K, 1)) if initial is None else np.array(initial, float)
    per_arm = []
    path = None
    for e, joints in enumerate(robot.effector_joints):
        fixed = X.copy()
        fixed[:, joints] = np.nan  # free: this arm; held: the others (rest, or planned)
        opt = settings
        if e == 0:  # alone: nothing to keep away from yet
            opt = settings.model_copy(
                update={"min_effector_distance": 0.0, "separation_margin": 0.0}
            )
        path = optimize(
            robot,
            goals,
            opt,
            step_limit=step_limit,
            midpoints=midpoints,
            initial=X,
            fixed=fixed,
            image=image,
            phases=phases,
            guide=guide,
        )
        if avoid:
            arm = robot.effector_names[e]
            against = {BODY, *robot.effector_names[:e]}
            path = avoid_collisions(
                robot,
                goals,
                opt,
                path,
                step_limit=step_limit,
                midpoints=midpoints,
                fixed=fixed,
                pairs=pairs_of_arm(collision_model(robot), arm, against),
                image=image,
                phases=phases,
                guide=guide,
            )
        X = path.angles.copy()
        per_arm.append(
            {
                "effector": robot.effector_names[e],
                "iterations": path.stats["iterations"],
                "solve_time": path.stats["solve_time"],
            }
        )
    stats = dict(path.stats)
    stats["planner"] = "sequential"
    stats["warm_start"] = "rest" if initial is None else "given"  # the arms' own are "given"
    stats["sequential"] = per_arm
    stats["iterations"] = sum(a["iterations"] for a in per_arm)
    stats["solve_time"] = sum(a["solve_time"] for a in per_arm)
    return JointPath(X, path.knot_of_tuple, stats)
