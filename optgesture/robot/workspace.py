"""Each arm's reachable workspace, sampled, and a gesture space where both hands reach.

The workspace of a hand is sampled by forward kinematics at random arm angles (uniform within
the limits, the other arms at rest), voxelized, and closed morphologically (random samples
leave holes in a solid workspace), less the voxels within the margin of the body. A *gesture
space* is a ball, centred on the robot's sagittal plane, whose surface points are reached with
the margin by the hand on their side of the plane, except those closer to the plane than half
the minimum hand distance (no solve reaches those exactly: the hands would meet): the largest
such ball, and among balls of that size the one closest to the hands at rest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from optgesture.robot.model import Robot

CELLS = 40  # voxels along the workspace's largest extent


@dataclass(frozen=True)
class Workspace:
    """The sampled workspace of each hand, as occupancy grids.

    Attributes:
        origin: (3,) base-frame position of voxel (0, 0, 0)'s centre [m].
        voxel: edge of a voxel [m].
        reach: per hand, a boolean grid of the voxels its tool frame reaches (closed).
        samples: per hand, (N, 3) the sampled tool positions [m].
        margin: how far the grids keep inside the sampled boundary and away from the body
            [m] (:func:`within_margin`; 0: as sampled).

    """

    origin: np.ndarray
    voxel: float
    reach: tuple[np.ndarray, ...]
    samples: tuple[np.ndarray, ...]
    margin: float = 0.0

    def index(self, points: np.ndarray) -> np.ndarray:
        """(k, 3) voxel indices of points (possibly outside the grid)."""
        return np.floor((np.asarray(points) - self.origin) / self.voxel + 0.5).astype(int)

    def reached(self, hand: int, points: np.ndarray) -> np.ndarray:
        """(k,) whether each point lies in the hand's workspace."""
        grid = self.reach[hand]
        idx = self.index(points)
        inside = np.all((idx >= 0) & (idx < np.array(grid.shape)), axis=1)
        out = np.zeros(len(idx), dtype=bool)
        out[inside] = grid[tuple(idx[inside].T)]
        return out


def _ball(r: int) -> np.ndarray:
    g = np.arange(-r, r + 1)
    return (g[:, None, None] ** 2 + g[None, :, None] ** 2 + g[None, None, :] ** 2) <= r * r


def sample_workspace(robot: Robot, n: int = 100000, seed: int = 0) -> Workspace:
    """Sample each hand's reachable positions (see the module's docstring).

    The grid has :data:`CELLS` voxels along the sampled workspace's largest extent (PR2: 4.4
    cm, iCub: 1.3 cm): finer grids leave holes that ``n`` random samples do not fill.

    Args:
        robot: the robot.
        n: random configurations per arm.
        seed: the random generator's seed.

    """
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    samples = []
    for e in range(robot.n_effectors):
        A = np.tile(robot.rest, (n, 1))
        cols = list(robot.effector_joints[e])
        A[:, cols] = rng.uniform(lo[cols], hi[cols], size=(n, len(cols)))
        samples.append(robot.effector_positions(A)[:, e])
    allp = np.vstack(samples)
    voxel = float(np.max(allp.max(axis=0) - allp.min(axis=0))) / CELLS
    origin = allp.min(axis=0) - 3 * voxel
    shape = tuple(np.ceil((allp.max(axis=0) + 3 * voxel - origin) / voxel).astype(int) + 1)
    grids = []
    for pts in samples:
        g = np.zeros(shape, dtype=bool)
        idx = np.floor((pts - origin) / voxel + 0.5).astype(int)
        g[tuple(idx.T)] = True
        g = ndimage.binary_closing(g, _ball(1), iterations=2, border_value=0)
        grids.append(ndimage.binary_fill_holes(g))
    return Workspace(origin, voxel, tuple(grids), tuple(samples))


def _sphere_points(n: int = 200) -> np.ndarray:
    """Evenly spread unit vectors (a Fibonacci sphere)."""
    k = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * k / n)
    theta = np.pi * (1 + 5**0.5) * k
    return np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], 1)


@dataclass(frozen=True)
class GestureSpace:
    """A proposed gesture space: centre [m], size (diameter) [m], and the margin used [m]."""

    centre: np.ndarray
    size: float
    margin: float


