"""The ordered n-tuples of 6-DoF goal poses that the arms trace together."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optgesture.errors import OptGestureError


class GoalError(OptGestureError):
    """Goals cannot be built: bad grouping input, manual tuples or manual order.

    Attributes:
        argument: the argument of :func:`optgesture.goals.build_goalset` at fault
            (``manual_tuples``, ``order``, ``points``, ``grouping``), or None.

    """

    def __init__(self, message: str, argument: str | None = None) -> None:
        self.argument = argument
        super().__init__(message)


@dataclass(frozen=True)
class GoalSet:
    """Sequential n-tuples of goal poses, one pose per end-effector per tuple, in world frame.

    Tuple ``m`` is reached by all end-effectors at the same instant; tuples are traced in
    order ``0 .. M-1``.

    Attributes:
        positions: goal positions, shape (M, n, 3) [m], world frame.
        rotations: goal orientations ``R_world_goal``, shape (M, n, 3, 3). Column
            ``approach_axis`` of the tool frame maps onto ``-normal``.
        normals: outward surface normals at the goals, shape (M, n, 3), world frame.
        indices: index of each goal in the original ``Samples``, shape (M, n) (int).

    """

    positions: np.ndarray
    rotations: np.ndarray
    normals: np.ndarray
    indices: np.ndarray

    @property
    def n_tuples(self) -> int:
        """Number of tuples M."""
        return int(self.positions.shape[0])

    @property
    def n_effectors(self) -> int:
        """Number of end-effectors n."""
        return int(self.positions.shape[1])
