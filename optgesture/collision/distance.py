"""Coal distances of geometry pairs over many configurations, culled by bounding spheres.

A pair is only handed to Coal where its bounding spheres are closer than a cutoff; elsewhere
the sphere distance stands in as a lower bound. On meshes, the hull distance (a lower bound of
the mesh distance, since each hull contains its mesh) culls further before the expensive
mesh-mesh query.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from optgesture.collision.geometry import Geometry, sphere_centres, sphere_distances

if TYPE_CHECKING:
    from optgesture.robot.model import Robot

log = logging.getLogger(__name__)

LEVELS = ("hull", "mesh")
MAX_CONTACTS = 16
TOUCH = 1e-12  # [m] reported depth of intersecting meshes whose contacts say nothing deeper


class PairDistances:
    """Signed distances of a robot's candidate geometry pairs (``geometry.*.collisionPairs``).

    Args:
        robot: the robot.
        geometry: its geometry, with the candidate pairs added to both geometry models.

    """

    def __init__(self, robot: Robot, geometry: Geometry) -> None:
        self.robot = robot
        self.geometry = geometry
        pairs = geometry.hulls.collisionPairs
        self.first = np.array([cp.first for cp in pairs], dtype=int)
        self.second = np.array([cp.second for cp in pairs], dtype=int)
        self._data = robot.model.createData()
        self._gdata = {
            "hull": pin.GeometryData(geometry.hulls),
            "mesh": pin.GeometryData(geometry.meshes),
        }
        for gd in self._gdata.values():
            for req in gd.distanceRequests:
                req.enable_signed_distance = True
        for req in self._gdata["mesh"].collisionRequests:
            req.enable_contact = True
            req.num_max_contacts = MAX_CONTACTS
        self.queries = 0
        self.last_hull: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def lower_bounds(self, Q: np.ndarray, pairs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bounding sphere distances of the pairs, and how far each pair can close per step.

        Returns:
            ``(lower, steps)``: (T, P) sphere distances [m] and (T - 1, P) bounds on how much
            each pair's distance can shrink from one configuration to the next [m].

        """
        first, second = self.first[pairs], self.second[pairs]
        centres, steps = sphere_centres(self.robot, self.geometry, Q)
        lower = sphere_distances(self.geometry, centres, first, second)
        return lower, steps[:, first] + steps[:, second]

    def _mesh_depth(self, index: int) -> float | None:
        """Coal's deepest contact estimate (< 0) if the meshes intersect, else None."""
        gdata = self._gdata["mesh"]
        pin.computeCollision(self.geometry.meshes, gdata, index)
        res = gdata.collisionResults[index]
        if not res.isCollision():
            return None
        depths = [c.penetration_depth for c in res.getContacts()]
        return min(min(depths, default=-TOUCH), -TOUCH)

    def row(
        self, q: np.ndarray, indices: np.ndarray, level: str, hint: np.ndarray | None = None
    ) -> list[float]:
        """Signed distances of geometry pairs at one configuration.

        Args:
            q: (nq,) configuration of the reduced model.
            indices: indices into the geometry models' collision pairs.
            level: "hull" or "mesh".
            hint: lower bounds of the distances (hull distances); on meshes, pairs whose
                bound is negative are tested for intersection before their distance is asked.

        Returns:
            The distances [m]. Coal gives 0 for intersecting meshes; those get the contacts'
            (triangle-level) penetration estimate, of which only the sign is exact.

        """
        gmodel = self.geometry.hulls if level == "hull" else self.geometry.meshes
        gdata = self._gdata[level]
        pin.updateGeometryPlacements(self.robot.model, self._data, gmodel, gdata, q)
        self.queries += len(indices)
        if level == "hull":
            return [pin.computeDistance(gmodel, gdata, i).min_distance for i in indices.tolist()]
        out = []
        for n, i in enumerate(indices.tolist()):
            d = self._mesh_depth(i) if hint is not None and hint[n] < 0 else None
            if d is None:
                d = pin.computeDistance(gmodel, gdata, i).min_distance
                if d <= 0.0:
                    d = self._mesh_depth(i) or 0.0  # None: touching
            out.append(d)
        return out

    def evaluate(
        self, Q: np.ndarray, pairs: np.ndarray, mask: np.ndarray, level: str, out: np.ndarray
    ) -> None:
        """Compute the distances of the masked (sample, pair) entries into ``out``.

        Args:
            Q: (T, nq) configurations of the reduced model.
            pairs: (P,) indices into the geometry models' collision pairs.
            mask: (T, P) entries to compute.
            level: "hull" or "mesh".
            out: (T, P) array that receives the distances [m].

        """
        for k in np.flatnonzero(mask.any(axis=1)):
            cols = np.flatnonzero(mask[k])
            out[k, cols] = self.row(Q[k], pairs[cols], level, out[k, cols])

    def sweep(
        self,
        Q: np.ndarray,
        pairs: np.ndarray,
        lower: np.ndarray,
        steps: np.ndarray | None,
        cutoff: float,
        level: str,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Query Coal wherever the lower bound is below ``cutoff``; tighten ``lower`` in place.

        With ``steps`` (consecutive configurations of a trajectory), the last exact distance
        of a pair, minus how far the pair can have closed since, is a lower bound too: pairs
        that stay far apart are not queried at every sample.

        Returns:
            ``(D, exact)``: (T, P) distances [m] (a lower bound >= cutoff where not exact)
            and the mask of exact entries.

        """
        if steps is None:
            exact = lower < cutoff
            D = lower.copy()
            self.evaluate(Q, pairs, exact, level, D)
            return D, exact
        D = np.empty_like(lower)
        exact = np.zeros(lower.shape, dtype=bool)
        bound = np.full(lower.shape[1], -np.inf)
        for k in range(len(Q)):
            if k > 0:
                bound -= steps[k - 1]
            np.maximum(lower[k], bound, out=lower[k])
            D[k] = lower[k]
            cols = np.flatnonzero(lower[k] < cutoff)
            if cols.size:
                D[k, cols] = self.row(Q[k], pairs[cols], level, lower[k, cols])
                exact[k, cols] = True
                bound[cols] = D[k, cols]
        return D, exact

    def distances(
        self,
        Q: np.ndarray,
        pairs: np.ndarray,
        cutoff: float,
        level: str,
        coherent: bool = False,
        mesh_cutoff: float | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Distances of the pairs at every configuration, exact wherever below ``cutoff``.

        Args:
            Q: (T, nq) configurations.
            pairs: (P,) indices into the geometry models' collision pairs.
            cutoff: entries whose lower bound is below it are computed by Coal [m].
            level: "hull" (convex proxies) or "mesh" (original shapes).
            coherent: the configurations are consecutive samples of a trajectory.
            mesh_cutoff: on meshes, the cutoff of the mesh queries (default ``cutoff``) [m].

        Returns:
            ``(D, exact, lower)``: (T, P) distances [m] (exact where ``exact``, a lower bound
            >= cutoff elsewhere), the mask of exact entries, and the (T, P) lower bounds of
            the distances at ``level`` [m]. On meshes, :attr:`last_hull` keeps the hull
            ``(D, exact, lower)`` the mesh queries were culled with.

        """
        lower, steps = self.lower_bounds(Q, pairs)
        steps = steps if coherent else None
        D, exact = self.sweep(Q, pairs, lower, steps, cutoff, "hull")
        self.last_hull = (D, exact, lower)
        if level == "mesh":
            lower = D.copy()  # hull distances bound the mesh distances from below
            cut = cutoff if mesh_cutoff is None else mesh_cutoff
            D, exact = self.sweep(Q, pairs, lower, steps, cut, "mesh")
        return D, exact, lower


def refine_minimum(
    D: np.ndarray,
    exact: np.ndarray,
    lower: np.ndarray,
    columns: np.ndarray,
    evaluate: Callable[[np.ndarray], None],
    chunk: int = 32,
) -> None:
    """Make the minimum of ``D[:, columns]`` exact (branch and bound on the lower bounds).

    Entries are computed in increasing order of their lower bound until no uncomputed entry
    can be below the smallest computed one. ``evaluate(mask)`` must fill ``D`` and ``exact``.
    """
    sub_exact = exact[:, columns]
    best = D[:, columns][sub_exact].min() if sub_exact.any() else np.inf
    sub_lower = lower[:, columns]
    rows, cols = np.nonzero(~sub_exact & (sub_lower < best))
    cols, bounds = columns[cols], sub_lower[rows, cols]
    while rows.size:
        near = np.argpartition(bounds, chunk)[:chunk] if rows.size > chunk else slice(None)
        mask = np.zeros(D.shape, dtype=bool)
        mask[rows[near], cols[near]] = True
        evaluate(mask)
        best = min(best, float(D[rows[near], cols[near]].min()))
        keep = ~mask[rows, cols] & (bounds < best)
        rows, cols, bounds = rows[keep], cols[keep], bounds[keep]
