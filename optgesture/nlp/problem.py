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

import casadi as ca
import numpy as np

from optgesture.nlp.compiled import compiled_solver
from optgesture.robot.kinematics import fk_function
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

WEIGHT_NAMES = ("position", "orientation", "velocity", "acceleration", "rest")


@dataclass(frozen=True)
class Structure:
    """What fixes the shape of the NLP (everything else is a parameter).

    Attributes:
        robot_key: identity of the robot model (config path).
        knots: number of knots K.
        n_effectors: number of end-effectors n.
        knot_of_tuple: knot index of each tuple, length M, strictly increasing.
        orientation: ``axis``, ``full`` or ``none``.
        step_limits: whether joint steps between knots are bounded (a duration is set).
        midpoints: whether the hand separation is also constrained half-way between knots
            (triples the Hessian's cost: used only when a dense check finds the hands too close).
        jit: whether the NLP's functions are compiled to C (cached on disk).
        collision_slots: linear constraint slots per knot segment, for linearized collision
            distances (``a . theta_k + b . theta_k+1 >= lower``; a, b, lower given per solve).
        image_plane: whether the viewers' image-plane term of the goals is in the cost
            (:mod:`optgesture.legibility.cost`; its matrices are parameters).
        image_chords: whether the mid-knot chord term is too (forward kinematics half-way
            between knots: about 3x the Hessian's cost).
        phase_guide: free knots P of each phase pulled to their guide
            (:mod:`optgesture.nlp.transitions`: the knots and the hand half-way between
            consecutive phase knots, their points are parameters); 0: no guide.

    """

    robot_key: str
    knots: int
    n_effectors: int
    knot_of_tuple: tuple[int, ...]
    orientation: str
    step_limits: bool = False
    midpoints: bool = False
    jit: bool = False
    collision_slots: int = 0
    image_plane: bool = False
    image_chords: bool = False
    phase_guide: int = 0

    @property
    def n_tuples(self) -> int:
        """Number of tuples M."""
        return len(self.knot_of_tuple)


def knot_map(n_tuples: int, knots: int) -> tuple[int, ...]:
    """Spread M tuples evenly over K knots, first on knot 0 and last on knot K-1."""
    if n_tuples == 1:
        return (0,)
    return tuple(int(round(m * (knots - 1) / (n_tuples - 1))) for m in range(n_tuples))


@dataclass(frozen=True, eq=False)
class Transcription:
    """A built NLP: the Ipopt solver and the layout of its variables, parameters, constraints.

    Attributes:
        structure: the structure it was built for.
        solver: the CasADi ``nlpsol`` (Ipopt).
        nv: joint angles per knot.
        n_param: length of the parameter vector.
        n_sep: number of end-effector separation constraints (first in ``g``).
        n_step: number of joint-step constraints (after the separation ones).
        build_time: time to build the solver [s].

    """

    structure: Structure
    solver: ca.Function
    nv: int
    n_param: int
    n_sep: int
    n_step: int
    build_time: float
    cached: bool = False


def _orientation_error(R: ca.SX, target: ca.SX, axis: np.ndarray, mode: str) -> ca.SX:
    """Orientation cost of one goal: 1 - cos(axis angle) or 3 - trace(R_goal^T R)."""
    if mode == "axis":
        return 1.0 - ca.dot(R @ ca.DM(axis), target)
    tgt = ca.reshape(target, 3, 3)
    return 3.0 - ca.trace(tgt.T @ R)


