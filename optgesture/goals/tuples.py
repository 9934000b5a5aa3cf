"""Grouping world-frame goals into n-tuples (one goal per end-effector), and the goal set.

The order in which the tuples are traced is found by ``optgesture.goals.ordering``.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

from optgesture.errors import UnknownNameError, short_repr
from optgesture.goals.goalset import GoalError, GoalSet
from optgesture.goals.ordering import order_tuples
from optgesture.goals.poses import ArrayLike3, goal_rotations, place_samples

if TYPE_CHECKING:
    from optgesture.shapes.samples import Samples

logger = logging.getLogger(__name__)

GROUPING_METHODS = ("auto", "mirror", "nearest", "separated")
AUTO_SEPARATED = 2 / 3  # "auto": separated when more mirror pairs than this are too close
SHORTFALL_WEIGHT = 10.0  # "separated": metres of mirror mismatch one metre of shortfall costs
#: Default ``mirror_tol`` as a fraction of the point cloud's extent (bounding-box diagonal).
MIRROR_TOL_FRACTION = 0.1
#: Local search is run from this many of the best nearest-neighbour paths (fewer when large).


def valid_count_hint(count: int, n: int) -> str:
    """The valid sample counts nearest ``count`` for ``n`` hands (``N=30 or N=32``)."""
    lo, hi = (count // n) * n, (count // n + 1) * n
    if lo == 0 or hi - count < count - lo:
        return f"N={hi}"
    return f"N={lo}" if count - lo < hi - count else f"N={lo} or N={hi}"


def _signed_distances(
    points: np.ndarray, plane_point: ArrayLike3, plane_normal: ArrayLike3
) -> tuple[np.ndarray, np.ndarray]:
    """Signed distances (N,) [m] of ``points`` to a plane, and the plane's unit normal."""
    normal = np.asarray(plane_normal, dtype=float)
    norm = np.linalg.norm(normal)
    if normal.shape != (3,) or not norm > 1e-12:
        raise GoalError(f"sagittal_normal must be a non-zero (3,) vector, got {short_repr(normal)}")
    normal = normal / norm
    return (points - np.asarray(plane_point, dtype=float)) @ normal, normal


