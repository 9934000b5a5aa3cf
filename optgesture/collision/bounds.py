"""Bounds for branch and bound over trajectory samples: sweep coherence and exact minima.

Along a trajectory, each pair's distance can change between two samples by at most the sum
of its shapes' per-step motion bounds (:func:`optgesture.collision.geometry.sphere_centres`),
the pair's :func:`travel`. A computed distance therefore bounds the pair's distance at the
other samples, forward (as the sweep does) and backward: :func:`refine_minimum` can use both
to make group minima exact with fewer Coal queries. Only positive bounds are used: where two
shapes may touch, Coal's depth estimates (meshes) need not follow the motion bound.

Coal warm-starts each pair's GJK from its previous query, so its distances depend on which
queries came before, within its tolerance (~1e-7 m on convex shapes): querying fewer entries
moves later results by that much. :func:`~optgesture.collision.check.check_trajectory` keeps
the queries of its sweep and branch and bound as they were, hence leaves ``reach`` unset.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

SLACK = 1e-5  # [m] taken off the coherence bounds of branch and bound (Coal's tolerances)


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


def _coherence(
    S: np.ndarray, rows: np.ndarray, cols: np.ndarray, values: np.ndarray, out: np.ndarray
) -> None:
    """Raise the (T, C) bounds ``out`` with the distances ``values`` at ``(rows, cols)``.

    A pair's distance changes by at most the cumulated steps ``S`` between two samples, so
    ``d - |S_k - S_j| - SLACK`` bounds it at every other sample k; only where that is
    positive (no contact, so Coal reports the true distance there too).
    """
    block = values[None, :] - np.abs(S[:, cols] - S[rows, cols][None, :]) - SLACK
    block[block <= 0.0] = -np.inf
    order = np.argsort(cols, kind="stable")
    sorted_cols = cols[order]
    starts = np.flatnonzero(np.diff(sorted_cols, prepend=-1))
    each = sorted_cols[starts]
    out[:, each] = np.maximum(out[:, each], np.maximum.reduceat(block[:, order], starts, axis=1))


def refine_minimum(
    D: np.ndarray,
    exact: np.ndarray,
    lower: np.ndarray,
    columns: np.ndarray,
    evaluate: Callable[[np.ndarray, np.ndarray], None],
    chunk: int = 32,
    reach: np.ndarray | None = None,
) -> None:
    """Make the minimum of ``D[:, columns]`` exact (branch and bound on the lower bounds).

    Entries are computed in increasing order of their lower bound until no uncomputed entry
    can be below the smallest computed one. ``evaluate(rows, cols)`` must fill ``D`` and
    ``exact`` at those entries. With ``reach``, the pairs' (T, P) :func:`travel` [m] (the
    configurations are consecutive samples), each computed distance also bounds its pair's
    distance at the other samples (see :func:`_coherence`).
    """
    sub_exact = exact[:, columns]
    best = D[:, columns][sub_exact].min() if sub_exact.any() else np.inf
    sub_lower = lower[:, columns]
    rows, cols = np.nonzero(~sub_exact & (sub_lower < best))
    bounds = sub_lower[rows, cols]
    S = coherent = None
    if reach is not None and rows.size:
        S = reach[:, columns]
        coherent = np.full(sub_lower.shape, -np.inf)
    while rows.size:
        near = np.argpartition(bounds, chunk)[:chunk] if rows.size > chunk else slice(None)
        r, c = rows[near], cols[near]
        evaluate(r, columns[c])
        values = D[r, columns[c]]
        best = min(best, float(values.min()))
        keep = bounds < best
        keep[near] = False
        rows, cols, bounds = rows[keep], cols[keep], bounds[keep]
        if S is not None and rows.size:
            _coherence(S, r, c, values, coherent)
            bounds = np.maximum(bounds, coherent[rows, cols])
            keep = bounds < best
            rows, cols, bounds = rows[keep], cols[keep], bounds[keep]
