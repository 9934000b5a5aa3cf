"""Which part of each hand's path draws: a hand that holds still while the other draws does not.

A stroke technique marks each target as drawing or not (``alternate``: the idle hand's hold,
:attr:`optgesture.depiction.strokes.Stroke.drawing`; the trajectory file's per-target
``drawing``). A hand draws between two consecutive targets when it draws at both, so its way
to a hold and back is no more drawn than the hold; the reading
(:mod:`optgesture.legibility.reading`) takes only the drawn pieces of the paths.
"""

from __future__ import annotations

import numpy as np

#: Sample times this close to a target's time [s] count as at it.
AT = 1e-9


def drawn_mask(times: np.ndarray, target_times: np.ndarray, drawing: np.ndarray) -> np.ndarray:
    """Whether each hand draws at each sample time.

    Args:
        times: (T,) sample times [s].
        target_times: (M,) when each target tuple is reached, increasing [s].
        drawing: (M, n) whether each hand draws at each target.

    Returns:
        (T, n) bool: sample ``t`` of hand ``e`` lies between two consecutive targets
        (both included) at which hand ``e`` draws.

    """
    t = np.asarray(times, float)
    tt = np.asarray(target_times, float)
    d = np.asarray(drawing, bool)
    out = np.zeros((len(t), d.shape[1]), dtype=bool)
    segment = d[:-1] & d[1:]  # (M - 1, n)
    for m, e in zip(*np.nonzero(segment), strict=True):
        out[(t >= tt[m] - AT) & (t <= tt[m + 1] + AT), e] = True
    return out


def drawn_pieces(path: np.ndarray, mask: np.ndarray) -> list[np.ndarray]:
    """The runs of a path's samples where the mask holds, each of at least two samples.

    Args:
        path: (T, d) one hand's positions.
        mask: (T,) whether it draws there.

    """
    m = np.concatenate([[False], np.asarray(mask, bool), [False]])
    edges = np.flatnonzero(np.diff(m.astype(int)))
    return [path[a:b] for a, b in zip(edges[::2], edges[1::2], strict=True) if b - a >= 2]
