"""Independent collision check of a joint trajectory with Coal (no optimizer involved).

The trajectory is sampled at >= ``rate`` Hz (linear interpolation of the joint angles where the
given samples are sparser) and every active link pair of the robot's verification model (no
sampled filter: :func:`optgesture.collision.model.verification_model`) is checked
at every sample, on the convex hulls or on the original meshes. Pairs whose bounding spheres are
farther apart than the margin plus :data:`CULL` are not handed to Coal; the minimum distance of
each pair group is then made exact by branch and bound on the sphere (and hull) lower bounds.

Signed distances: Coal's GJK/EPA gives the penetration depth of intersecting convex shapes
(hulls, primitives). Intersecting *meshes* have no volume depth; their distance is Coal's
deepest triangle-contact estimate, of which only the sign is exact. Meshes are surfaces: a mesh
entirely inside another, without their surfaces crossing, is not seen on meshes (the hulls,
which contain their meshes, catch it).
"""

from __future__ import annotations

import logging
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from optgesture.collision.bounds import RELATIVE, refine_minimum
from optgesture.collision.distance import LEVELS
from optgesture.collision.model import CollisionModel, verification_model
from optgesture.collision.report import GROUPS, CollisionReport, GroupMinimum, Interval
from optgesture.errors import OptGestureError, UnknownNameError

if TYPE_CHECKING:
    from optgesture.robot.model import Robot

log = logging.getLogger(__name__)

CULL = 0.05  # [m] beyond the margin: pairs whose spheres are farther apart are not queried


