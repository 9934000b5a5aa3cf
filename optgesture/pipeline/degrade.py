"""Graceful degradation: when a shape cannot be traced, trace less of it, by a fixed policy.

A failure is classed by what stopped it:

- ``workspace``: goals out of the arms' reach (:class:`UnreachableTargetsError`);
- ``budget``: the stroke takes longer than its budget (the ``stroke_budget`` check);
- ``effort``: the joint torques exceed the effort limits (the ``effort`` check);
- ``limits``: anything else the verification or the solver refused (joint limits, tracking,
  hand separation, collisions, a requested duration).

The next step is the first of ``degradation.steps`` that still applies: ``fewer_points``
halves ``sampling.n`` (a multiple of the hands, not below ``min_points``); ``simplify`` turns a
mesh into its convex hull and then its bounding box (primitives are simple already);
``smaller`` scales ``object.size`` by :data:`SHRINK` (not below ``min_scale`` of the original);
``closer`` moves ``object.centre`` towards the shoulders, its horizontal distance from them
scaled by :data:`SHRINK` (not below ``min_scale`` of the original): the arms hold their weight
with a shorter lever. Out of reach, only ``smaller`` helps; over the effort limits, ``closer``
comes first (shrinking the object barely changes the weight the arms hold: Baxter's s1 with
gravity on its motors stayed at 112% of its limit from 0.36 to 0.18 m, and verified at 96%
15 cm closer). Joints are never clipped: each step is a new problem, solved and verified in
full. Every step taken is recorded with its reason.
"""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from optgesture.errors import SolveError, UnreachableTargetsError
from optgesture.spec import LoadedSpec
from optgesture.verify.names import CheckName

log = logging.getLogger(__name__)

SHRINK = 0.8
SIMPLER = {"none": "hull", "hull": "box"}


