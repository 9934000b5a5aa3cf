"""Bounds for branch and bound over trajectory samples: sweep coherence and exact minima.

Along a trajectory, each pair's distance can change between two samples by at most the sum
of its shapes' per-step motion bounds (:func:`optgesture.collision.geometry.sphere_centres`),
the pair's :func:`travel`. A computed distance therefore bounds the pair's distance at the
later samples (:func:`tighten`, as the sweep does); :func:`refine_minimum` makes group
minima exact by branch and bound on the lower bounds.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def travel(steps: np.ndarray) -> np.ndarray:
    """(T, P) cumulated steps: ``|d_k - d_j| <= |S_k - S_j|`` for a pair's distances [m].

    Args:
        steps: (T - 1, P) bounds on how much each pair's distance can change from one
            configuration to the next [m] (``PairDistances.lower_bounds``).

    """
    S = np.zeros((len(steps) + 1, steps.shape[1]))
    np.cumsum(steps, axis=0, out=S[1:])
    return S


def tighten(D: np.ndarray, exact: np.ndarray, lower: np.ndarray, S: np.ndarray) -> None:
    """Raise ``lower``, and ``D`` where not exact, to the coherence bounds of a sweep, in place.

    That is, at each sample, each pair's last exact distance before it minus the pair's
    :func:`travel` ``S`` since then (what ``PairDistances.sweep`` computes at its candidates
    only) [m].
    """
    used = np.flatnonzero(exact.any(axis=0))
    if used.size == 0 or len(D) < 2:
        return
    E = exact[:, used]
    last = np.where(E, np.arange(len(D))[:, None], -1)
    np.maximum.accumulate(last, axis=0, out=last)
    prev = last[:-1]  # per sample k >= 1, the last exact sample before k
    anchor = D[:, used] + S[:, used]
    bound = np.take_along_axis(anchor, np.maximum(prev, 0), axis=0) - S[1:, used]
    bound[prev < 0] = -np.inf
    tight = np.maximum(lower[1:, used], bound)
    lower[1:, used] = tight
    D[1:, used] = np.where(E[1:], D[1:, used], tight)


#: [m] An entry whose lower bound is within this of the smallest computed distance is not
#: computed: it could lower the minimum by at most this much. Coal's distances themselves
#: move by ~1e-7 m with the query pattern. Without it, a pair whose convex hulls touch where
#: its meshes do (PR2's shoulder pan links and the base: 18.210366 mm at every sample, hull
#: and mesh equal to 1e-17 m) had its mesh distance computed at every sample.
TIE = 1e-9
#: A share of the minimum within which the mesh level's minimum is refined (a certified
#: interval: the true minimum is in ``[best * (1 - RELATIVE), best]``, and never below 0 when
#: ``best > 0``). Two hands tracing a ball's outline together stay a diameter apart: every
#: sample's finger hulls (0.3 mm inside the meshes) were within the hull slack of the
#: minimum, and the reference's mesh check computed 9565 entries (1.65 s).
RELATIVE = 2e-3


def refine_minimum(  # 9 parameters: the distance table's three arrays, the columns, the
    # evaluators and the stopping rule's settings
    D: np.ndarray,
    exact: np.ndarray,
    lower: np.ndarray,
    columns: np.ndarray,
    evaluate: Callable[[np.ndarray, np.ndarray], None],
    chunk: int = 32,
    tie: float = TIE,
    relative: float = 0.0,
    bound: Callable[[np.ndarray, np.ndarray], None] | None = None,
) -> None:
    """Make the minimum of ``D[:, columns]`` exact (branch and bound on the lower bounds).

    Entries are computed in increasing order of their lower bound until no uncomputed entry
    can be below the smallest computed one by more than ``tie`` [m], or ``relative`` times
    that smallest distance when it is positive (a collision is never missed: an entry whose
    bound is below zero is below ``best * (1 - relative)``). ``evaluate(rows, cols)`` must fill
    ``D`` and ``exact`` at those entries. ``bound(rows, cols)``, if given, raises ``lower`` at
    those entries with a cheaper bound (the convex hulls' distance under the meshes'): once the
    first chunk has given a finite minimum, every entry still in question is bounded so, in one
    batch, before any more is computed exactly.
    """

    def slack(best: float) -> float:
        return max(tie, relative * best) if np.isfinite(best) and best > 0 else tie

    sub_exact = exact[:, columns]
    best = D[:, columns][sub_exact].min() if sub_exact.any() else np.inf
    sub_lower = lower[:, columns]
    rows, cols = np.nonzero(~sub_exact & (sub_lower < best - slack(best)))
    bounds = sub_lower[rows, cols]
    while rows.size:
        near = np.argpartition(bounds, chunk)[:chunk] if rows.size > chunk else slice(None)
        r, c = rows[near], cols[near]
        evaluate(r, columns[c])
        best = min(best, float(D[r, columns[c]].min()))
        keep = bounds < best - slack(best)
        keep[near] = False
        rows, cols, bounds = rows[keep], cols[keep], bounds[keep]
        if bound is not None and rows.size:
            bound(rows, columns[cols])
            bound = None  # once: best only decreases, so no other entry comes into question
            bounds = lower[rows, columns[cols]]
            keep = bounds < best - slack(best)
            rows, cols, bounds = rows[keep], cols[keep], bounds[keep]