def build(robot: Robot, structure: Structure, options: dict | None = None) -> Transcription:
    """Build the NLP and its Ipopt solver for a structure.

    Args:
        robot: the robot.
        structure: the NLP's structure.
        options: extra Ipopt options (``{"max_iter": 300}``).

    """
    t0 = time.perf_counter()
    K, n, nv = structure.knots, structure.n_effectors, robot.nv
    M = structure.n_tuples
    mode = structure.orientation
    odim = 9 if mode == "full" else 3
    fk = fk_function(robot.model, robot.effector_frame_ids, robot.base_frame_id)

    X = ca.SX.sym("theta", nv, K)
    P_pos = ca.SX.sym("p_pos", 3, M * n)
    P_ori = ca.SX.sym("p_ori", odim, M * n)
    P_w = ca.SX.sym("p_w", len(WEIGHT_NAMES))
    P_rest = ca.SX.sym("p_rest", nv)
    P_dmin = ca.SX.sym("p_dmin")
    w = dict(zip(WEIGHT_NAMES, ca.vertsplit(P_w), strict=True))

    knot_fk = [fk(X[:, k]) for k in range(K)]
    pos_err = 0
    ori_err = 0
    for m, k in enumerate(structure.knot_of_tuple):
        for e in range(n):
            col = m * n + e
            p, R = knot_fk[k][2 * e], knot_fk[k][2 * e + 1]
            d = p - P_pos[:, col]
            pos_err += ca.dot(d, d)
            if mode != "none":
                ori_err += _orientation_error(R, P_ori[:, col], robot.approach_axes[e], mode)
    n_goals = M * n
    J = w["position"] * pos_err / n_goals
    if mode != "none":
        J += w["orientation"] * ori_err / n_goals
    if K > 1:
        dX = X[:, 1:] - X[:, :-1]
        J += w["velocity"] * ca.sumsqr(dX) / (K - 1)
    if K > 2:
        ddX = X[:, 2:] - 2 * X[:, 1:-1] + X[:, :-2]
        J += w["acceleration"] * ca.sumsqr(ddX) / (K - 2)
    J += w["rest"] * ca.sumsqr(X - ca.repmat(P_rest, 1, K)) / K

    mid_fk = []
    if (n > 1 and structure.midpoints) or structure.image_chords:
        mid_fk = [fk(0.5 * (X[:, k] + X[:, k + 1])) for k in range(K - 1)]
    P_img = ca.SX.sym("p_img", 0, 1)
    if structure.image_plane:
        # the viewers' image planes: goal errors and mid-knot chord errors, across the lines
        # of sight (projectors and chord points are parameters)
        P_Qg = ca.SX.sym("p_qg", 9, M * n)
        P_mid = ca.SX.sym("p_mid", 3, (K - 1) * n)
        P_Qm = ca.SX.sym("p_qm", 9, (K - 1) * n)
        P_wimg = ca.SX.sym("p_wimg", 2)  # goals, chords
        img, chord = 0, 0
        for m, k in enumerate(structure.knot_of_tuple):
            for e in range(n):
                d = knot_fk[k][2 * e] - P_pos[:, m * n + e]
                img += ca.dot(d, ca.reshape(P_Qg[:, m * n + e], 3, 3) @ d) / n_goals
        for k in range(K - 1 if structure.image_chords else 0):
            for e in range(n):
                d = mid_fk[k][2 * e] - P_mid[:, k * n + e]
                chord += ca.dot(d, ca.reshape(P_Qm[:, k * n + e], 3, 3) @ d) / ((K - 1) * n)
        J += P_wimg[0] * img + P_wimg[1] * chord
        P_img = ca.vertcat(ca.vec(P_Qg), ca.vec(P_mid), ca.vec(P_Qm), P_wimg)

    P_guide = ca.SX.sym("p_guide", 0, 1)
    if structure.phase_guide:
        # the phases' guide (PhaseGuide.points): each free phase knot, and the hand half-way
        # between consecutive knots, pulled to its point; not the chords that join the stroke
        Pk = structure.phase_guide
        G = 2 * Pk
        P_gpts = ca.SX.sym("p_gpts", 3, 2 * G * n)
        P_gw = ca.SX.sym("p_gw")
        guide = 0
        last = structure.knot_of_tuple[-1]
        for phase in range(2):
            for j in range(G):
                if phase == 0:  # chord (0, 1), knot 1, chord (1, 2), ..., knot P
                    k, at_knot = j // 2, j % 2 == 1
                else:  # knot last + 1, chord (last + 1, last + 2), ..., chord to rest
                    k, at_knot = last + (j + 1) // 2, j % 2 == 0
                out = knot_fk[k + 1] if at_knot else fk(0.5 * (X[:, k] + X[:, k + 1]))
                for e in range(n):
                    d = out[2 * e] - P_gpts[:, (phase * G + j) * n + e]
                    guide += ca.dot(d, d)
        J += P_gw * guide / (2 * G * n)
        P_guide = ca.vertcat(ca.vec(P_gpts), P_gw)

    # separation at the knots and half-way between them (angles averaged: the spline through
    # the knots passes close to that mid-point, and verification re-checks densely)
    sep_fk = list(knot_fk)
    if n > 1 and structure.midpoints:
        sep_fk += mid_fk
    g = []
    for out in sep_fk:
        for a in range(n):
            for b in range(a + 1, n):
                d = out[2 * a] - out[2 * b]
                g.append(ca.dot(d, d) - P_dmin**2)
    n_sep = len(g)
    steps = ca.vec(X[:, 1:] - X[:, :-1]) if structure.step_limits else ca.SX.zeros(0, 1)
    S = structure.collision_slots
    P_col = ca.SX.sym("p_col", 2 * nv, S * (K - 1))
    rows = [
        ca.dot(P_col[:nv, k * S + j], X[:, k]) + ca.dot(P_col[nv:, k * S + j], X[:, k + 1])
        for k in range(K - 1)
        for j in range(S)
    ]
    g_all = ca.vertcat(*g, steps, *rows)
    P = ca.vertcat(ca.vec(P_pos), ca.vec(P_ori), P_w, P_rest, P_dmin, ca.vec(P_col), P_img, P_guide)
    x = ca.vec(X)
    nlp = {"x": x, "p": P, "f": J, "g": g_all}
    ipopt = dict(IPOPT_DEFAULTS)
    ipopt.update(options or {})
    cached = False
    if structure.jit:
        solver, cached = compiled_solver("gesture", x, P, J, g_all, ipopt)
    else:
        solver = ca.nlpsol(
            "gesture", "ipopt", nlp, {"expand": True, "print_time": False, "ipopt": ipopt}
        )
    dt = time.perf_counter() - t0
    log.info("built NLP K=%d M=%d n=%d nv=%d in %.2f s", K, M, n, nv, dt)
    return Transcription(
        structure, solver, nv, int(P.shape[0]), n_sep, int(steps.shape[0]), dt, cached
    )