def next_step(
    loaded: LoadedSpec,
    original: LoadedSpec,
    kind: str,
    why: str,
    n_effectors: int,
    gesture_size: float,
    body: Body | None = None,
) -> tuple[LoadedSpec, dict[str, Any]] | None:
    """The spec after the next degradation step, and its record; None when none is left.

    Args:
        loaded: the spec that failed.
        original: the spec as given (for ``min_scale``).
        kind: ``workspace``, ``budget``, ``effort`` or ``limits``.
        why: the failure, for the record.
        n_effectors: hands (``sampling.n`` stays a multiple).
        gesture_size: the robot's default object size [m] (when ``object.size`` is unset).
        body: where the robot's shoulders are (for ``closer``; without it, no ``closer``).

    """
    s = loaded.spec
    d = s.degradation
    if not d.enabled:
        return None
    steps: list[str] = ["smaller"] if kind == "workspace" else [x for x in d.steps if x != "closer"]
    if kind == "effort" and "closer" in d.steps:
        steps.insert(0, "closer")
    for step in steps:
        change: tuple[str, str, Any, Any] | None = None
        if step == "fewer_points" and s.object.keyframes is None:
            n = s.sampling.n
            half = max(d.min_points, (n // 2) // n_effectors * n_effectors)
            if n_effectors <= half < n:
                change = ("sampling", "n", n, half)
        elif step == "simplify" and s.object.mesh is not None and s.object.simplify in SIMPLER:
            change = ("object", "simplify", s.object.simplify, SIMPLER[s.object.simplify])
        elif step == "smaller":
            size = s.object.size or gesture_size
            first = original.spec.object.size or gesture_size
            if size * SHRINK >= d.min_scale * first - 1e-12:
                change = ("object", "size", size, size * SHRINK)
        elif step == "closer" and body is not None and s.object.keyframes is None:
            change = _closer(s.object.centre, original.spec.object.centre, body, d.min_scale)
        if change is not None:
            return _apply(loaded, step, kind, why, *change)
    return None


@dataclass(frozen=True)
class Body:
    """Where the robot holds its arms from, for the ``closer`` step (base frame).

    Attributes:
        shoulders: the midpoint of the arms' shoulders [m].
        up: the unit vertical (against gravity).
        gesture_centre: the robot's default object centre [m] (when ``object.centre`` is
            unset).

    """

    shoulders: tuple[float, float, float]
    up: tuple[float, float, float]
    gesture_centre: tuple[float, float, float]


def _closer(
    centre: tuple[float, float, float] | None,
    first: tuple[float, float, float] | None,
    body: Body,
    min_scale: float,
) -> tuple[str, str, tuple[float, ...], tuple[float, ...]] | None:
    """The ``closer`` change: the centre's horizontal distance from the shoulders x SHRINK.

    Returns:
        ``("object", "centre", old, new)``, or None below ``min_scale`` of the first distance.

    """
    up = np.asarray(body.up, float)

    def offset(c: Sequence[float] | None) -> np.ndarray:  # horizontal, from the shoulders
        d = np.asarray(c if c is not None else body.gesture_centre, float) - body.shoulders
        return np.asarray(d - (d @ up) * up)

    now, was = offset(centre), offset(first)
    if np.linalg.norm(now) * SHRINK < min_scale * np.linalg.norm(was) - 1e-12:
        return None
    old = tuple(float(v) for v in (centre if centre is not None else body.gesture_centre))
    new = tuple(round(float(v), 4) for v in np.asarray(old) - (1 - SHRINK) * now)  # 0.1 mm
    return ("object", "centre", old, new)


def _apply(  # 8 parameters: the step and why, and the change it makes (section.key: old -> new)
    loaded: LoadedSpec, step: str, kind: str, why: str, section: str, key: str, old: Any, new: Any
) -> tuple[LoadedSpec, dict[str, Any]]:
    """The spec with ``section.key = new``, and the step's record."""
    s = loaded.spec
    part = getattr(s, section).model_copy(update={key: new})
    spec = s.model_copy(update={section: part})
    name = f"{section}.{key}"
    log.info("%s: degrading (%s): %s %s -> %s, because %s", loaded.name, step, name, old, new, why)
    record = {"step": step, "failure": kind, "why": why, "key": name, "from": old, "to": new}
    return dataclasses.replace(loaded, spec=spec), record


def classify(failed: list[CheckName]) -> str:
    """The failure kind of a list of failed checks: ``budget``, ``effort`` or ``limits``."""
    if failed == [CheckName.STROKE_BUDGET]:
        return "budget"
    return "effort" if CheckName.EFFORT in failed else "limits"


def with_steps(exc: Exception, steps: list[dict[str, Any]]) -> Exception:
    """The final failure, its message naming what degrading changed; ``exc`` if nothing was.

    Args:
        exc: the failure of the last (most degraded) attempt: an
            :class:`~optgesture.errors.UnreachableTargetsError` or a
            :class:`~optgesture.errors.SolveError` (others are returned as they are).
        steps: the degradation records taken, in order.

    """
    if not steps:
        return exc
    first: dict[str, Any] = {}
    last: dict[str, Any] = {}
    for rec in steps:
        first.setdefault(rec["key"], rec["from"])
        last[rec["key"]] = rec["to"]
    changes = ", ".join(f"{k} {short_value(first[k])} -> {short_value(last[k])}" for k in first)
    note = f"after {len(steps)} degradation step{'s' * (len(steps) > 1)} ({changes})"
    if isinstance(exc, UnreachableTargetsError):
        return UnreachableTargetsError(exc.source, exc.key, f"{exc.reason}, {note}", exc.targets)
    if isinstance(exc, SolveError):
        return SolveError(f"{exc}, {note}", exc.stats)
    return exc


def short_value(value: Any) -> str:
    """A degradation step's value for people: floats to 4 significant digits."""
    if isinstance(value, tuple | list):
        return "[" + ", ".join(short_value(v) for v in value) + "]"
    return f"{value:.4g}" if isinstance(value, float) else str(value)
