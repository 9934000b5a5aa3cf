"""Solving the gesture NLP with Ipopt: warm start, bounds, and a typed result.

A solve that Ipopt does not report as converged raises :class:`SolveError`, which keeps the
statistics; it is never returned as a success.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from optgesture.errors import SolveError
from optgesture.goals.goalset import GoalSet
from optgesture.nlp.ik import solve_ik
from optgesture.nlp.problem import (
    get_transcription,
    goal_blocks,
    guide_blocks,
    image_blocks,
    solvers_built,
)
from optgesture.nlp.structure import Structure, knot_map
from optgesture.nlp.transitions import PhaseGuide
from optgesture.robot.model import Robot
from optgesture.spec.schema import OptimizationSpec
from optgesture.stopwatch import timed

log = logging.getLogger(__name__)

SUCCESS = {"Solve_Succeeded", "Solved_To_Acceptable_Level"}


@dataclass(frozen=True)
class JointPath:
    """The optimized joint path.

    Attributes:
        angles: (K, nv) joint angles at the knots [rad].
        knot_of_tuple: (M,) knot index at which each goal tuple is reached.
        stats: solver statistics: status, success, iterations, solve_time [s], build_time [s],
            objective, warm_start, warm_start_time [s].

    """

    angles: np.ndarray
    knot_of_tuple: np.ndarray
    stats: dict[str, Any] = field(default_factory=dict)


def _targets(goals: GoalSet, mode: str) -> np.ndarray:
    if mode == "full":
        return goals.rotations
    return -goals.normals


def initial_guess(
    robot: Robot, goals: GoalSet, knot_of_tuple: tuple[int, ...], K: int, how: str
) -> tuple[np.ndarray, float]:
    """Initial joint angles at every knot, and the time it took [s].

    ``rest``: the rest posture everywhere. ``ik``: per-tuple IK, linearly interpolated between
    the knots that carry tuples.
    """
    t0 = time.perf_counter()
    if how == "rest":
        return np.tile(robot.rest, (K, 1)), time.perf_counter() - t0
    ik = solve_ik(robot, goals.positions, -goals.normals)
    X = np.empty((K, robot.nv))
    ks = np.asarray(knot_of_tuple)
    for j in range(robot.nv):
        X[:, j] = np.interp(np.arange(K), ks, ik.angles[:, j])
    return X, time.perf_counter() - t0


COLLISION_SLOTS = 4


def knot_layout(settings: OptimizationSpec, n_tuples: int, phases: bool) -> tuple[int, int, tuple]:
    """The knots of a problem: ``(K_total, first stroke knot, knot_of_tuple)``.

    Without phases the stroke's knots are all the knots. With them, the preparation (the
    rest posture, fixed, then ``phase_knots`` free knots) comes first and the retraction
    (``phase_knots`` free knots, then rest) last.
    """
    K = settings.knots or n_tuples
    lead = settings.phase_knots + 1 if phases else 0
    kt = tuple(lead + k for k in knot_map(n_tuples, K))
    return K + 2 * lead, lead, kt


def _slots(
    rows: list[tuple[int, np.ndarray, np.ndarray, float]], S: int, K: int, nv: int, X0: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The collision slots' parameters ``a, b`` (2 nv, S (K-1)) and lower bounds (S, K-1).

    Each segment's rows with the least slack at ``X0`` fill its ``S`` slots; an unused slot
    has zero parameters and no lower bound.
    """
    P = np.zeros((2 * nv, S * (K - 1)))
    lb = np.full((S, K - 1), -np.inf)
    by_segment: dict[int, list] = {}
    for k, a, b, lower in rows:
        slack = float(a @ X0[k] + b @ X0[k + 1] - lower)
        by_segment.setdefault(k, []).append((slack, a, b, lower))
    for k, items in by_segment.items():
        for j, (_, a, b, lower) in enumerate(sorted(items, key=lambda x: x[0])[:S]):
            P[:nv, k * S + j], P[nv:, k * S + j], lb[j, k] = a, b, lower
    return P, lb


def _step_bounds(step_limit: np.ndarray | None, K: int, lead: int, nv: int) -> np.ndarray:
    """(nv, K-1) each joint's largest step between consecutive knots [rad] (none: (nv, 0)).

    With phases (``lead`` knots each), the phases' segments are unbounded: the step limits
    time the stroke, the phases are timed on their own.
    """
    if step_limit is None:
        return np.zeros((nv, 0))
    rows = np.tile(np.asarray(step_limit, float), (K - 1, 1))
    if lead:
        rows[:lead] = rows[K - 1 - lead :] = np.inf
    return rows.T


