"""Transcription of the multi-arm gesture problem into one CasADi NLP.

Decision variables are the joint angles of all arms at K knots. Tuple ``m`` of goal poses is
reached at knot ``knot_of_tuple[m]`` by every end-effector at once. The NLP is built once per
*structure* (robot, K, number of tuples, knot map, orientation mode); targets, weights and the
rest posture are parameters, so a batch of problems with the same structure reuses one solver.
"""

from __future__ import annotations

import functools
import logging
import time
from dataclasses import dataclass
from typing import Any, Protocol

import casadi as ca
import numpy as np

from optgesture.nlp.compiled import compiled_solver
from optgesture.nlp.constraints import CONSTRAINTS
from optgesture.nlp.costs import COSTS
from optgesture.nlp.layout import Block, Layout
from optgesture.nlp.structure import WEIGHT_NAMES, Structure, parameter_layout
from optgesture.nlp.terms import context
from optgesture.nlp.transitions import PhaseGuide
from optgesture.robot.model import Robot

log = logging.getLogger(__name__)

IPOPT_DEFAULTS: dict[str, float | int | str] = {
    "print_level": 0,
    "sb": "yes",
    "max_iter": 500,
    "tol": 1e-6,
    # Stop once the objective has stalled. On 15 problems (bundled + the real meshes, both
    # modes) against a tight solve (tol 1e-10): median objective gap 0.005%, max 1.2%, at 69
    # median iterations instead of 102; with gradient-based scaling (below) this halves the
    # total solve time (2.21 s against 4.41 s).
    "acceptable_tol": 1e-2,
    "acceptable_iter": 3,
    "acceptable_obj_change_tol": 1e-3,
    # adaptive barrier: median 172 ms against 187 ms (monotone) over 6 seeds of pr2_ball
    # (measured with scaling "none")
    "mu_strategy": "adaptive",
    "mu_init": 1e-2,
    # with acceptable_tol 1e-2 on the same 15 problems: 2.21 s against 3.73 s with "none"
    "nlp_scaling_method": "gradient-based",
    "linear_solver": "mumps",
}


class ImageData(Protocol):
    """The image-plane term's data (:class:`optgesture.legibility.cost.ImageTerm`).

    Attributes:
        weight: the goals' weight [1/m^2].
        chord_weight: the mid-knot chords' weight [1/m^2].
        mid_targets: (K - 1, n, 3) the chord points, base frame [m].
        mid_projectors: (K - 1, n, 3, 3) their projectors.

    """

    @property
    def weight(self) -> float:
        """The goals' weight [1/m^2]."""

    @property
    def chord_weight(self) -> float:
        """The mid-knot chords' weight [1/m^2]."""

    @property
    def mid_targets(self) -> np.ndarray:
        """(K - 1, n, 3) the chord points, base frame [m]."""

    @property
    def mid_projectors(self) -> np.ndarray:
        """(K - 1, n, 3, 3) their projectors."""

    @property
    def goal_matrices(self) -> np.ndarray:
        """(M, n, 3, 3) the goal term's matrices."""


@dataclass(frozen=True, eq=False)
class Transcription:
    """A built NLP: the Ipopt solver and the named layouts of its parameters and constraints.

    Attributes:
        structure: the structure it was built for.
        solver: the CasADi ``nlpsol`` (Ipopt).
        nv: joint angles per knot.
        parameters: the parameter vector's blocks (:func:`parameter_layout`).
        constraints: the constraint vector's blocks, one per constraint term
            (:data:`optgesture.nlp.constraints.CONSTRAINTS`).
        bounds: each constraint block's (lower, upper) bound of every row, None where each
            solve gives it (:meth:`constraint_bounds`).
        build_time: time to build the solver [s].
        cached: whether the compiled solver came from the disk cache.

    """

    structure: Structure
    solver: ca.Function
    nv: int
    parameters: Layout
    constraints: Layout
    bounds: dict[str, tuple[float | None, float | None]]
    build_time: float
    cached: bool = False

    def constraint_bounds(
        self, lower: dict[str, np.ndarray], upper: dict[str, np.ndarray]
    ) -> tuple[np.ndarray, np.ndarray]:
        """The constraint vector's bounds: the blocks given by name, the others the terms' own.

        Args:
            lower: lower bounds by block name, each of the block's shape.
            upper: upper bounds likewise.

        Raises:
            LayoutError: a block whose term leaves a bound to the solve is not given, or one
                is given with the wrong shape.

        """
        out = []
        for given, side in ((lower, 0), (upper, 1)):
            blocks = {
                b.name: np.full(b.shape, self.bounds[b.name][side])
                for b in self.constraints.blocks
                if self.bounds[b.name][side] is not None
            }
            out.append(self.constraints.pack(**{**blocks, **given}))
        return out[0], out[1]


