"""The bounds of one solve: the joints' at the knots, the steps', the collision slots'.

The NLP's constraint blocks (:mod:`optgesture.nlp.constraints`) and the decision variables
take these per solve, by name (:meth:`optgesture.nlp.problem.Transcription.constraint_bounds`).
"""

from __future__ import annotations

import numpy as np

from optgesture.robot.model import Robot
from optgesture.spec.optimization import OptimizationSpec

#: linear constraint slots per knot segment for the linearized collision distances
COLLISION_SLOTS = 4
#: a linearized collision row ``(segment k, a, b, lower)``: ``a . theta_k + b . theta_k+1 >= lower``
Row = tuple[int, np.ndarray, np.ndarray, float]


def collision_slots(
    rows: list[Row], S: int, K: int, nv: int, X0: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The collision slots' parameters ``a, b`` (2 nv, S (K-1)) and lower bounds (S, K-1).

    Each segment's rows with the least slack at ``X0`` fill its ``S`` slots; an unused slot
    has zero parameters and no lower bound.
    """
    P = np.zeros((2 * nv, S * (K - 1)))
    lb = np.full((S, K - 1), -np.inf)
    by_segment: dict[int, list[tuple[float, np.ndarray, np.ndarray, float]]] = {}
    for k, a, b, lower in rows:
        slack = float(a @ X0[k] + b @ X0[k + 1] - lower)
        by_segment.setdefault(k, []).append((slack, a, b, lower))
    for k, items in by_segment.items():
        for j, (_, a, b, lower) in enumerate(sorted(items, key=lambda x: x[0])[:S]):
            P[:nv, k * S + j], P[nv:, k * S + j], lb[j, k] = a, b, lower
    return P, lb


def step_bounds(step_limit: np.ndarray | None, K: int, lead: int, nv: int) -> np.ndarray:
    """(nv, K-1) each joint's largest step between consecutive knots [rad] (none: (nv, 0)).

    With phases (``lead`` knots each), the phases' segments are unbounded: the step limits
    time the stroke, the phases are timed on their own.
    """
    if step_limit is None:
        return np.zeros((nv, 0))
    rows = np.tile(np.asarray(step_limit, float), (K - 1, 1))
    if lead:
        rows[:lead] = rows[K - 1 - lead :] = np.inf
    return np.asarray(rows.T)


def joint_bounds(
    robot: Robot, settings: OptimizationSpec, K: int, lead: int, fixed: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """The knots' joint bounds (K nv,) [rad]: a margin inside the limits, the held angles.

    The margin keeps the knots inside: the spline through them overshoots slightly. With
    phases (``lead`` > 0) the first and last knots are held at rest; ``fixed`` (K, nv) holds
    its finite angles.
    """
    margin = np.minimum(settings.limit_margin, 0.25 * (robot.upper - robot.lower))
    lbx = np.tile(robot.lower + margin, K)
    ubx = np.tile(robot.upper - margin, K)
    if lead:  # the phases start and end at rest
        held = np.full((K, robot.nv), np.nan)
        held[0] = held[-1] = robot.rest
        if fixed is not None:
            held = np.where(np.isfinite(held), held, np.asarray(fixed, float))
        fixed = held
    if fixed is not None:
        flat = np.asarray(fixed, float).ravel()
        mask = np.isfinite(flat)
        lbx[mask] = ubx[mask] = flat[mask]
    return lbx, ubx
