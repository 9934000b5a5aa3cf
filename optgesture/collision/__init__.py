"""Self-collision of the arms: collision model per robot and an independent trajectory check.

Typical use::

    from optgesture.collision import check_trajectory, collision_model
    model = collision_model(robot)            # the optimizer's pairs, built once per robot
    report = check_trajectory(robot, times, angles, level="mesh")  # verification_model's pairs
    print(report.summary())
"""

from optgesture.collision.check import check_trajectory
from optgesture.collision.model import (
    CollisionModel,
    build_collision_model,
    collision_model,
    verification_model,
)
from optgesture.collision.report import CollisionReport, GroupMinimum, Interval

__all__ = [
    "CollisionModel",
    "CollisionReport",
    "GroupMinimum",
    "Interval",
    "build_collision_model",
    "check_trajectory",
    "collision_model",
    "verification_model",
]