def build(
    robot: Robot, structure: Structure, options: dict[str, Any] | None = None
) -> Transcription:
    """Build the NLP and its Ipopt solver for a structure: the assembly of its named terms.

    The objective adds :data:`optgesture.nlp.costs.COSTS` in order, the constraint vector
    stacks :data:`optgesture.nlp.constraints.CONSTRAINTS` in order.

    Args:
        robot: the robot.
        structure: the NLP's structure.
        options: extra Ipopt options (``{"max_iter": 300}``).

    """
    t0 = time.perf_counter()
    layout = parameter_layout(structure, robot.nv)
    P, params = layout.symbols("p")
    ctx = context(robot, structure, params)
    costs = [t for t in (term(ctx) for term in COSTS) if t is not None]
    J = costs[0].expression()
    for t in costs[1:]:
        J += t.expression()
    rows = [term(ctx) for term in CONSTRAINTS]
    g = ca.vertcat(*(r.expression for r in rows))
    x = ca.vec(ctx.angles)
    ipopt = dict(IPOPT_DEFAULTS)
    ipopt.update(options or {})
    cached = False
    if structure.jit:
        solver, cached = compiled_solver("gesture", x, P, J, g, ipopt)
    else:
        nlp = {"x": x, "p": P, "f": J, "g": g}
        opts: dict[str, Any] = {"expand": True, "print_time": False, "ipopt": ipopt}
        solver = ca.nlpsol("gesture", "ipopt", nlp, opts)
    dt = time.perf_counter() - t0
    K, M, n = structure.knots, structure.n_tuples, structure.n_effectors
    log.info("built NLP K=%d M=%d n=%d nv=%d in %.2f s", K, M, n, robot.nv, dt)
    constraints = Layout("constraint", tuple(Block(r.name, r.shape) for r in rows))
    bounds = {r.name: (r.lower, r.upper) for r in rows}
    return Transcription(structure, solver, robot.nv, layout, constraints, bounds, dt, cached)


@functools.lru_cache(maxsize=32)
def _cached(robot: Robot, structure: Structure, opts: tuple[tuple[str, Any], ...]) -> Transcription:
    return build(robot, structure, dict(opts))


def solvers_built() -> int:
    """How many solvers this process has built so far (a reused one does not count)."""
    return _cached.cache_info().misses


def get_transcription(
    robot: Robot, structure: Structure, options: dict[str, Any] | None = None
) -> Transcription:
    """The NLP for a structure, built once and reused (an in-process cache of 32 solvers)."""
    return _cached(robot, structure, tuple(sorted((options or {}).items())))


def image_blocks(tr: Transcription, term: ImageData | None) -> dict[str, np.ndarray]:
    """The image-plane term's parameter blocks (none without the term).

    Args:
        tr: the transcription.
        term: the viewers' image-plane term (:class:`optgesture.legibility.cost.ImageTerm`),
            for this K, or None.

    """
    if not tr.structure.image_plane:
        return {}
    assert term is not None  # a structure with the term is built only for one
    M, n, K = tr.structure.n_tuples, tr.structure.n_effectors, tr.structure.knots
    return {
        "image_goal_projectors": np.asarray(term.goal_matrices, float).reshape(M * n, 9).T,
        "image_mid_targets": np.asarray(term.mid_targets, float).reshape((K - 1) * n, 3).T,
        "image_mid_projectors": np.asarray(term.mid_projectors, float).reshape((K - 1) * n, 9).T,
        "image_weights": np.array([term.weight, term.chord_weight], float),
    }


def guide_blocks(tr: Transcription, guide: PhaseGuide | None) -> dict[str, np.ndarray]:
    """The phase guide's parameter blocks (none without it).

    Args:
        tr: the transcription.
        guide: the phases' guide, or None.

    """
    if not tr.structure.phase_guide:
        return {}
    assert guide is not None  # a structure with the guide is built only for one
    pts = np.asarray(guide.points, float).reshape(-1, 3).T
    return {"guide_points": pts, "guide_weight": np.asarray(guide.weight, float)}


def goal_blocks(
    tr: Transcription,
    positions: np.ndarray,
    orientations: np.ndarray,
    weights: dict[str, float],
    rest: np.ndarray,
    min_distance: float,
) -> dict[str, np.ndarray]:
    """The goals', weights' and rest posture's parameter blocks of one problem.

    Args:
        tr: the transcription.
        positions: goal positions (M, n, 3) [m], base frame.
        orientations: ``axis``: desired approach directions (M, n, 3); ``full``: goal
            rotations (M, n, 3, 3); ignored for ``none``.
        weights: cost weights by name (see ``WEIGHT_NAMES``).
        rest: rest posture (nv,) [rad].
        min_distance: minimum end-effector distance [m].

    """
    M, n = tr.structure.n_tuples, tr.structure.n_effectors
    pos = np.asarray(positions, float).reshape(M * n, 3).T
    if tr.structure.orientation == "full":
        # column-major flattening of each 3x3, matching ca.reshape(target, 3, 3)
        rot = np.asarray(orientations, float).reshape(M * n, 3, 3).transpose(0, 2, 1)
        ori = rot.reshape(M * n, 9).T
    elif tr.structure.orientation == "axis":
        ori = np.asarray(orientations, float).reshape(M * n, 3).T
    else:
        ori = np.zeros((3, M * n))
    return {
        "positions": pos,
        "orientations": ori,
        "weights": np.array([weights[k] for k in WEIGHT_NAMES], float),
        "rest": np.asarray(rest, float),
        "min_distance": np.asarray(min_distance, float),
    }
