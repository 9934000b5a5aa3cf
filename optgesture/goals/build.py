"""The goal set: samples placed in the world, grouped into tuples, ordered, oriented.

The tuples are grouped by :func:`optgesture.goals.tuples.group_tuples` or given by the spec
(``goals.tuples``), ordered by :func:`optgesture.goals.ordering.order_tuples` or the spec
(``goals.order``), and each goal oriented by :func:`optgesture.goals.poses.goal_rotations`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from optgesture.errors import short_repr
from optgesture.goals.goalset import GoalError, GoalSet
from optgesture.goals.ordering import order_tuples
from optgesture.goals.poses import ArrayLike3, goal_rotations, place_samples
from optgesture.goals.tuples import group_tuples

if TYPE_CHECKING:
    from optgesture.shapes.samples import Samples


def _is_int(value: object) -> bool:
    return isinstance(value, int | np.integer) and not isinstance(value, bool)


def _check_manual_tuples(manual: Sequence[Sequence[int]], count: int, n: int) -> np.ndarray:
    if len(manual) == 0:
        raise GoalError("manual_tuples is empty", "manual_tuples")
    used: dict[int, int] = {}
    for t, entry in enumerate(manual):
        if isinstance(entry, str | bytes) or not isinstance(entry, Sequence | np.ndarray):
            raise GoalError(
                f"manual tuple {t} must be a list of {n} sample indices", "manual_tuples"
            )
        if len(entry) != n:
            raise GoalError(
                f"manual tuple {t} has {len(entry)} indices, expected n={n}", "manual_tuples"
            )
        for index in entry:
            if not _is_int(index):
                raise GoalError(
                    f"manual tuple {t}: sample index {short_repr(index)} is not an integer",
                    "manual_tuples",
                )
            if not 0 <= index < count:
                raise GoalError(
                    f"manual tuple {t}: sample index {index} out of range [0, {count})",
                    "manual_tuples",
                )
            if int(index) in used:
                raise GoalError(
                    f"manual tuple {t}: sample {index} already used in tuple {used[int(index)]}",
                    "manual_tuples",
                )
            used[int(index)] = t
    return np.array([[int(i) for i in entry] for entry in manual], dtype=int)


def _check_order(order: Sequence[int] | np.ndarray, m: int) -> np.ndarray:
    values = list(order)
    bad = [v for v in values if not _is_int(v)]
    if bad:
        raise GoalError(f"order must contain integers, got {short_repr(bad[0])}", "order")
    counts = np.bincount([v for v in values if 0 <= v < m], minlength=m)
    problems = []
    if outside := sorted({int(v) for v in values if not 0 <= v < m}):
        problems.append(f"out of range {outside}")
    if missing := np.flatnonzero(counts == 0).tolist():
        problems.append(f"missing {missing}")
    if duplicated := np.flatnonzero(counts > 1).tolist():
        problems.append(f"duplicated {duplicated}")
    if problems:
        raise GoalError(
            f"order must be a permutation of range({m}): " + ", ".join(problems), "order"
        )
    return np.asarray(values, dtype=int)


def build_goalset(  # 12 parameters: the samples, the object, the hands, the spec's goals keys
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
    axes = _axes(approach_axis, n)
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
    sequence = _sequence(order, positions[tuples])
    tuples = tuples[sequence]
    goal_normals = normals[tuples]
    rotations = _rotations(goal_normals, axes, up_hint)
    return GoalSet(
        positions=positions[tuples], rotations=rotations, normals=goal_normals, indices=tuples
    )


def _sequence(order: str | Sequence[int] | np.ndarray, tuples: np.ndarray) -> np.ndarray:
    """The order the tuples (M, n, 3) are traced in: ``order_tuples``'s, or the one given."""
    if isinstance(order, str):
        if order != "auto":
            raise GoalError(
                f"order must be 'auto' or a list of tuple indices, got {short_repr(order)}",
                "order",
            )
        return order_tuples(tuples)
    return _check_order(order, len(tuples))


def _axes(
    approach_axis: np.ndarray | Sequence[float] | Sequence[Sequence[float]], n: int
) -> np.ndarray:
    """(n, 3) approach axes: one for every hand, or one per hand."""
    axes = np.asarray(approach_axis, dtype=float)
    if axes.shape not in ((3,), (n, 3)):
        raise GoalError(f"approach_axis must be (3,) or ({n}, 3), got shape {axes.shape}")
    return np.broadcast_to(axes, (n, 3))


def _rotations(normals: np.ndarray, axes: np.ndarray, up_hint: ArrayLike3) -> np.ndarray:
    """(M, n, 3, 3) goal rotations from the goals' (M, n, 3) surface normals."""
    rotations = np.empty(normals.shape[:2] + (3, 3))
    for e in range(normals.shape[1]):
        rotations[:, e] = goal_rotations(normals[:, e], axes[e], up_hint)
    return rotations
