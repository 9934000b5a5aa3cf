"""The contract of the NLP's terms: a cost term, a constraint term, and their shared symbols.

In the spirit of mink's ``Task`` and ``Limit``: a term is a small value, named, made by a
function of the shared :class:`Context` (the joint angles, the parameter blocks by name, the
hands' forward kinematics), and the NLP is their assembly in order
(:func:`optgesture.nlp.problem.build`). A :class:`CostTerm` adds ``weights . values / count``
to the objective (a weighted mean of ``count`` items); a :class:`ConstraintTerm` adds rows
``lower <= expression <= upper`` to the constraints, as one named block of the constraint
layout, whose bounds a solve may give by name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

import casadi as ca

from optgesture.nlp.structure import WEIGHT_NAMES, Structure
from optgesture.robot.kinematics import fk_function
from optgesture.robot.model import Robot

#: The hands' forward kinematics at one posture: position, rotation of each hand in turn.
Hands = list[ca.SX]


@dataclass(frozen=True)
class CostTerm:
    """One term of the objective: ``(w_1 v_1 + w_2 v_2 + ...) / count``.

    Attributes:
        name: the term's name.
        weights: its weights (parameters, so one solver serves every weight).
        values: the weighted values, one per weight (a sum over items, or 0).
        count: the items the sum runs over (the term is their mean), or None (the values
            are means already).

    """

    name: str
    weights: tuple[ca.SX, ...]
    values: tuple[ca.SX | float, ...]
    count: int | None = None

    def expression(self) -> ca.SX:
        """The term's contribution to the objective."""
        total = self.weights[0] * self.values[0]
        for w, v in zip(self.weights[1:], self.values[1:], strict=True):
            total = total + w * v
        return total if self.count is None else total / self.count


@dataclass(frozen=True)
class ConstraintTerm:
    """One named block of constraint rows, ``lower <= expression <= upper``.

    Attributes:
        name: the block's name in the constraint layout.
        shape: the block's shape (its rows run column-major: ``(a, b)`` is ``b`` groups of
            ``a`` rows).
        expression: the rows, a column of ``prod(shape)`` entries.
        lower: every row's lower bound, or None: given by each solve.
        upper: every row's upper bound, or None: given by each solve.

    """

    name: str
    shape: tuple[int, ...]
    expression: ca.SX
    lower: float | None
    upper: float | None


@dataclass(frozen=True, eq=False)
class Context:
    """The symbols the terms are built from.

    Attributes:
        robot: the robot.
        structure: the NLP's structure.
        angles: (nv, K) the joint angles at the knots, the decision variables [rad].
        params: the parameter blocks by name (:func:`optgesture.nlp.structure.parameter_layout`).
        fk: the hands' forward kinematics (base frame): angles -> (p, R) per hand.
        knot_hands: the hands at each knot.
        mid_hands: the hands at the angles half-way between consecutive knots, where a term
            needs them (the mid-knot separation, the image plane's chords), else empty.

    """

    robot: Robot
    structure: Structure
    angles: ca.SX
    params: dict[str, ca.SX]
    fk: ca.Function
    knot_hands: list[Hands]
    mid_hands: list[Hands]

    def weight(self, name: str) -> ca.SX:
        """The cost weight of a name of :data:`optgesture.nlp.structure.WEIGHT_NAMES`."""
        return self.params["weights"][WEIGHT_NAMES.index(name)]


def context(robot: Robot, structure: Structure, params: dict[str, ca.SX]) -> Context:
    """The shared symbols of a structure's terms.

    Args:
        robot: the robot.
        structure: the NLP's structure.
        params: the parameter blocks by name.

    """
    K, n = structure.knots, structure.n_effectors
    fk = fk_function(robot.model, robot.effector_frame_ids, robot.base_frame_id)
    X = ca.SX.sym("theta", robot.nv, K)
    knot_hands = [cast(Hands, fk(X[:, k])) for k in range(K)]
    mid_hands: list[Hands] = []
    if (n > 1 and structure.midpoints) or structure.image_chords:
        mid_hands = [cast(Hands, fk(0.5 * (X[:, k] + X[:, k + 1]))) for k in range(K - 1)]
    return Context(robot, structure, X, params, fk, knot_hands, mid_hands)
