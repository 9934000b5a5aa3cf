"""Grouping world-frame goals into n-tuples, one goal per end-effector.

n == 2: the points are split into equal halves by the sagittal plane: sorted by signed
distance (stable, so ties go by index) and the N/2 most positive go to the effector with the
larger ``effector_sides`` value. Halves are paired by optimal assignment: ``mirror`` minimizes
the distance between a point and the mirror image of its partner, ``nearest`` the plain
distance, ``auto`` uses ``mirror`` if the median mirror mismatch of the optimal mirror pairing
is below ``mirror_tol`` and ``nearest`` otherwise. ``separated`` is ``mirror`` plus
:data:`SHORTFALL_WEIGHT` times how far a pair falls short of ``separation``: pairs near the
plane, which mirror pairing makes too close for both hands, are swapped for partners far
enough apart (small robots, small objects). ``auto`` takes ``separated`` when more than
:data:`AUTO_SEPARATED` of the mirror pairs are closer than ``separation`` (bundled PR2 and
Baxter problems: at most 58%; Pepper's and NAO's reference balls: 94%). n == 1: 1-tuples.
n > 2: points are cut into n slabs along the plane normal, slab k going to the effector with
the k-th largest ``effector_sides`` value, and slabs are chained by optimal (``nearest``)
assignment, slab to slab.

The goal set is built in :mod:`optgesture.goals.build`; the order in which the tuples are
traced is found by :mod:`optgesture.goals.ordering`.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.distance import cdist

from optgesture.errors import UnknownNameError, short_repr
from optgesture.goals.goalset import GoalError
from optgesture.goals.poses import ArrayLike3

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


def group_tuples(  # 8 parameters: the points, the hands' sides, the sagittal plane, the method's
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

    The methods are described in the module's docstring.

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
    points, n, count = _checked(points, n_effectors, method)
    if n == 1:
        return np.arange(count)[:, None]
    sides = np.asarray(effector_sides, dtype=float)
    if sides.shape != (n,) or len(np.unique(sides)) != n:
        raise GoalError(f"effector_sides must be {n} distinct values, got {sides.tolist()}")
    if n > 2 and method == "mirror":
        raise GoalError(f"grouping method 'mirror' needs 2 effectors, got {n}", "grouping")
    dist, normal = _signed_distances(points, sagittal_point, sagittal_normal)
    slabs = np.argsort(-dist, kind="stable").reshape(n, count // n)  # most positive first
    by_side = np.argsort(-sides, kind="stable")  # effector receiving slab k
    out = np.empty((count // n, n), dtype=int)
    if n == 2:
        pos, neg = slabs
        p, q = points[pos], points[neg]
        mirrored = q - 2.0 * dist[neg][:, None] * normal
        tol = mirror_tol
        if tol is None:
            tol = MIRROR_TOL_FRACTION * float(np.linalg.norm(np.ptp(points, axis=0)))
        rows, cols = _pair_halves(p, q, mirrored, method, tol, separation)
        out[:, by_side[0]], out[:, by_side[1]] = pos[rows], neg[cols]
    else:
        for k, chain in enumerate(_chained(points, slabs)):
            out[:, by_side[k]] = chain
    return out[np.lexsort(out.T[::-1])]


def _chained(points: np.ndarray, slabs: np.ndarray) -> list[np.ndarray]:
    """Per slab, its points in the first slab's row order: each chained to the one before."""
    chain = slabs[0]
    chains = [chain]
    for k in range(1, len(slabs)):
        rows, cols = linear_sum_assignment(cdist(points[chain], points[slabs[k]]))
        chain = np.empty_like(chain)
        chain[rows] = slabs[k][cols]
        chains.append(chain)
    return chains


def _checked(points: np.ndarray, n_effectors: int, method: str) -> tuple[np.ndarray, int, int]:
    """The points (N, 3) as floats, n and N, checked for :func:`group_tuples`."""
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
            f"use {valid_count_hint(count, n)}",
            "points",
        )
    return points, n, count


def _pair_halves(  # 6 parameters: the halves, one mirrored, and the method's settings
    p: np.ndarray,
    q: np.ndarray,
    mirrored: np.ndarray,
    method: str,
    tol: float,
    separation: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Which point of ``q`` pairs with each of ``p`` (assignment rows and columns).

    Args:
        p: (M, 3) the positive half [m].
        q: (M, 3) the negative half [m].
        mirrored: (M, 3) ``q`` mirrored in the sagittal plane [m].
        method: the grouping method (see :func:`group_tuples`).
        tol: median mirror mismatch [m] below which ``auto`` mirrors.
        separation: the least distance ``separated`` aims for [m].

    """
    if method == "separated":
        return _separated(p, q, mirrored, separation)
    if method == "nearest":
        return linear_sum_assignment(cdist(p, q))
    cost = cdist(p, mirrored)
    rows, cols = linear_sum_assignment(cost)
    mismatch = float(np.median(cost[rows, cols]))
    use_mirror = method == "mirror" or mismatch < tol
    logger.debug("median mirror mismatch %.4g m, tol %.4g m", mismatch, tol)
    if method == "auto" and use_mirror and separation > 0:
        short = np.linalg.norm(p[rows] - q[cols], axis=1) < separation
        if short.mean() > AUTO_SEPARATED:  # a small object: most pairs too close
            logger.debug("%.0f%% of mirror pairs too close: separated", 100 * short.mean())
            return _separated(p, q, mirrored, separation)
    return (rows, cols) if use_mirror else linear_sum_assignment(cdist(p, q))


def _separated(
    p: np.ndarray, q: np.ndarray, mirrored: np.ndarray, separation: float
) -> tuple[np.ndarray, np.ndarray]:
    """The ``separated`` pairing: mirror mismatch plus the weighted shortfall of separation."""
    shortfall = np.maximum(0.0, separation - cdist(p, q))
    cost = cdist(p, mirrored) + SHORTFALL_WEIGHT * shortfall
    return linear_sum_assignment(cost)
