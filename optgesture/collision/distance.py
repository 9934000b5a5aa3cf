"""Coal distances of geometry pairs over many configurations, culled by bounding spheres.

A pair is only handed to Coal where its bounding spheres are closer than a cutoff; elsewhere
the sphere distance stands in as a lower bound. On meshes, the hull distance (a lower bound of
the mesh distance, since each hull contains its mesh) culls further before the expensive
mesh-mesh query.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from optgesture.collision.bounds import tighten, travel
from optgesture.collision.geometry import Geometry
from optgesture.collision.spheres import sphere_centres, sphere_distances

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
        self.last_travel: np.ndarray | None = None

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
        self.evaluate_entries(Q, pairs, *np.nonzero(mask), level, out)

    def evaluate_entries(
        self,
        Q: np.ndarray,
        pairs: np.ndarray,
        rows: np.ndarray,
        cols: np.ndarray,
        level: str,
        out: np.ndarray,
    ) -> None:
        """Compute the distances of the (sample, pair) entries ``(rows, cols)`` into ``out``.

        Like :meth:`evaluate`, with the entries as two index arrays (no (T, P) mask): one
        :meth:`row` per sample, the current ``out`` values as its hints.
        """
        order = np.lexsort((cols, rows))
        for k, c in _by_row(rows[order], cols[order]):
            out[k, c] = self.row(Q[k], pairs[c], level, out[k, c])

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
        return self._sweep(Q, pairs, lower, travel(steps), cutoff, level)

    def _sweep(
        self,
        Q: np.ndarray,
        pairs: np.ndarray,
        lower: np.ndarray,
        S: np.ndarray,
        cutoff: float,
        level: str,
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`sweep` of consecutive configurations, given the (T, P) :func:`travel`.

        The bound at sample k from a pair's last exact distance d_j (j < k) is
        d_j - (S_k - S_j): only the candidates (lower < cutoff) are visited, sample by sample.
        """
        D = lower.copy()
        exact = np.zeros(lower.shape, dtype=bool)
        rows, cols = np.nonzero(lower < cutoff)
        if rows.size:
            bound, reach = lower[rows, cols], S[rows, cols]
            anchor = np.full(lower.shape[1], -np.inf)  # per pair, d_j + S_j of its last exact
            found = []
            starts = np.flatnonzero(np.diff(rows, prepend=-1)).tolist()
            for k, a, e in zip(
                rows[starts].tolist(), starts, [*starts[1:], len(rows)], strict=True
            ):
                c, r = cols[a:e], reach[a:e]
                b = np.maximum(bound[a:e], anchor[c] - r)
                near = (b < cutoff).nonzero()[0]  # np.flatnonzero without its overhead
                if near.size:
                    c = c[near]
                    d = np.array(self.row(Q[k], pairs[c], level, b[near]))
                    anchor[c] = d + r[near]
                    found.append((k, c, d))
            if found:
                k = np.concatenate([np.full(len(c), k) for k, c, _ in found])
                c = np.concatenate([c for _, c, _ in found])
                D[k, c] = np.concatenate([d for _, _, d in found])
                exact[k, c] = True
        tighten(D, exact, lower, S)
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
            ``(D, exact, lower)`` the mesh queries were culled with; :attr:`last_travel`
            keeps the pairs' :func:`travel` (bounds of how much their distances can change
            between two configurations; None unless ``coherent``).

        """
        lower, steps = self.lower_bounds(Q, pairs)
        S = self.last_travel = travel(steps) if coherent else None

        def sweep(lower: np.ndarray, cut: float, level: str) -> tuple[np.ndarray, np.ndarray]:
            if S is not None:
                return self._sweep(Q, pairs, lower, S, cut, level)
            return self.sweep(Q, pairs, lower, None, cut, level)

        D, exact = sweep(lower, cutoff, "hull")
        self.last_hull = (D, exact, lower)
        if level == "mesh":
            lower = D.copy()  # hull distances bound the mesh distances from below
            D, exact = sweep(lower, cutoff if mesh_cutoff is None else mesh_cutoff, "mesh")
        return D, exact, lower


def _by_row(rows: np.ndarray, cols: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """Entries sorted by row, grouped: ``[(row, its columns), ...]``."""
    if rows.size == 0:
        return []
    starts = np.flatnonzero(np.diff(rows, prepend=-1))
    return list(zip(rows[starts].tolist(), np.split(cols, starts[1:]), strict=True))