def group_tuples(
    points: np.ndarray,
    n_effectors: int,
    effector_sides: np.ndarray | Sequence[float],
    sagittal_point: ArrayLike3,
    sagittal_normal: ArrayLike3,
    method: str = "auto",
    mirror_tol: float | None = None,
    separation: float = 0.0,
) -> np.ndarray:
    """Group world-frame goal points into n-tuples, one point per end-effector.

    n == 2: the points are split into equal halves by the sagittal plane: sorted by signed
    distance (stable, so ties go by index) and the N/2 most positive go to the effector with
    the larger ``effector_sides`` value. Halves are paired by optimal assignment: ``mirror``
    minimizes the distance between a point and the mirror image of its partner, ``nearest``
    the plain distance, ``auto`` uses ``mirror`` if the median mirror mismatch of the optimal
    mirror pairing is below ``mirror_tol`` and ``nearest`` otherwise. ``separated`` is
    ``mirror`` plus :data:`SHORTFALL_WEIGHT` times how far a pair falls short of
    ``separation``: pairs near the plane, which mirror pairing makes too close for both hands,
    are swapped for partners far enough apart (small robots, small objects). ``auto`` takes
    ``separated`` when more than :data:`AUTO_SEPARATED` of the mirror pairs are closer than
    ``separation`` (bundled PR2 and Baxter problems: at most 58%; Pepper's and NAO's
    reference balls: 94%). n == 1: 1-tuples.
    n > 2: points are cut into n slabs along the plane normal, slab k going to the effector
    with the k-th largest ``effector_sides`` value, and slabs are chained by optimal
    (``nearest``) assignment, slab to slab.

    Args:
        points: goal positions (N, 3) [m], world frame.
        n_effectors: number of end-effectors n (>= 1).
        effector_sides: signed offset of each effector along ``sagittal_normal`` (n,), e.g.
            ``[+1, -1]`` for ``[left, right]``; only the order of the values matters.
        sagittal_point: a point of the robot's sagittal plane (3,) [m], world frame.
        sagittal_normal: plane normal (3,), pointing towards the left effector.
        method: ``"auto"``, ``"mirror"`` (n == 2 only) or ``"nearest"``.
        mirror_tol: median mirror mismatch [m] below which ``auto`` mirrors; default 10% of
            the bounding-box diagonal of ``points``.
        separation: the least distance between a tuple's two points that ``separated``
            aims for [m] (the hands' minimum distance plus the margin).

    Returns:
        Sample indices (M, n) int, M = N / n; column e is effector e. Rows are sorted.

    Raises:
        GoalError: N is not a multiple of n, or bad sides / plane / method for this n.
        UnknownNameError: ``method`` is not one of ``GROUPING_METHODS``.

    """
    if method not in GROUPING_METHODS:
        raise UnknownNameError(
            "grouping method", method, "valid methods are", GROUPING_METHODS, verb=""
        )
    points = np.asarray(points, dtype=float)
    n = int(n_effectors)
    count = points.shape[0]
    if points.ndim != 2 or points.shape[1] != 3:
        raise GoalError(f"points must be (N, 3), got shape {points.shape}")
    if n < 1:
        raise GoalError(f"n_effectors must be >= 1, got {n}")
    if count == 0 or count % n:
        raise GoalError(
            f"{count} points cannot form {n}-tuples: N must be a multiple of n={n}; "
            f"use {valid_count_hint(count, n)}"
        )
    if n == 1:
        return np.arange(count)[:, None]
    sides = np.asarray(effector_sides, dtype=float)
    if sides.shape != (n,) or len(np.unique(sides)) != n:
        raise GoalError(f"effector_sides must be {n} distinct values, got {sides.tolist()}")
    if n > 2 and method == "mirror":
        raise GoalError(f"grouping method 'mirror' needs 2 effectors, got {n}")
    dist, normal = _signed_distances(points, sagittal_point, sagittal_normal)
    slabs = np.argsort(-dist, kind="stable").reshape(n, count // n)  # most positive first
    by_side = np.argsort(-sides, kind="stable")  # effector receiving slab k
    out = np.empty((count // n, n), dtype=int)
    if n == 2:
        pos, neg = slabs
        p, q = points[pos], points[neg]
        mirrored = q - 2.0 * dist[neg][:, None] * normal
        use_mirror = False
        if method == "separated":
            shortfall = np.maximum(0.0, separation - cdist(p, q))
            cost = cdist(p, mirrored) + SHORTFALL_WEIGHT * shortfall
            rows, cols = linear_sum_assignment(cost)
            out[:, by_side[0]], out[:, by_side[1]] = pos[rows], neg[cols]
            return out[np.lexsort(out.T[::-1])]
        if method != "nearest":
            cost = cdist(p, mirrored)
            rows, cols = linear_sum_assignment(cost)
            tol = mirror_tol
            if tol is None:
                tol = MIRROR_TOL_FRACTION * float(np.linalg.norm(np.ptp(points, axis=0)))
            mismatch = float(np.median(cost[rows, cols]))
            use_mirror = method == "mirror" or mismatch < tol
            logger.debug("median mirror mismatch %.4g m, tol %.4g m", mismatch, tol)
            if method == "auto" and use_mirror and separation > 0:
                short = np.linalg.norm(p[rows] - q[cols], axis=1) < separation
                if short.mean() > AUTO_SEPARATED:  # a small object: most pairs too close
                    logger.debug("%.0f%% of mirror pairs too close: separated", 100 * short.mean())
                    return group_tuples(
                        points, n, sides, sagittal_point, sagittal_normal, "separated",
                        mirror_tol, separation,
                    )  # fmt: skip
        if not use_mirror:
            rows, cols = linear_sum_assignment(cdist(p, q))
        out[:, by_side[0]], out[:, by_side[1]] = pos[rows], neg[cols]
    else:
        chain = slabs[0]
        out[:, by_side[0]] = chain
        for k in range(1, n):
            rows, cols = linear_sum_assignment(cdist(points[chain], points[slabs[k]]))
            chain = np.empty_like(chain)
            chain[rows] = slabs[k][cols]
            out[:, by_side[k]] = chain
    return out[np.lexsort(out.T[::-1])]


def _is_int(value: object) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def _check_manual_tuples(manual: Sequence[Sequence[int]], count: int, n: int) -> np.ndarray:
    if len(manual) == 0:
        raise GoalError("manual_tuples is empty")
    used: dict[int, int] = {}
    for t, entry in enumerate(manual):
        if isinstance(entry, str | bytes) or not isinstance(entry, Sequence | np.ndarray):
            raise GoalError(f"manual tuple {t} must be a list of {n} sample indices")
        if len(entry) != n:
            raise GoalError(f"manual tuple {t} has {len(entry)} indices, expected n={n}")
        for index in entry:
            if not _is_int(index):
                raise GoalError(
                    f"manual tuple {t}: sample index {short_repr(index)} is not an integer"
                )
            if not 0 <= index < count:
                raise GoalError(f"manual tuple {t}: sample index {index} out of range [0, {count})")
            if int(index) in used:
                raise GoalError(
                    f"manual tuple {t}: sample {index} already used in tuple {used[int(index)]}"
                )
            used[int(index)] = t
    return np.array([[int(i) for i in entry] for entry in manual], dtype=int)


def _check_order(order: Sequence[int] | np.ndarray, m: int) -> np.ndarray:
    values = list(order)
    bad = [v for v in values if not _is_int(v)]
    if bad:
        raise GoalError(f"order must contain integers, got {short_repr(bad[0])}")
    counts = np.bincount([v for v in values if 0 <= v < m], minlength=m)
    problems = []
    if outside := sorted({int(v) for v in values if not 0 <= v < m}):
        problems.append(f"out of range {outside}")
    if missing := np.flatnonzero(counts == 0).tolist():
        problems.append(f"missing {missing}")
    if duplicated := np.flatnonzero(counts > 1).tolist():
        problems.append(f"duplicated {duplicated}")
    if problems:
        raise GoalError(f"order must be a permutation of range({m}): " + ", ".join(problems))
    return np.asarray(values, dtype=int)


def build_goalset(
    samples: Samples,
    T_world_object: np.ndarray,
    approach_axis: np.ndarray | Sequence[float] | Sequence[Sequence[float]],
    n_effectors: int,
    effector_sides: np.ndarray | Sequence[float],
    sagittal_point: ArrayLike3,
    sagittal_normal: ArrayLike3,
    grouping: str = "auto",
    manual_tuples: Sequence[Sequence[int]] | None = None,
    order: str | Sequence[int] | np.ndarray = "auto",
    up_hint: ArrayLike3 = (0.0, 0.0, 1.0),
    separation: float = 0.0,
) -> GoalSet:
    """Goal poses for all effectors: place samples, group into tuples, order, orient.

    Args:
        samples: object samples (object frame).
        T_world_object: object pose (4, 4) in the world [m].
        approach_axis: tool-frame approach axis, (3,) for all effectors or (n, 3) per effector.
        n_effectors: number of end-effectors n.
        effector_sides: signed offset of each effector along ``sagittal_normal`` (n,).
        sagittal_point: point (3,) [m] on the robot's sagittal plane, world frame.
        sagittal_normal: sagittal plane normal (3,), pointing to the left effector.
        grouping: ``group_tuples`` method, used when ``manual_tuples`` is ``None``.
        manual_tuples: explicit tuples: lists of n sample indices, column e = effector e;
            each sample at most once, not all samples need to be used.
        order: ``"auto"`` (``order_tuples``) or an explicit permutation of ``range(M)``.
        up_hint: world hint for the roll about the approach axis (see ``poses``).
        separation: the hands' minimum distance plus margin [m], for ``separated``.

    Returns:
        The ordered ``GoalSet`` (M tuples of n poses).

    Raises:
        GoalError: bad manual tuples or order, or grouping impossible.

    """
    n = int(n_effectors)
    positions, normals = place_samples(samples, T_world_object)
    axes = np.asarray(approach_axis, dtype=float)
    if axes.shape not in ((3,), (n, 3)):
        raise GoalError(f"approach_axis must be (3,) or ({n}, 3), got shape {axes.shape}")
    axes = np.broadcast_to(axes, (n, 3))
    if manual_tuples is not None:
        tuples = _check_manual_tuples(manual_tuples, len(samples), n)
    else:
        tuples = group_tuples(
            positions,
            n,
            effector_sides,
            sagittal_point,
            sagittal_normal,
            method=grouping,
            separation=separation,
        )
    if isinstance(order, str):
        if order != "auto":
            raise GoalError(
                f"order must be 'auto' or a list of tuple indices, got {short_repr(order)}"
            )
        sequence = order_tuples(positions[tuples])
    else:
        sequence = _check_order(order, len(tuples))
    tuples = tuples[sequence]
    goal_normals = normals[tuples]
    rotations = np.empty(tuples.shape + (3, 3))
    for e in range(n):
        rotations[:, e] = goal_rotations(goal_normals[:, e], axes[e], up_hint)
    return GoalSet(
        positions=positions[tuples], rotations=rotations, normals=goal_normals, indices=tuples
    )
