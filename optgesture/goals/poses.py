"""Goal poses from object samples: placement in the world and hand orientation.

Orientation rule (``goal_rotation``): the tool's *approach axis* is mapped onto ``-normal``
(the palm points into the surface). That leaves one free rotation, the roll about the approach
axis, which is fixed by a *secondary* tool axis: by default the tool basis axis most
perpendicular to the approach axis (ties broken in the order z, y, x, so for the PR2's ``+x``
approach the tool ``z`` axis is the secondary axis and the hand is held level). The secondary
axis (made orthogonal to the approach axis) is mapped exactly onto ``up_hint`` projected onto
the plane perpendicular to the normal, which is the closest it can get to ``up_hint``. When the
normal is (within ``1e-9`` rad) parallel to ``up_hint`` the projection vanishes and a fallback
hint is projected instead: by default the world basis axis most perpendicular to ``up_hint``
(``+x`` for ``up_hint = +z``). The rule is smooth everywhere except at normals parallel to
``up_hint``; some such singularity is unavoidable (hairy ball theorem).
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

import numpy as np

from optgesture.goals.goalset import GoalError

if TYPE_CHECKING:
    from optgesture.shapes.samples import Samples

logger = logging.getLogger(__name__)

ArrayLike3 = np.ndarray | tuple[float, float, float] | list[float]

#: Below this norm a projected hint counts as vanished (sine of the angle to the normal).
_DEGENERATE_HINT = 1e-9
#: Tolerance when comparing |component| to pick the most perpendicular basis axis.
_TIE_TOL = 1e-9
#: Tool axes in tie-break order for the secondary axis: z, then y, then x.
_SECONDARY_ORDER = (2, 1, 0)


def _error(message: str) -> Exception:
    return GoalError(message)


def _unit_rows(vectors: np.ndarray, what: str) -> np.ndarray:
    """Normalize the rows of ``vectors`` (..., 3), raising GoalError on (near) zero rows."""
    if vectors.shape[-1:] != (3,):
        raise _error(f"{what} must have 3 components per vector, got shape {vectors.shape}")
    norms = np.linalg.norm(vectors, axis=-1, keepdims=True)
    if not np.all(np.isfinite(norms)) or np.any(norms < 1e-12):
        raise _error(f"{what} contains a zero-length or non-finite vector")
    return vectors / norms


def place_samples(samples: Samples, T_world_object: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Transform sample points and normals from the object frame into the world frame.

    Args:
        samples: points and outward normals in the object frame.
        T_world_object: homogeneous transform (4, 4) of the object in the world [m].

    Returns:
        ``(positions, normals)``, both (N, 3), world frame; positions [m], normals unit length
        (rotated only, never translated).

    Raises:
        GoalError: ``T_world_object`` is not a finite (4, 4) matrix.

    """
    T = np.asarray(T_world_object, dtype=float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise _error(f"T_world_object must be a finite (4, 4) transform, got shape {T.shape}")
    R, t = T[:3, :3], T[:3, 3]
    positions = samples.points @ R.T + t
    normals = samples.normals @ R.T
    if len(normals):
        normals = _unit_rows(normals, "sample normals")
    return positions, normals


def _most_perpendicular_axis(direction: np.ndarray, order: tuple[int, ...]) -> int:
    """Index of the basis axis with the smallest |component| of ``direction``; ties by ``order``."""
    comps = np.abs(direction)
    best = comps.min()
    return next(i for i in order if comps[i] <= best + _TIE_TOL)


def default_secondary_axis(approach_axis: ArrayLike3) -> np.ndarray:
    """Default secondary tool axis for ``approach_axis``: the most perpendicular basis axis.

    Args:
        approach_axis: approach axis in the tool frame (3,), any length > 0.

    Returns:
        Unit basis vector (3,) of the tool frame; ties broken in the order z, y, x.

    """
    a = _unit_rows(np.asarray(approach_axis, dtype=float), "approach_axis")
    if a.ndim != 1:
        raise _error(f"approach_axis must be a single (3,) vector, got shape {a.shape}")
    axis = np.zeros(3)
    axis[_most_perpendicular_axis(a, _SECONDARY_ORDER)] = 1.0
    return axis


def goal_rotations(
    normals: np.ndarray,
    approach_axis: ArrayLike3,
    up_hint: ArrayLike3 = (0.0, 0.0, 1.0),
    secondary_axis: ArrayLike3 | None = None,
    fallback_hint: ArrayLike3 | None = None,
) -> np.ndarray:
    """Goal orientations ``R_world_tool`` for many normals (vectorized ``goal_rotation``).

    Args:
        normals: outward unit normals (N, 3), world frame (normalized here).
        approach_axis: approach axis in the tool frame, (3,) shared or (N, 3) per normal.
        up_hint: world direction the secondary tool axis should point to (3,).
        secondary_axis: tool axis (3,) whose image follows the hint; default
            ``default_secondary_axis(approach_axis)`` (computed per row for (N, 3) axes). It
            is made orthogonal to the approach axis and must not be parallel to it.
        fallback_hint: world hint used where the normal is parallel to ``up_hint``; default the
            world basis axis most perpendicular to ``up_hint`` (ties by x, y, z).

    Returns:
        Proper rotations (N, 3, 3) with ``R[k] @ approach_axis[k] == -normals[k]``.

    Raises:
        GoalError: zero-length vectors, wrong shapes, or a secondary axis parallel to the
            approach axis.

    """
    n = _unit_rows(np.atleast_2d(np.asarray(normals, dtype=float)), "normals")
    count = n.shape[0]
    a_in = np.asarray(approach_axis, dtype=float)
    if a_in.shape not in ((3,), (count, 3)):
        raise _error(f"approach_axis must be (3,) or ({count}, 3), got shape {a_in.shape}")
    a = np.broadcast_to(_unit_rows(a_in, "approach_axis"), (count, 3))

    tool = _tool_frames(a_in, a, secondary_axis)
    world = _world_frames(n, up_hint, fallback_hint)
    return world @ np.swapaxes(tool, 1, 2)


def _tool_frames(a_in: np.ndarray, a: np.ndarray, secondary_axis: ArrayLike3 | None) -> np.ndarray:
    """(N, 3, 3) tool frames: columns approach, secondary (orthogonalized), their cross."""
    count = a.shape[0]
    if secondary_axis is not None:
        s = np.broadcast_to(
            _unit_rows(np.asarray(secondary_axis, float), "secondary_axis"), a.shape
        )
    elif a_in.ndim == 1:
        s = np.broadcast_to(default_secondary_axis(a_in), a.shape)
    else:
        s = np.stack([default_secondary_axis(row) for row in a_in]) if count else a.copy()
    s = s - np.sum(s * a, axis=1, keepdims=True) * a
    s_norm = np.linalg.norm(s, axis=1, keepdims=True)
    if np.any(s_norm < 1e-9):
        raise _error("secondary_axis is parallel to approach_axis; the roll is undefined")
    s = s / s_norm
    return np.stack([a, s, np.cross(a, s)], axis=-1)  # columns: approach, secondary, third


def _world_frames(
    n: np.ndarray, up_hint: ArrayLike3, fallback_hint: ArrayLike3 | None
) -> np.ndarray:
    """(N, 3, 3) world images of the tool axes: approach -> -n, secondary -> hint off n."""
    up = _unit_rows(np.asarray(up_hint, dtype=float), "up_hint")
    if fallback_hint is None:
        fb = np.zeros(3)
        fb[_most_perpendicular_axis(up, (0, 1, 2))] = 1.0
    else:
        fb = _unit_rows(np.asarray(fallback_hint, dtype=float), "fallback_hint")
    h = up - (n @ up)[:, None] * n
    h_norm = np.linalg.norm(h, axis=1)
    degenerate = h_norm < _DEGENERATE_HINT
    if np.any(degenerate):
        nd = n[degenerate]
        hd = fb - (nd @ fb)[:, None] * nd
        hd_norm = np.linalg.norm(hd, axis=1)
        if np.any(hd_norm < _DEGENERATE_HINT):
            raise _error("fallback_hint is parallel to a normal that is parallel to up_hint")
        h[degenerate] = hd
        h_norm[degenerate] = hd_norm
        logger.debug("%d normal(s) parallel to up_hint: used fallback hint", int(degenerate.sum()))
    h = h / h_norm[:, None]
    z = -n
    return np.stack([z, h, np.cross(z, h)], axis=-1)


def goal_rotation(
    normal: ArrayLike3,
    approach_axis: ArrayLike3,
    up_hint: ArrayLike3 = (0.0, 0.0, 1.0),
    secondary_axis: ArrayLike3 | None = None,
    fallback_hint: ArrayLike3 | None = None,
) -> np.ndarray:
    """Goal orientation ``R_world_tool`` (3, 3) for one outward normal.

    ``R @ approach_axis == -normal``; the roll about the approach axis follows the rule in the
    module docstring (secondary tool axis mapped onto ``up_hint`` projected perpendicular to
    the normal).

    Args:
        normal: outward surface normal (3,), world frame.
        approach_axis: approach (palm) axis (3,) in the tool frame, e.g. ``+x`` for the PR2.
        up_hint: world direction for the secondary tool axis (3,).
        secondary_axis: tool axis (3,) that follows the hint; see ``goal_rotations``.
        fallback_hint: hint used when ``normal`` is parallel to ``up_hint``.

    Returns:
        Proper rotation matrix (3, 3).

    """
    normal = np.asarray(normal, dtype=float)
    if normal.shape != (3,):
        raise _error(f"normal must be a (3,) vector, got shape {normal.shape}")
    axis = np.asarray(approach_axis, dtype=float)
    if axis.shape != (3,):
        raise _error(f"approach_axis must be a (3,) vector, got shape {axis.shape}")
    return goal_rotations(normal[None], axis, up_hint, secondary_axis, fallback_hint)[0]
