"""Joint placements of many configurations at once, in numpy (forward kinematics).

The bounding-sphere culling needs every joint frame at every sample of a trajectory; a Python
loop of ``pin.forwardKinematics`` spends most of its time converting Pinocchio's placements to
numpy. Here each joint's motion is computed for all samples together from its axis
(revolute, unbounded revolute and prismatic joints, aligned with an axis or not) and composed
with its parent's. Models with other joint types (free flyer, spherical, planar...) fall back
to Pinocchio, sample by sample.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

_AXES = {"X": 0, "Y": 1, "Z": 2}


def _axis(jm: pin.JointModel) -> np.ndarray | None:
    """The unit axis of a revolute or prismatic joint, or None for other joint types."""
    name = jm.shortname()
    for prefix in ("JointModelRUB", "JointModelR", "JointModelP"):
        rest = name[len(prefix) :]
        if name.startswith(prefix) and rest in _AXES:
            return np.eye(3)[_AXES[rest]]
    if name in (
        "JointModelRevoluteUnaligned",
        "JointModelRevoluteUnboundedUnaligned",
        "JointModelPrismaticUnaligned",
    ):
        axis = np.asarray(jm.extract().axis, dtype=float)
        return axis / np.linalg.norm(axis)
    return None


def _kind(jm: pin.JointModel) -> str | None:
    """The joint's kind: revolute, unbounded (q = cos, sin), prismatic, or None (others)."""
    if _axis(jm) is None:
        return None
    name = jm.shortname()
    if name.startswith("JointModelRUB") or "Unbounded" in name:
        return "unbounded"
    if name.startswith("JointModelP") and not name.startswith("JointModelPlanar"):
        return "prismatic"
    return "revolute"


def vectorizable(model: pin.Model) -> bool:
    """True when every joint of the model is revolute or prismatic (one axis)."""
    return all(_kind(model.joints[j]) is not None for j in range(1, model.njoints))


def _rotate(Rp: np.ndarray, axis: np.ndarray, c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(T, 3, 3) products ``Rp @ rot(axis, angle)`` for angles of cosine c and sine s.

    Rodrigues' formula, ``rot = c I + s [axis]x + (1 - c) axis axis^T``, applied to the
    stacked rotations ``Rp`` with one matrix product each (no per-sample products).
    """
    aligned = np.flatnonzero(axis == 1.0)
    if aligned.size == 1 and np.count_nonzero(axis) == 1:  # about x, y or z: two columns mix
        i, j = (aligned[0] + 1) % 3, (aligned[0] + 2) % 3
        out = Rp.copy()
        out[:, :, i] = c[:, None] * Rp[:, :, i] + s[:, None] * Rp[:, :, j]
        out[:, :, j] = c[:, None] * Rp[:, :, j] - s[:, None] * Rp[:, :, i]
        return out
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    T = len(Rp)
    X = (Rp.reshape(-1, 3) @ np.hstack([K, np.outer(axis, axis)])).reshape(T, 3, 6)
    out = c[:, None, None] * (Rp - X[:, :, 3:])
    out += s[:, None, None] * X[:, :, :3]
    out += X[:, :, 3:]
    return out


def _pinocchio_placements(model: pin.Model, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`joint_placements` by Pinocchio, one configuration at a time."""
    data = model.createData()
    R = np.empty((len(Q), model.njoints, 3, 3))
    p = np.empty((len(Q), model.njoints, 3))
    for k, q in enumerate(Q):
        pin.forwardKinematics(model, data, q)
        for j, M in enumerate(data.oMi):
            R[k, j], p[k, j] = M.rotation, M.translation
    return R, p


def joint_placements(model: pin.Model, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World placements of every joint frame (``data.oMi``) at each configuration.

    Args:
        model: a Pinocchio model.
        Q: (T, nq) configurations.

    Returns:
        ``(R, p)``: (T, njoints, 3, 3) rotations and (T, njoints, 3) positions [m]; joint 0 is
        the world frame. They agree with ``pin.forwardKinematics`` to rounding.

    """
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    if not vectorizable(model):
        return _pinocchio_placements(model, Q)
    T = len(Q)
    R, p = [np.broadcast_to(np.eye(3), (T, 3, 3))], [np.zeros((T, 3))]
    for j in range(1, model.njoints):
        jm, placement = model.joints[j], model.jointPlacements[j]
        axis, kind = _axis(jm), _kind(jm)
        parent = R[model.parents[j]].reshape(-1, 3)
        Rp = (parent @ placement.rotation).reshape(T, 3, 3)  # the parent, then the fixed offset
        pj = p[model.parents[j]] + (parent @ placement.translation).reshape(T, 3)
        if kind == "prismatic":
            R.append(Rp)
            p.append(pj + Q[:, jm.idx_q, None] * (Rp.reshape(-1, 3) @ axis).reshape(T, 3))
            continue
        if kind == "unbounded":
            c, s = Q[:, jm.idx_q], Q[:, jm.idx_q + 1]
        else:
            c, s = np.cos(Q[:, jm.idx_q]), np.sin(Q[:, jm.idx_q])
        R.append(_rotate(Rp, axis, c, s))
        p.append(pj)
    return np.stack(R, axis=1), np.stack(p, axis=1)
