"""What export re-checks of a verified trajectory: its content hash, its URDF, its joint limits.

Verification writes ``verification.content_hash``: ``sha256:<hex>`` over the document's
``verified`` flag, ``joint_names``, ``continuous``, the sampled arrays (``times``,
``positions``, ``velocities``, ``accelerations``), ``robot`` and ``end_effectors``. Each part
is its key, a NUL byte, then for an array its shape as JSON, a NUL byte and its values as
little-endian float64 in C order; for anything else its canonical JSON (sorted keys, no
spaces, ASCII), followed by a NUL byte.

The hash catches edits and corruption (and a ``verified`` flag turned true by hand). It is no
signature: whoever edits a file on purpose can compute a sha256 again. What keeps such a file
off a robot is the second check: the positions and velocities re-checked against the joint
limits of the URDF installed here.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from optgesture.errors import first_line
from optgesture.io.provenance import resolve
from optgesture.verify.limits import LIMIT_RTOL, POSITION_ATOL  # verification's own

HASHED = (
    "verified",
    "joint_names",
    "continuous",
    "times",
    "positions",
    "velocities",
    "accelerations",
    "robot",
    "end_effectors",
)
HASHED_ARRAYS = ("times", "positions", "velocities", "accelerations")
PREFIX = "sha256:"


def content_hash(doc: Mapping[str, Any]) -> str:
    """The content hash of a trajectory document (see the module's docstring).

    Takes the document as written (nested lists) or as read (numpy arrays): the same value.
    """
    h = hashlib.sha256()
    for key in HASHED:
        h.update(key.encode() + b"\0")
        value = doc.get(key)
        if key in HASHED_ARRAYS and value is not None:
            a = np.ascontiguousarray(np.asarray(value, dtype="<f8"))
            h.update(json.dumps(list(a.shape)).encode() + b"\0" + a.tobytes())
        else:
            text = json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)
            h.update(text.encode("ascii"))
        h.update(b"\0")
    return PREFIX + h.hexdigest()


@dataclass(frozen=True)
class Failure:
    """One failed re-check.

    Attributes:
        check: its name (``content_hash``, ``urdf``, ``joints``, ``position_limits``,
            ``velocity_limits``).
        detail: what failed, one line.
        override: the export option that lets it through: ``allow_unverified``, or
            ``allow_urdf_mismatch`` for a URDF that differs from the trajectory's.

    """

    check: str
    detail: str
    override: str = "allow_unverified"


def hash_failure(doc: Mapping[str, Any]) -> Failure | None:
    """The content hash check: None when the document matches its hash."""
    stored = (doc.get("verification") or {}).get("content_hash")
    if not isinstance(stored, str):
        old = doc.get("migrated_from")
        why = f"written in format version {old}" if old is not None else "removed"
        return Failure("content_hash", f"it has no content hash ({why}): solve it again")
    if content_hash(doc) != stored:
        return Failure(
            "content_hash",
            "it no longer matches the content hash its verification wrote "
            "(edited or corrupted since)",
        )
    return None


def limit_failures(
    names: list[str], times: np.ndarray, positions: np.ndarray, velocities: np.ndarray, model: Any
) -> list[Failure]:
    """The joint position and velocity limits of a URDF model, re-checked on the samples.

    Args:
        names: the nv joint names (columns).
        times: (T,) [s].
        positions: (T, nv) [rad or m].
        velocities: (T, nv) [rad/s or m/s].
        model: the Pinocchio model of the URDF (``pin.buildModelFromUrdf``).

    Returns:
        The failed checks (``joints``: a joint the URDF lacks; ``position_limits``;
        ``velocity_limits``, where the URDF gives a positive finite limit), worst first.

    """
    missing = [n for n in names if not model.existJointName(n)]
    if missing:
        return [Failure("joints", f"joints {missing} are not in the URDF")]
    out: list[Failure] = []
    worst_p: tuple[float, str] | None = None
    worst_v: tuple[float, str] | None = None
    for c, name in enumerate(names):
        jm = model.joints[model.getJointId(name)]
        if jm.nv != 1:
            out.append(Failure("joints", f"joint {name} has {jm.nv} degrees of freedom, not 1"))
            continue
        q, v = positions[:, c], velocities[:, c]
        kind = jm.shortname()
        unit = "m" if kind.startswith("JointModelP") and "Planar" not in kind else "rad"
        if jm.nq == 1:
            lo = float(model.lowerPositionLimit[jm.idx_q])
            hi = float(model.upperPositionLimit[jm.idx_q])
            over = np.maximum(lo - POSITION_ATOL - q, q - hi - POSITION_ATOL)
            t = int(np.argmax(over))
            if over[t] > 0 and (worst_p is None or over[t] > worst_p[0]):
                worst_p = (
                    float(over[t]),
                    f"{name} at {q[t]:.4g} {unit} is outside its URDF limits "
                    f"[{lo:.4g}, {hi:.4g}] {unit} at t = {times[t]:.3f} s",
                )
        vmax = float(model.velocityLimit[jm.idx_v])
        if math.isfinite(vmax) and vmax > 0:
            ratio = np.abs(v) / vmax
            t = int(np.argmax(ratio))
            if ratio[t] > 1 + LIMIT_RTOL and (worst_v is None or ratio[t] > worst_v[0]):
                worst_v = (
                    float(ratio[t]),
                    f"{name} at {abs(v[t]):.4g} {unit}/s is {100 * ratio[t]:.0f}% of its URDF "
                    f"velocity limit {vmax:.4g} {unit}/s at t = {times[t]:.3f} s",
                )
    if worst_p is not None:
        out.append(Failure("position_limits", worst_p[1]))
    if worst_v is not None:
        out.append(Failure("velocity_limits", worst_v[1]))
    return out


def recheck(doc: Mapping[str, Any], *, allow_urdf_mismatch: bool = False) -> list[Failure]:
    """Every re-check of a verified trajectory document, cheap enough for each export.

    The content hash; the URDF, found from the file's portable reference and compared with
    its sha256 (:func:`~optgesture.io.provenance.resolve`); the joint position and velocity
    limits of that URDF (even when it differs and ``allow_urdf_mismatch`` lets it through).

    Returns:
        The failed checks, in that order; empty when the document can be exported.

    """
    import pinocchio as pin  # here for start-up time: export's flag check imports this module

    failures = [f for f in (hash_failure(doc),) if f is not None]
    found = resolve(dict(doc))
    if found.urdf is None:
        failures.append(
            Failure("urdf", f"its joint limits cannot be re-checked: {found.urdf_error}")
        )
        return failures
    if found.urdf_matches is False and not allow_urdf_mismatch:
        failures.append(
            Failure(
                "urdf",
                next(w for w in found.warnings if w.startswith("the URDF")),
                "allow_urdf_mismatch",
            )
        )
    try:
        model = pin.buildModelFromUrdf(str(found.urdf))
    except Exception as exc:  # noqa: BLE001 - Pinocchio raises plain RuntimeError/ValueError
        why = first_line(exc)
        failures.append(Failure("urdf", f"cannot parse the URDF {found.urdf}: {why}"))
        return failures
    arrays = [np.asarray(doc[k], float) for k in ("times", "positions", "velocities")]
    failures += limit_failures(list(doc["joint_names"]), *arrays, model)
    return failures
