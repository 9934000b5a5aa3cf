"""Solving the gesture NLP with Ipopt: warm start, bounds, and a typed result.

A solve that Ipopt does not report as converged raises :class:`SolveError`, which keeps the
statistics; it is never returned as a success.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from optgesture.errors import SolveError
from optgesture.goals.goalset import GoalSet
from optgesture.nlp.bounds import COLLISION_SLOTS, Row, collision_slots, joint_bounds, step_bounds
from optgesture.nlp.ik import solve_ik
from optgesture.nlp.problem import (
    ImageData,
    Transcription,
    get_transcription,
    goal_blocks,
    guide_blocks,
    image_blocks,
    solvers_built,
)
from optgesture.nlp.stats import SolveStats
from optgesture.nlp.structure import Structure, knot_map
from optgesture.nlp.transitions import PhaseGuide
from optgesture.robot.model import Robot
from optgesture.spec.optimization import OptimizationSpec
from optgesture.stopwatch import timed

log = logging.getLogger(__name__)

SUCCESS = {"Solve_Succeeded", "Solved_To_Acceptable_Level"}


@dataclass(frozen=True)
class JointPath:
    """The optimized joint path.

    Attributes:
        angles: (K, nv) joint angles at the knots [rad].
        knot_of_tuple: (M,) knot index at which each goal tuple is reached.
        stats: the solve's statistics.

    """

    angles: np.ndarray
    knot_of_tuple: np.ndarray
    stats: SolveStats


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


def knot_layout(
    settings: OptimizationSpec, n_tuples: int, phases: bool
) -> tuple[int, int, tuple[int, ...]]:
    """The knots of a problem: ``(K_total, first stroke knot, knot_of_tuple)``.

    Without phases the stroke's knots are all the knots. With them, the preparation (the
    rest posture, fixed, then ``phase_knots`` free knots) comes first and the retraction
    (``phase_knots`` free knots, then rest) last.
    """
    K = settings.knots or n_tuples
    lead = settings.phase_knots + 1 if phases else 0
    kt = tuple(lead + k for k in knot_map(n_tuples, K))
    return K + 2 * lead, lead, kt


@dataclass(frozen=True)
class Features:
    """The optional parts of a gesture NLP and their data, the same for each re-solve.

    Attributes:
        step_limit: (nv,) bound on each joint's change between knots [rad], or None.
        midpoints: also keep the hands apart half-way between knots.
        image: the viewers' image-plane term (:class:`optgesture.legibility.cost.ImageTerm`,
            for this K), or None; a zero weight leaves it out of the NLP.
        phases: plan the preparation and the retraction too (:func:`knot_layout`): the
            first and last knots are held at rest, the step limits leave their segments free.
        guide: with phases, where the phase knots should run (:class:`PhaseGuide`, for
            ``phase_knots``), or None; a zero weight leaves it out of the NLP.

    """

    step_limit: np.ndarray | None = None
    midpoints: bool = False
    image: ImageData | None = None
    phases: bool = False
    guide: PhaseGuide | None = None


@timed("optimize")
def optimize(  # 78 lines: 26 of them its docstring (the body 52)
    robot: Robot,
    goals: GoalSet,
    settings: OptimizationSpec,
    features: Features = Features(),  # noqa: B008 - frozen: one default shared is fine
    initial: np.ndarray | None = None,
    linear_rows: list[Row] | None = None,
    fixed: np.ndarray | None = None,
) -> JointPath:
    """Solve one multi-arm trajectory optimization.

    Args:
        robot: the robot.
        goals: ordered goal tuples in the robot's base frame.
        settings: knots, weights, orientation mode, warm start, Ipopt limits.
        features: the NLP's optional parts: step limits, mid-knot separation, the viewers'
            image-plane term, the phases and their guide.
        initial: (K, nv) initial guess, overriding ``settings.warm_start``.
        linear_rows: linearized collision constraints ``(segment k, a, b, lower)``, each
            ``a . theta_k + b . theta_k+1 >= lower``; at most ``COLLISION_SLOTS`` per segment
            (beyond that, the ones with the least slack at the initial guess are kept).
        fixed: (K, nv) angles held fixed (lower = upper bound), NaN where free [rad]; the
            sequential planner holds the arms it is not planning.

    Returns:
        The joint path at the knots and the solver statistics.

    Raises:
        SolveError: Ipopt did not converge (the statistics are attached).

    """
    structure, lead = _structure(robot, goals, settings, features, bool(linear_rows))
    K = structure.knots
    builds = solvers_built()
    tr = get_transcription(robot, structure, _ipopt_options(settings))
    built = solvers_built() > builds  # else a solver built earlier was reused
    if initial is not None:
        X0, t_ws, how = np.asarray(initial, float), 0.0, "given"
    else:
        how = settings.warm_start
        X0, t_ws = initial_guess(robot, goals, structure.knot_of_tuple, K, how)
    lbx, ubx = joint_bounds(robot, settings, K, lead, fixed)
    col_p, col_lb = collision_slots(linear_rows or [], structure.collision_slots, K, robot.nv, X0)
    p = tr.parameters.pack(
        **_goal_parameters(tr, robot, goals, settings),
        collision=col_p,
        **image_blocks(tr, features.image),
        **guide_blocks(tr, features.guide),
    )
    step = step_bounds(features.step_limit, K, lead, robot.nv)
    lbg, ubg = tr.constraint_bounds(
        lower={"steps": -step, "collision": col_lb}, upper={"steps": step}
    )
    t0 = time.perf_counter()
    sol = tr.solver(x0=np.clip(X0.ravel(), lbx, ubx), p=p, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    dt = time.perf_counter() - t0
    stats = SolveStats(
        **_outcome(tr.solver.stats(), float(sol["f"])),
        solve_time=dt,
        build_time=tr.build_time,
        solver_built=built,
        jit=settings.jit,
        jit_cached=tr.cached,
        warm_start=how,
        midpoints=features.midpoints,
        warm_start_time=t_ws,
        knots=K,
        phase_knots=lead,
    )
    log.info("ipopt %s in %d iterations, %.1f ms", stats.status, stats.iterations, 1e3 * dt)
    if not stats.success:
        raise SolveError(
            f"trajectory optimization failed: Ipopt returned {stats.status} after "
            f"{stats.iterations} iterations",
            stats,
        )
    X = np.asarray(sol["x"]).reshape(K, robot.nv)
    return JointPath(X, np.asarray(structure.knot_of_tuple), stats)


def _structure(
    robot: Robot, goals: GoalSet, settings: OptimizationSpec, features: Features, slots: bool
) -> tuple[Structure, int]:
    """The NLP's structure for a problem, and the knots of each phase (0: no phases).

    Raises:
        SolveError: fewer knots than goal tuples.
        ValueError: a phase guide for another number of phase knots.

    """
    M, n = goals.n_tuples, goals.n_effectors
    if (settings.knots or M) < M:
        raise SolveError(
            f"optimization.knots = {settings.knots} is fewer than the {M} goal tuples", None
        )
    K, lead, kt = knot_layout(settings, M, features.phases)
    guide, image = features.guide, features.image
    if guide is not None and lead and guide.phase_knots != settings.phase_knots:
        raise ValueError(
            f"the phase guide is for {guide.phase_knots} phase knots, "
            f"not optimization.phase_knots = {settings.phase_knots}"
        )
    structure = Structure(
        str(robot.config_path),
        K,
        n,
        kt,
        settings.orientation,
        features.step_limit is not None,
        features.midpoints,
        settings.jit,
        COLLISION_SLOTS if slots else 0,
        image is not None and (image.weight > 0 or image.chord_weight > 0),
        image is not None and image.chord_weight > 0,
        lead - 1 if lead > 1 and guide is not None and guide.weight > 0 else 0,
    )
    return structure, lead


def _ipopt_options(settings: OptimizationSpec) -> dict[str, float | int]:
    """The spec's Ipopt options (the rest are :data:`optgesture.nlp.problem.IPOPT_DEFAULTS`)."""
    return {
        "max_iter": settings.max_iterations,
        "tol": settings.tolerance,
        "acceptable_tol": settings.acceptable_tolerance,
    }


def _goal_parameters(
    tr: Transcription, robot: Robot, goals: GoalSet, settings: OptimizationSpec
) -> dict[str, np.ndarray]:
    """The goals', weights', rest posture's and separation's parameter blocks."""
    dmin = settings.hand_distance(robot.config.min_effector_distance) + settings.separation_margin
    weights = settings.weights.model_dump()
    weights["orientation"] *= robot.config.orientation_scale  # softer for 5-DoF arms
    targets = _targets(goals, settings.orientation)
    return goal_blocks(tr, goals.positions, targets, weights, robot.rest, dmin)


def _outcome(st: dict[str, Any], objective: float) -> dict[str, Any]:
    """Ipopt's status, success, iterations and the objective, from the solver's stats."""
    return {
        "status": st.get("return_status", "unknown"),
        "success": bool(st.get("success", False)) and st.get("return_status") in SUCCESS,
        "iterations": int(st.get("iter_count", -1)),
        "objective": objective,
    }