def _sides(robot: Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The sagittal plane (point, unit normal) and each hand's side of it at rest (+-1).

    A one-armed robot gestures on its arm's side: its plane is the sagittal plane moved to
    the hand at rest.
    """
    sag = robot.config.sagittal
    normal = np.asarray(sag.normal, float) / np.linalg.norm(sag.normal)
    point = np.asarray(sag.point, float)
    rest = robot.effector_positions(robot.rest[None])[0]
    if robot.n_effectors == 1:
        point = point + ((rest[0] - point) @ normal) * normal
    return point, normal, np.sign((rest - point) @ normal)


def within_margin(workspace: Workspace, margin: float, body: np.ndarray) -> Workspace:
    """The workspace ``margin`` [m] inside its boundary and away from the body.

    Args:
        workspace: the sampled workspace.
        margin: how far inside [m].
        body: a boolean grid of the workspace's shape: the voxels within ``margin`` of the
            robot's body (:func:`optgesture.collision.occupancy.body_occupancy`).

    """
    r = max(1, int(np.ceil(margin / workspace.voxel)))
    grids = [ndimage.binary_erosion(g, _ball(r), border_value=0) & ~body for g in workspace.reach]
    return Workspace(workspace.origin, workspace.voxel, tuple(grids), workspace.samples, margin)


Sides = tuple[np.ndarray, np.ndarray, np.ndarray]


def _traced(robot: Robot, ws: Workspace, centre: np.ndarray, radius: float, sides: Sides) -> bool:
    """Whether every point of the sphere is reached by the hand on its side (see module)."""
    point, normal, side = sides
    pts = centre + radius * _UNITS
    s = (pts - point) @ normal
    if robot.n_effectors == 1:
        return bool(ws.reached(0, pts).all())
    # the band the hands cannot both enter: its targets are constrained by the separation
    band = 0.5 * robot.config.min_effector_distance
    for e in range(robot.n_effectors):
        mine = (side[e] * s) > band
        if not ws.reached(e, pts[mine]).all():
            return False
    return True


_UNITS = _sphere_points()


def traces(robot: Robot, workspace: Workspace, centre: np.ndarray, radius: float) -> bool:
    """Whether both hands trace a ball of ``radius`` [m] at ``centre`` in the workspace.

    Pass the workspace through :func:`within_margin` first, for a margin to spare.
    """
    return _traced(robot, workspace, np.asarray(centre, float), radius, _sides(robot))


def propose_gesture_space(
    robot: Robot, workspace: Workspace, min_size: float = 0.04
) -> GestureSpace | None:
    """The largest ball both hands trace in the workspace (None: none of ``min_size`` [m]).

    Pass the workspace through :func:`within_margin` for a margin to spare. Centres are tried
    on the sagittal plane (a one-armed robot's: through its hand at rest, :func:`_sides`) over
    the voxels either hand reaches; the radius is found by
    bisection (to 2.5 mm); ties go to the centre closest to the hands at rest.
    """
    sides = _sides(robot)
    point, normal, _ = sides
    either = np.argwhere(np.logical_or.reduce(workspace.reach))
    if len(either) == 0:
        return None
    cands = workspace.origin + either * workspace.voxel
    cands = cands - np.outer((cands - point) @ normal, normal)
    cands = np.unique(np.round(cands / workspace.voxel).astype(int), axis=0) * workspace.voxel
    mid = robot.effector_positions(robot.rest[None])[0].mean(axis=0)
    best: tuple[float, float, np.ndarray] | None = None
    for c in cands:
        if not _traced(robot, workspace, c, min_size / 2, sides):
            continue
        lo, hi = min_size / 2, 0.6
        while hi - lo > 0.0025:
            m = 0.5 * (lo + hi)
            lo, hi = (m, hi) if _traced(robot, workspace, c, m, sides) else (lo, m)
        key = (round(lo, 3), -float(np.linalg.norm(c - mid)))
        if best is None or key > (best[0], best[1]):
            best = (key[0], key[1], c)
    if best is None:
        return None
    return GestureSpace(best[2], 2 * best[0], workspace.margin)