@functools.lru_cache(maxsize=32)
def _cached(robot: Robot, structure: Structure, opts: tuple) -> Transcription:
    return build(robot, structure, dict(opts))


def solvers_built() -> int:
    """How many solvers this process has built so far (a reused one does not count)."""
    return _cached.cache_info().misses


def get_transcription(robot: Robot, structure: Structure, options: dict | None = None):
    """The NLP for a structure, built once and reused (an in-process cache of 32 solvers)."""
    return _cached(robot, structure, tuple(sorted((options or {}).items())))


def pack_image(tr: Transcription, term) -> np.ndarray:
    """The image-plane block of the parameter vector (empty without the term).

    Args:
        tr: the transcription.
        term: an :class:`optgesture.legibility.cost.ImageTerm`, or None.

    """
    if not tr.structure.image_plane:
        return np.zeros(0)
    M, n, K = tr.structure.n_tuples, tr.structure.n_effectors, tr.structure.knots
    qg = np.asarray(term.goal_matrices, float).reshape(M * n, 9).T
    mid = np.asarray(term.mid_targets, float).reshape((K - 1) * n, 3).T
    qm = np.asarray(term.mid_projectors, float).reshape((K - 1) * n, 9).T
    return np.concatenate(
        [
            qg.ravel(order="F"),
            mid.ravel(order="F"),
            qm.ravel(order="F"),
            [term.weight, term.chord_weight],
        ]
    )


def pack_guide(tr: Transcription, guide) -> np.ndarray:
    """The phase guide's block of the parameter vector (empty without it).

    Args:
        tr: the transcription.
        guide: an :class:`optgesture.nlp.transitions.PhaseGuide`, or None.

    """
    if not tr.structure.phase_guide:
        return np.zeros(0)
    pts = np.asarray(guide.points, float).reshape(-1, 3).T
    return np.concatenate([pts.ravel(order="F"), [guide.weight]])


def pack_parameters(
    tr: Transcription,
    positions: np.ndarray,
    orientations: np.ndarray,
    weights: dict[str, float],
    rest: np.ndarray,
    min_distance: float,
) -> np.ndarray:
    """The parameter vector for one problem.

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
        ori = np.asarray(orientations, float).reshape(M * n, 3, 3).transpose(0, 2, 1)
        ori = ori.reshape(M * n, 9).T
    elif tr.structure.orientation == "axis":
        ori = np.asarray(orientations, float).reshape(M * n, 3).T
    else:
        ori = np.zeros((3, M * n))
    w = np.array([weights[k] for k in WEIGHT_NAMES], float)
    p = np.concatenate([pos.ravel(order="F"), ori.ravel(order="F"), w, rest, [min_distance]])
    return p
