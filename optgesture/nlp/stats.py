"""Typed statistics of a solve: one Ipopt solve, and what the loops around it add.

A :class:`SolveStats` is made once per solve (:func:`optgesture.nlp.solve.optimize`); the
collision avoidance, the sequential planner, the retries and the degradation each make a new
one (``dataclasses.replace``) with their part filled in, never changing one in place.
:meth:`SolveStats.to_dict` is the trajectory file's ``solver`` and ``run`` blocks' source: the
same keys, in the same order, as the file has always had.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Avoidance:
    """The collision avoidance's re-solves (:func:`optgesture.nlp.avoid.avoid_collisions`).

    Attributes:
        iterations: how many re-solves converged.
        failure: the message of the re-solve that failed (the last solution kept), or "".
        sight_min_clearance: the hands' least linearized sight-line clearance left [m], or
            None (no sight rows).
        min_distance: the least linearized convex-proxy distance left [m].
        solve_time: the re-solves' Ipopt time [s].
        solve_iterations: the re-solves' Ipopt iterations.

    """

    iterations: int
    failure: str
    sight_min_clearance: float | None
    min_distance: float
    solve_time: float
    solve_iterations: int

    def to_dict(self) -> dict[str, Any]:
        """The file's ``collision_*`` keys (``sight_min_clearance_m`` with sight rows)."""
        out: dict[str, Any] = {
            "collision_iterations": self.iterations,
            "collision_failure": self.failure,
        }
        if self.sight_min_clearance is not None:
            out["sight_min_clearance_m"] = self.sight_min_clearance
        out["collision_min_distance_m"] = self.min_distance
        out["collision_solve_time"] = self.solve_time
        out["collision_solve_iterations"] = self.solve_iterations
        return out


@dataclass(frozen=True)
class ArmSolve:
    """One arm's solve of the sequential planner (:mod:`optgesture.nlp.sequential`).

    Attributes:
        effector: the arm's end-effector name.
        iterations: its Ipopt iterations (collision re-solves included).
        solve_time: its Ipopt time [s].

    """

    effector: str
    iterations: int
    solve_time: float


@dataclass(frozen=True)
class Attempt:
    """One attempt of the retries: the settings it was solved with and what failed.

    Attributes:
        separation_margin: the hands' separation margin [m].
        limit_margin: the joint-limit margin [rad].
        collision_distance: the convex proxies' distance [m].
        midpoints: whether the separation was constrained half-way between knots.
        iterations: its Ipopt iterations.
        warm_start: its initial guess (``rest``, ``ik``, ``given``).
        solve_time: its Ipopt time [s].
        failed: the names of the verification checks it failed.

    """

    separation_margin: float
    limit_margin: float
    collision_distance: float
    midpoints: bool
    iterations: int
    warm_start: str
    solve_time: float
    failed: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """The attempt's entry of the file's ``attempts``."""
        return {
            "separation_margin": self.separation_margin,
            "limit_margin": self.limit_margin,
            "collision_distance": self.collision_distance,
            "midpoints": self.midpoints,
            "iterations": self.iterations,
            "warm_start": self.warm_start,
            "solve_time": self.solve_time,
            "failed": list(self.failed),
        }


@dataclass(frozen=True)
class SolveStats:
    """The statistics of a solve.

    Attributes:
        status: Ipopt's return status.
        success: whether Ipopt converged (solved, or to an acceptable level).
        iterations: Ipopt iterations (with the avoidance's re-solves, or every arm's).
        solve_time: Ipopt's time [s] (likewise).
        build_time: the time to build the NLP and its solver [s].
        solver_built: whether this solve built the solver (else it reused one).
        jit: whether the solver is compiled to C.
        jit_cached: whether the compiled solver came from the disk cache.
        objective: the objective at the solution.
        warm_start: the initial guess (``rest``, ``ik``, ``given``).
        midpoints: whether the separation was constrained half-way between knots.
        warm_start_time: the time to make the initial guess [s].
        knots: the knots K (the phases' included).
        phase_knots: the knots of each phase, its rest knot included (0: no phases).
        avoidance: the collision avoidance's re-solves, or None (not run).
        sequential: each arm's solve of the sequential planner, or None (the joint planner).
        corner_stops_dropped: whether the stroke was timed without its corner stops, their
            pieces colliding.
        attempts: the retries' attempts, or None (not recorded yet).
        discarded_iterations: Ipopt iterations of the attempts degradation replaced, or None.
        discarded_solve_time: their Ipopt time [s], or None.

    """

    status: str
    success: bool
    iterations: int
    solve_time: float
    build_time: float
    solver_built: bool
    jit: bool
    jit_cached: bool
    objective: float
    warm_start: str
    midpoints: bool
    warm_start_time: float
    knots: int
    phase_knots: int
    avoidance: Avoidance | None = None
    sequential: tuple[ArmSolve, ...] | None = None
    corner_stops_dropped: bool = False
    attempts: tuple[Attempt, ...] | None = None
    discarded_iterations: int | None = None
    discarded_solve_time: float | None = None

    @property
    def total_iterations(self) -> int:
        """Every attempt's Ipopt iterations; this solve's alone before attempts are recorded."""
        if self.attempts is None:
            return self.iterations
        return sum(a.iterations for a in self.attempts)

    @property
    def total_solve_time(self) -> float:
        """Every attempt's Ipopt time [s]; this solve's alone before attempts are recorded."""
        if self.attempts is None:
            return self.solve_time
        return sum(a.solve_time for a in self.attempts)

    def to_dict(self) -> dict[str, Any]:
        """The statistics as the trajectory file has them: flat keys, absent parts left out."""
        out: dict[str, Any] = {
            "status": self.status,
            "success": self.success,
            "iterations": self.iterations,
            "solve_time": self.solve_time,
            "build_time": self.build_time,
            "solver_built": self.solver_built,
            "jit": self.jit,
            "jit_cached": self.jit_cached,
            "objective": self.objective,
            "warm_start": self.warm_start,
            "midpoints": self.midpoints,
            "warm_start_time": self.warm_start_time,
            "knots": self.knots,
            "phase_knots": self.phase_knots,
        }
        if self.avoidance is not None:
            out.update(self.avoidance.to_dict())
        if self.sequential is not None:
            out["planner"] = "sequential"
            out["sequential"] = [
                {"effector": a.effector, "iterations": a.iterations, "solve_time": a.solve_time}
                for a in self.sequential
            ]
        if self.corner_stops_dropped:
            out["corner_stops_dropped"] = True
        if self.attempts is not None:
            out["attempts"] = [a.to_dict() for a in self.attempts]
            out["total_iterations"] = self.total_iterations
            out["total_solve_time"] = self.total_solve_time
        if self.discarded_iterations is not None:
            out["discarded_iterations"] = self.discarded_iterations
        if self.discarded_solve_time is not None:
            out["discarded_solve_time"] = self.discarded_solve_time
        return out
