"""Collision avoidance: an outer loop of linearized Coal distances around the NLP.

TrajOpt's scheme: solve, linearize the signed distances of the convex proxies (arm against arm
and against the body's convex parts) at the knots
and half-way between them (witness points and Jacobians, ``optgesture.collision.linearize``),
add those below ``target + ACTIVATION`` as linear constraints (slots of the same NLP: no
rebuild), re-solve warm-started, and repeat until every linearized distance clears the target.
As in TrajOpt, a trust region bounds each re-solve: a constraint asks for no more improvement
than a step of :data:`TRUST_RADIUS` along its gradient gives, so a pair whose distance barely
changes with the joints (a small gradient) closes over several re-solves instead of making one
infeasible. A re-solve that still fails keeps the last solution; the verification judges it.
The dense verification on the meshes then judges the result independently.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from optgesture.collision import collision_model
from optgesture.collision.linearize import Linearization, active_pairs, linearize
from optgesture.errors import SolveError
from optgesture.goals.goalset import GoalSet
from optgesture.nlp.bounds import Row
from optgesture.nlp.solve import Features, JointPath, optimize
from optgesture.nlp.stats import Avoidance, SolveStats
from optgesture.robot.model import Robot
from optgesture.spec.optimization import OptimizationSpec

log = logging.getLogger(__name__)

MAX_ITERATIONS = 6
ACTIVATION = 0.02  # [m] pairs closer than target + this are constrained
TOLERANCE = 1e-3  # [m] a linearized distance this far under the target still counts as met
TRUST_RADIUS = 0.3  # [rad] the most joint motion one re-solve is asked for, per constraint


def avoid_collisions(  # 8 parameters: the problem, its NLP's features, and what to avoid
    robot: Robot,
    goals: GoalSet,
    settings: OptimizationSpec,
    path: JointPath,
    features: Features = Features(),  # noqa: B008 - frozen: one default shared is fine
    fixed: np.ndarray | None = None,
    pairs: np.ndarray | None = None,
    extra: Callable[[np.ndarray], tuple[dict[tuple[Any, ...], Row], float]] | None = None,
) -> JointPath:
    """Re-solve until the convex proxies keep ``target`` apart at knots and mid-knots.

    Args:
        robot: the robot.
        goals: the goal tuples.
        settings: the optimization settings (``collision_distance``: the target [m]).
        path: a solution without collision constraints (the warm start).
        features: as for :func:`optimize` (with phases, the rest knots at both ends are held).
        fixed: as for :func:`optimize` (the sequential planner's held arms).
        pairs: the geometry pairs to keep apart (default: every active pair).
        extra: more rows to keep, re-linearized each iteration: ``extra(angles)`` returns
            ``(rows by key, worst)``, met when ``worst >= 0`` (the hands' lines of sight,
            :func:`optgesture.legibility.occlusion.sight_rows`).

    Returns:
        The last solution. ``stats.iterations`` and ``stats.solve_time`` add up the first
        solve and every re-solve; ``stats.avoidance`` has the re-solves' share, their count,
        and the smallest linearized hull distance left [m].

    """
    model = collision_model(robot)
    pairs = active_pairs(model) if pairs is None else pairs
    if not len(pairs) and extra is None:
        return path
    target = settings.collision_distance
    rows: dict[tuple[Any, ...], Row] = {}
    first, failed = path.stats, ""
    resolves: list[SolveStats] = []
    worst, more_worst = np.inf, np.inf
    free = None if fixed is None else np.isnan(np.asarray(fixed, float)).any(axis=0)
    held = _held_knots(len(path.angles), features.phases, fixed)
    for _ in range(MAX_ITERATIONS + 1):
        X = path.angles
        samples = np.vstack([X, 0.5 * (X[:-1] + X[1:])])
        lins = (
            linearize(robot, model, samples, target + ACTIVATION, pairs=pairs) if len(pairs) else []
        )
        worst = min((lin.distance for lin in lins), default=np.inf)
        more, more_worst = extra(X) if extra is not None else ({}, np.inf)
        met = worst >= target - TOLERANCE and more_worst >= -TOLERANCE
        if met or len(resolves) == MAX_ITERATIONS:
            break
        rows.update({("extra", *key): row for key, row in more.items()})
        rows.update(_trust_rows(lins, samples, held, free, target))
        try:
            path = optimize(robot, goals, settings, features, X, list(rows.values()), fixed)
        except SolveError as exc:  # keep the last solution: verification judges it
            log.warning(
                "collision re-solve %d failed (%s); keeping the last", len(resolves) + 1, exc
            )
            failed = str(exc)
            break
        resolves.append(path.stats)
        log.info(
            "collision iteration %d: closest proxies %.1f mm, sight lines %.1f mm",
            len(resolves),
            1e3 * worst,
            1e3 * more_worst,
        )
    sight = float(more_worst) if extra is not None else None
    stats = _with_avoidance(first, path.stats, resolves, failed, float(worst), sight)
    return JointPath(path.angles, path.knot_of_tuple, stats)


def _with_avoidance(
    first: SolveStats,
    last: SolveStats,
    resolves: list[SolveStats],
    failure: str,
    worst: float,
    sight: float | None,
) -> SolveStats:
    """The statistics of the whole avoidance: the last solve's, its work summed.

    Args:
        first: the first solve's (without collision rows).
        last: the last solve's (the first's, without re-solves).
        resolves: each converged re-solve's.
        failure: the failed re-solve's message, or "".
        worst: the least linearized convex-proxy distance left [m].
        sight: the least sight-line clearance left [m], or None (no sight rows).

    """
    avoidance = Avoidance(
        iterations=len(resolves),
        failure=failure,
        sight_min_clearance=sight,
        min_distance=worst,
        solve_time=sum((st.solve_time for st in resolves), 0.0),
        solve_iterations=sum(st.iterations for st in resolves),
    )
    return replace(
        last,  # status and objective of the last solve
        warm_start=first.warm_start,  # the re-solves start from the last solution
        avoidance=avoidance,
        solve_time=first.solve_time + avoidance.solve_time,  # the whole attempt
        iterations=first.iterations + avoidance.solve_iterations,
    )


def _held_knots(K: int, phases: bool, fixed: np.ndarray | None) -> np.ndarray:
    """(K,) the knots the NLP cannot move (no rows there): the phases' rest knots, the held."""
    held = np.zeros(K, dtype=bool)
    if phases:
        held[0] = held[-1] = True
    if fixed is not None:
        held |= np.isfinite(np.asarray(fixed, float)).all(axis=1)
    return held


