"""Goal poses: sample placement, hand orientation, n-tuple grouping and ordering."""

from optgesture.goals.build import build_goalset
from optgesture.goals.goalset import GoalError, GoalSet
from optgesture.goals.ordering import order_tuples, path_length
from optgesture.goals.poses import (
    default_secondary_axis,
    goal_rotation,
    goal_rotations,
    place_samples,
)
from optgesture.goals.tuples import GROUPING_METHODS, group_tuples

__all__ = [
    "GROUPING_METHODS",
    "GoalError",
    "GoalSet",
    "build_goalset",
    "default_secondary_axis",
    "goal_rotation",
    "goal_rotations",
    "group_tuples",
    "order_tuples",
    "path_length",
    "place_samples",
]