def resample(times: np.ndarray, angles: np.ndarray, rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Samples at >= ``rate`` Hz: the given ones if dense enough, else a uniform grid.

    Args:
        times: (T,) increasing sample times [s].
        angles: (T, nv) joint angles [rad].
        rate: minimum sampling rate [Hz].

    """
    if len(times) < 2 or np.max(np.diff(times)) <= (1.0 + 1e-9) / rate:
        return times, angles
    n = int(np.ceil((times[-1] - times[0]) * rate - 1e-9)) + 1
    grid = np.linspace(times[0], times[-1], n)
    cols = [np.interp(grid, times, angles[:, j]) for j in range(angles.shape[1])]
    return grid, np.column_stack(cols)


def subsample(times: np.ndarray, angles: np.ndarray, rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Every k-th sample of a dense trajectory, k as large as keeps >= ``rate`` Hz (end kept).

    Args:
        times: (T,) increasing sample times [s].
        angles: (T, nv) joint angles [rad].
        rate: minimum sampling rate [Hz].

    """
    times, angles = np.asarray(times, float), np.asarray(angles, float)
    if len(times) < 2:
        return times, angles
    stride = max(1, int(np.floor((1.0 / rate) / float(np.max(np.diff(times))) + 1e-9)))
    keep = np.unique(np.r_[np.arange(0, len(times), stride), len(times) - 1])
    return times[keep], angles[keep]


def _validate(robot: Robot, times: Any, angles: Any, rate: float, level: str) -> tuple:
    if level not in LEVELS:
        raise UnknownNameError("collision check level", level, "levels are", LEVELS, verb="")
    t = np.asarray(times, dtype=float).reshape(-1)
    a = np.asarray(angles, dtype=float)
    if a.ndim != 2 or a.shape != (len(t), robot.nv):
        raise OptGestureError(
            f"angles must be ({len(t)}, {robot.nv}) for {len(t)} times, got {a.shape}"
        )
    if len(t) == 0 or not (np.all(np.isfinite(t)) and np.all(np.isfinite(a))):
        raise OptGestureError("times and angles must be finite and non-empty")
    if np.any(np.diff(t) <= 0):
        raise OptGestureError("times must be strictly increasing")
    if not rate > 0:
        raise OptGestureError(f"rate must be > 0 Hz, got {rate}")
    return t, a


class _Level:
    """The distances at one level, with exact group minima (branch and bound)."""

    def __init__(
        self,
        model: CollisionModel,
        Q: np.ndarray,
        times: np.ndarray,
        level: str,
        D: np.ndarray,
        exact: np.ndarray,
        lower: np.ndarray,
    ) -> None:
        self.model, self.times = model, times
        dist = model.evaluator

        def evaluate(rows: np.ndarray, cols: np.ndarray) -> None:
            dist.evaluate_entries(Q, model.active, rows, cols, level, D)
            exact[rows, cols] = True

        def hull_bound(rows: np.ndarray, cols: np.ndarray) -> None:
            """The convex hulls' distances: each contains its mesh, so they bound it below."""
            H = lower.copy()
            dist.evaluate_entries(Q, model.active, rows, cols, "hull", H)
            lower[rows, cols] = np.maximum(lower[rows, cols], H[rows, cols])

        group_of = np.array([model.pairs[p][2] for p in model.active_pair], dtype=object)
        self.minima: dict[str, GroupMinimum] = {}
        for g in GROUPS:
            cols = np.flatnonzero(group_of == g)
            if cols.size == 0:
                continue
            # the meshes: to a share of the minimum (bounds.RELATIVE), the hulls' distances
            # bounding them first; the hulls exactly
            mesh = level == "mesh"
            refine_minimum(
                D,
                exact,
                lower,
                cols,
                evaluate,
                relative=RELATIVE if mesh else 0.0,
                bound=hull_bound if mesh else None,
            )
            sub = np.where(exact[:, cols], D[:, cols], np.inf)
            k, c = np.unravel_index(int(np.argmin(sub)), sub.shape)
            la, lb, _ = model.pairs[model.active_pair[cols[c]]]
            self.minima[g] = GroupMinimum(g, float(sub[k, c]), float(times[k]), (la, lb))
        # geometry pairs are sorted by link pair: the minimum over each run of columns
        starts = np.flatnonzero(np.diff(model.active_pair, prepend=-1))
        self.per_link = np.minimum.reduceat(D, starts, axis=1) if len(starts) else D[:, :0]

    def intervals(self, below: float) -> list[Interval]:
        """Per link pair, the intervals of samples closer than ``below`` [m], by start."""
        out = []
        times, per_link = self.times, self.per_link
        for c in np.flatnonzero((per_link < below).any(axis=0)):
            d = per_link[:, c]
            flag = np.concatenate([[False], d < below, [False]])
            starts = np.flatnonzero(~flag[:-1] & flag[1:])
            ends = np.flatnonzero(flag[:-1] & ~flag[1:]) - 1
            a, b, group = self.model.pairs[c]
            for s, e in zip(starts, ends, strict=True):
                k = s + int(np.argmin(d[s : e + 1]))
                out.append(
                    Interval(
                        (a, b),
                        group,
                        float(times[s]),
                        float(times[e]),
                        float(d[k]),
                        float(times[k]),
                    )
                )
        return sorted(out, key=lambda iv: (iv.start, iv.pair))


def check_trajectory(
    robot: Robot,
    times: Any,
    angles: Any,
    rate: float = 100.0,
    level: str = "hull",
    model: CollisionModel | None = None,
) -> CollisionReport:
    """Check a joint trajectory for collisions between the arms and with the body.

    Args:
        robot: the robot.
        times: (T,) strictly increasing sample times [s].
        angles: (T, nv) joint angles in ``robot.joint_names`` order [rad or m].
        rate: minimum sampling rate of the check [Hz]; sparser trajectories are interpolated
            linearly in the joint angles.
        level: "hull" (convex hulls; fast, conservative) or "mesh" (the original shapes).
        model: the collision model; default: the robot's :func:`verification_model` (pairs
            computed from its kinematics, none read from the on-disk pair cache).

    Returns:
        The report: minimum distance per pair group (time and pair), penetration and margin
        intervals, ``passed`` (no penetration) and ``passed_margin``.

    Raises:
        OptGestureError: malformed times or angles, or an unknown level.

    """
    start = time.perf_counter()
    t, a = _validate(robot, times, angles, rate, level)
    model = model if model is not None else verification_model(robot)
    t, a = resample(t, a, rate)
    queries = model.evaluator.queries
    hull, found = _levels(model, robot.configurations(a), t, level)
    report = CollisionReport(
        robot=robot.name,
        level=level,
        margin=model.margin,
        n_samples=len(t),
        rate=float(1.0 / np.max(np.diff(t))) if len(t) > 1 else float(rate),
        n_pairs={g: sum(p[2] == g for p in model.pairs) for g in GROUPS},
        minima=found.minima,
        penetrations=found.intervals(0.0),
        margin_violations=found.intervals(model.margin),
        hull_minima=hull.minima,
        hull_penetrations=hull.intervals(0.0),
        queries=model.evaluator.queries - queries,
        elapsed=time.perf_counter() - start,
    )
    _log(report)
    return report


def _levels(
    model: CollisionModel, Q: np.ndarray, times: np.ndarray, level: str
) -> tuple[_Level, _Level]:
    """The hulls' distances and the level's (the same object at level hull), minima exact.

    Args:
        model: the collision model.
        Q: (T, nq) configurations.
        times: (T,) their times [s].
        level: "hull" or "mesh".

    """
    dist = model.evaluator
    D, exact, lower = dist.distances(
        Q, model.active, model.margin + CULL, level, coherent=True, mesh_cutoff=model.margin
    )
    hull = _Level(model, Q, times, "hull", *dist.last_hull)
    return hull, hull if level == "hull" else _Level(model, Q, times, level, D, exact, lower)


def _log(report: CollisionReport) -> None:
    """Log the check's outcome in one line."""
    log.info(
        "collision check of %s on %ss: %d samples, min distance %.4f m, %d penetrations, "
        "%d Coal queries, %.1f ms",
        report.robot,
        report.level,
        report.n_samples,
        report.min_distance,
        len(report.penetrations),
        report.queries,
        1e3 * report.elapsed,
    )
