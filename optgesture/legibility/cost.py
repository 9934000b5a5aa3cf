"""The image-plane tracking term: what the viewers see of the hands' errors.

An error along a viewer's line of sight is invisible to that viewer; an error across it
distorts the drawing. For each goal, the term weighs the position error ``e`` by
``e^T Q e`` with ``Q = sum_v w_v (I - u_v u_v^T)``, ``u_v`` the unit line of sight from viewer
``v`` to the goal (weights normalized). Half-way between knots, the hands' positions are held
the same way to the chord between the neighbouring targets, so that the drawn stroke between
two targets reads as the shape's edge rather than a loop. ``audience.combine: worst`` is
scored by the metrics only; the optimizer always uses the weighted sum (it is smooth).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optgesture.legibility.viewers import Audience


@dataclass(frozen=True)
class ImageTerm:
    """The numeric parameters of the image-plane term of one problem.

    Attributes:
        weight: weight of the goals' image-plane errors [1/m^2].
        chord_weight: weight of the mid-knot chord errors [1/m^2].
        depth_only: the goal term is ``e^T (Q - I) e``: with ``weight = lambda * w_pos`` it
            takes ``lambda`` of the position weight off the errors along the lines of sight
            (the total position cost stays convex for ``lambda <= 1``).
        goal_projectors: (M, n, 3, 3) ``Q`` per goal.
        mid_targets: (K - 1, n, 3) chord points half-way between knots, base frame [m].
        mid_projectors: (K - 1, n, 3, 3) ``Q`` per chord point.
        depth_only: the goal term is ``e^T (Q - I) e`` (see :func:`image_term`).

    """

    weight: float
    chord_weight: float
    goal_projectors: np.ndarray
    mid_targets: np.ndarray
    mid_projectors: np.ndarray
    depth_only: bool = False

    @property
    def goal_matrices(self) -> np.ndarray:
        """(M, n, 3, 3) the matrices of the goal term: ``Q``, or ``Q - I`` (depth_only)."""
        return self.goal_projectors - self.depth_only * np.eye(3)


def projectors(audience: Audience, points: np.ndarray) -> np.ndarray:
    """(N, 3, 3) weighted sums of the viewers' across-the-line-of-sight projectors."""
    pts = np.asarray(points, float).reshape(-1, 3)
    Q = np.zeros((len(pts), 3, 3))
    for w, v in zip(audience.weights, audience.viewers, strict=True):
        Q += w * v.across(pts)
    return Q


def image_term(
    audience: Audience,
    positions: np.ndarray,
    knot_of_tuple: np.ndarray,
    knots: int,
    weight: float,
    chord_weight: float = 0.0,
    depth_only: bool = False,
) -> ImageTerm:
    """The image-plane term for goal positions reached at given knots.

    Args:
        audience: the viewers.
        positions: (M, n, 3) goal positions, base frame [m].
        knot_of_tuple: (M,) knot of each tuple (increasing).
        knots: number of knots K.
        weight: weight of the goals' image-plane errors [1/m^2].
        chord_weight: weight of the mid-knot chord errors [1/m^2].
        depth_only: the goal term is ``e^T (Q - I) e``: with ``weight = lambda * w_pos`` it
            takes ``lambda`` of the position weight off the errors along the lines of sight
            (the total position cost stays convex for ``lambda <= 1``).

    """
    P = np.asarray(positions, float)
    M, n, _ = P.shape
    ks = np.asarray(knot_of_tuple, float)
    half = np.arange(knots - 1) + 0.5
    if M > 1:
        mids = np.stack(
            [
                np.column_stack([np.interp(half, ks, P[:, e, j]) for j in range(3)])
                for e in range(n)
            ],
            axis=1,
        )
    else:
        mids = np.repeat(P[:1], knots - 1, axis=0)
    Qm = projectors(audience, mids).reshape(knots - 1, n, 3, 3)
    outside = (half < ks[0]) | (half > ks[-1])  # preparation and retraction: no chords
    Qm[outside] = 0.0
    return ImageTerm(
        weight=float(weight),
        chord_weight=float(chord_weight),
        goal_projectors=projectors(audience, P).reshape(M, n, 3, 3),
        mid_targets=mids,
        mid_projectors=Qm,
        depth_only=depth_only,
    )
