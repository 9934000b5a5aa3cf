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
from typing import Any

import numpy as np

from optgesture.collision import collision_model
from optgesture.collision.linearize import active_pairs, linearize
from optgesture.errors import SolveError
from optgesture.goals.goalset import GoalSet
from optgesture.nlp.solve import JointPath, optimize
from optgesture.nlp.transitions import PhaseGuide
from optgesture.robot.model import Robot
from optgesture.spec.schema import OptimizationSpec

log = logging.getLogger(__name__)

MAX_ITERATIONS = 6
ACTIVATION = 0.02  # [m] pairs closer than target + this are constrained
TOLERANCE = 1e-3  # [m] a linearized distance this far under the target still counts as met
TRUST_RADIUS = 0.3  # [rad] the most joint motion one re-solve is asked for, per constraint


def avoid_collisions(
    robot: Robot,
    goals: GoalSet,
    settings: OptimizationSpec,
    path: JointPath,
    step_limit: np.ndarray | None = None,
    midpoints: bool = False,
    fixed: np.ndarray | None = None,
    pairs: np.ndarray | None = None,
    image: Any = None,
    phases: bool = False,
    extra: Callable[[np.ndarray], tuple[dict, float]] | None = None,
    guide: PhaseGuide | None = None,
) -> JointPath:
    """Re-solve until the convex proxies keep ``target`` apart at knots and mid-knots.

    Args:
        robot: the robot.
        goals: the goal tuples.
        settings: the optimization settings (``collision_distance``: the target [m]).
        path: a solution without collision constraints (the warm start).
        step_limit: as for :func:`optimize`.
        midpoints: as for :func:`optimize`.
        fixed: as for :func:`optimize` (the sequential planner's held arms).
        pairs: the geometry pairs to keep apart (default: every active pair).
        image: as for :func:`optimize` (the viewers' image-plane term).
        phases: as for :func:`optimize` (the rest knots at both ends are held).
        extra: more rows to keep, re-linearized each iteration: ``extra(angles)`` returns
            ``(rows by key, worst)``, met when ``worst >= 0`` (the hands' lines of sight,
            :func:`optgesture.legibility.occlusion.sight_rows`).
        guide: as for :func:`optimize` (the phases' guide).

    Returns:
        The last solution. ``stats["iterations"]`` and ``stats["solve_time"]`` add up the
        first solve and every re-solve (``collision_solve_*`` are the re-solves' share);
        ``collision_iterations`` counts the re-solves; ``collision_min_distance_m`` is the
        smallest linearized hull distance left [m].

    """
    model = collision_model(robot)
    pairs = active_pairs(model) if pairs is None else pairs
    if not len(pairs) and extra is None:
        return path
    target = settings.collision_distance
    rows: dict[tuple, tuple[int, np.ndarray, np.ndarray, float]] = {}
    stats = dict(path.stats)
    iterations, extra_time, extra_iter = 0, 0.0, 0
    worst = np.inf
    failed = ""
    free = None if fixed is None else np.isnan(np.asarray(fixed, float)).any(axis=0)
    held = np.zeros(len(path.angles), dtype=bool)  # knots the NLP cannot move: no rows there
    if phases:
        held[0] = held[-1] = True
    if fixed is not None:
        held |= np.isfinite(np.asarray(fixed, float)).all(axis=1)
    for _ in range(MAX_ITERATIONS + 1):
        X = path.angles
        K = len(X)
        samples = np.vstack([X, 0.5 * (X[:-1] + X[1:])])
        lins = (
            linearize(robot, model, samples, target + ACTIVATION, pairs=pairs) if len(pairs) else []
        )
        worst = min((lin.distance for lin in lins), default=np.inf)
        more, more_worst = extra(X) if extra is not None else ({}, np.inf)
        met = worst >= target - TOLERANCE and more_worst >= -TOLERANCE
        if met or iterations == MAX_ITERATIONS:
            break
        rows.update({("extra", *key): row for key, row in more.items()})
        for lin in lins:
            s = lin.sample
            if (s < K and held[s]) or (s >= K and held[s - K] and held[s - K + 1]):
                continue
            if s < K:
                k = min(s, K - 2)
                wa, wb = (1.0, 0.0) if s < K - 1 else (0.0, 1.0)
            else:
                k, wa, wb = s - K, 0.5, 0.5
            # trust region: ask no more than a step of TRUST_RADIUS along the gradient
            g = lin.gradient if free is None else lin.gradient * free
            need = min(target - lin.distance, TRUST_RADIUS * float(np.linalg.norm(g)))
            lower = need + float(lin.gradient @ samples[s])
            rows[(k, wa, lin.pair)] = (k, wa * lin.gradient, wb * lin.gradient, lower)
        try:
            path = optimize(
                robot,
                goals,
                settings,
                step_limit=step_limit,
                midpoints=midpoints,
                initial=X,
                linear_rows=list(rows.values()),
                fixed=fixed,
                image=image,
                phases=phases,
                guide=guide,
            )
        except SolveError as exc:  # keep the last solution: verification judges it
            log.warning("collision re-solve %d failed (%s); keeping the last", iterations + 1, exc)
            failed = str(exc)
            break
        iterations += 1
        extra_time += path.stats["solve_time"]
        extra_iter += path.stats["iterations"]
        log.info(
            "collision iteration %d: closest proxies %.1f mm, sight lines %.1f mm",
            iterations,
            1e3 * worst,
            1e3 * more_worst,
        )
    first_time, first_iter = stats["solve_time"], stats["iterations"]
    first_guess = stats.get("warm_start")
    stats.update(path.stats)  # status and objective of the last solve
    stats["warm_start"] = first_guess  # the re-solves start from the last solution
    stats["collision_iterations"] = iterations
    stats["collision_failure"] = failed
    if extra is not None:
        stats["sight_min_clearance_m"] = float(more_worst)
    stats["collision_min_distance_m"] = float(worst)
    stats["collision_solve_time"] = extra_time
    stats["collision_solve_iterations"] = extra_iter
    stats["solve_time"] = first_time + extra_time  # the whole attempt, re-solves included
    stats["iterations"] = first_iter + extra_iter
    return JointPath(path.angles, path.knot_of_tuple, stats)