def _trust_rows(
    lins: list[Linearization],
    samples: np.ndarray,
    held: np.ndarray,
    free: np.ndarray | None,
    target: float,
) -> dict[tuple[Any, ...], Row]:
    """The linear rows of the linearized distances, by (segment, weight, pair).

    A knot's row is on the segment it starts (the last knot's, on the one it ends), a
    mid-knot's on its segment, half on each end; none where the NLP cannot move the sample.
    Trust region: a row asks no more than a step of :data:`TRUST_RADIUS` along its gradient
    (``free`` masks the joints the NLP may move).
    """
    K = len(held)
    rows: dict[tuple[Any, ...], Row] = {}
    for lin in lins:
        s = lin.sample
        if (s < K and held[s]) or (s >= K and held[s - K] and held[s - K + 1]):
            continue
        if s < K:
            k = min(s, K - 2)
            wa, wb = (1.0, 0.0) if s < K - 1 else (0.0, 1.0)
        else:
            k, wa, wb = s - K, 0.5, 0.5
        g = lin.gradient if free is None else lin.gradient * free
        need = min(target - lin.distance, TRUST_RADIUS * float(np.linalg.norm(g)))
        lower = need + float(lin.gradient @ samples[s])
        rows[(k, wa, lin.pair)] = (k, wa * lin.gradient, wb * lin.gradient, lower)
    return rows