@timed("optimize")
def optimize(
    robot: Robot,
    goals: GoalSet,
    settings: OptimizationSpec,
    step_limit: np.ndarray | None = None,
    midpoints: bool = False,
    initial: np.ndarray | None = None,
    linear_rows: list[tuple[int, np.ndarray, np.ndarray, float]] | None = None,
    fixed: np.ndarray | None = None,
    image: Any = None,
    phases: bool = False,
    guide: PhaseGuide | None = None,
) -> JointPath:
    """Solve one multi-arm trajectory optimization.

    Args:
        robot: the robot.
        goals: ordered goal tuples in the robot's base frame.
        settings: knots, weights, orientation mode, warm start, Ipopt limits.
        step_limit: optional (nv,) bound on each joint's change between knots [rad].
        midpoints: also keep the hands apart half-way between knots.
        initial: (K, nv) initial guess, overriding ``settings.warm_start``.
        linear_rows: linearized collision constraints ``(segment k, a, b, lower)``, each
            ``a . theta_k + b . theta_k+1 >= lower``; at most ``COLLISION_SLOTS`` per segment
            (beyond that, the ones with the least slack at the initial guess are kept).
        fixed: (K, nv) angles held fixed (lower = upper bound), NaN where free [rad]; the
            sequential planner holds the arms it is not planning.
        image: the viewers' image-plane term (:class:`optgesture.legibility.cost.ImageTerm`,
            for this K), or None; a zero weight leaves it out of the NLP.
        phases: plan the preparation and the retraction too (:func:`knot_layout`): the
            first and last knots are held at rest, the step limits leave their segments free.
        guide: with phases, where the phase knots should run
            (:class:`optgesture.nlp.transitions.PhaseGuide`, for ``phase_knots``), or
            None; a zero weight leaves it out of the NLP.

    Returns:
        The joint path at the knots and the solver statistics.

    Raises:
        SolveError: Ipopt did not converge (the statistics are attached).

    """
    M, n = goals.n_tuples, goals.n_effectors
    if (settings.knots or M) < M:
        raise SolveError(
            f"optimization.knots = {settings.knots} is fewer than the {M} goal tuples", {}
        )
    K, lead, kt = knot_layout(settings, M, phases)
    if guide is not None and lead and guide.phase_knots != settings.phase_knots:
        raise ValueError(
            f"the phase guide is for {guide.phase_knots} phase knots, "
            f"not optimization.phase_knots = {settings.phase_knots}"
        )
    mode = settings.orientation
    structure = Structure(
        str(robot.config_path),
        K,
        n,
        kt,
        mode,
        step_limit is not None,
        midpoints,
        settings.jit,
        COLLISION_SLOTS if linear_rows else 0,
        image is not None and (image.weight > 0 or image.chord_weight > 0),
        image is not None and image.chord_weight > 0,
        lead - 1 if lead > 1 and guide is not None and guide.weight > 0 else 0,
    )
    options = {
        "max_iter": settings.max_iterations,
        "tol": settings.tolerance,
        "acceptable_tol": settings.acceptable_tolerance,
    }
    builds = solvers_built()
    tr = get_transcription(robot, structure, options)
    built = solvers_built() > builds  # else a solver built earlier was reused
    dmin = settings.hand_distance(robot.config.min_effector_distance) + settings.separation_margin
    weights = settings.weights.model_dump()
    weights["orientation"] *= robot.config.orientation_scale  # softer for 5-DoF arms
    blocks = goal_blocks(tr, goals.positions, _targets(goals, mode), weights, robot.rest, dmin)
    if initial is not None:
        X0, t_ws, how = np.asarray(initial, float), 0.0, "given"
    else:
        how = settings.warm_start
        X0, t_ws = initial_guess(robot, goals, structure.knot_of_tuple, K, how)
    # keep knots a margin inside the limits: the spline through them overshoots slightly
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
        held = np.asarray(fixed, float).ravel()
        mask = np.isfinite(held)
        lbx[mask] = ubx[mask] = held[mask]
    x0 = np.clip(X0.ravel(), lbx, ubx)
    step_rows = _step_bounds(step_limit, K, lead, robot.nv)
    col_p, col_lb = _slots(linear_rows or [], structure.collision_slots, K, robot.nv, X0)
    p = tr.parameters.pack(
        **blocks, collision=col_p, **image_blocks(tr, image), **guide_blocks(tr, guide)
    )
    lbg, ubg = tr.constraint_bounds(
        lower={"steps": -step_rows, "collision": col_lb}, upper={"steps": step_rows}
    )
    t0 = time.perf_counter()
    sol = tr.solver(x0=x0, p=p, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    dt = time.perf_counter() - t0
    st = tr.solver.stats()
    stats: dict[str, Any] = {
        "status": st.get("return_status", "unknown"),
        "success": bool(st.get("success", False)) and st.get("return_status") in SUCCESS,
        "iterations": int(st.get("iter_count", -1)),
        "solve_time": dt,
        "build_time": tr.build_time,
        "solver_built": built,
        "jit": settings.jit,
        "jit_cached": tr.cached,
        "objective": float(sol["f"]),
        "warm_start": how,
        "midpoints": midpoints,
        "warm_start_time": t_ws,
        "knots": K,
        "phase_knots": lead,
    }
    log.info("ipopt %s in %d iterations, %.1f ms", stats["status"], stats["iterations"], 1e3 * dt)
    if not stats["success"]:
        raise SolveError(
            f"trajectory optimization failed: Ipopt returned {stats['status']} after "
            f"{stats['iterations']} iterations",
            stats,
        )
    X = np.asarray(sol["x"]).reshape(K, robot.nv)
    return JointPath(X, np.asarray(structure.knot_of_tuple), stats)
