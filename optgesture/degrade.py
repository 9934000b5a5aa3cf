"""Graceful degradation: when a shape cannot be traced, trace less of it, by a fixed policy.

A failure is classed by what stopped it:

- ``workspace``: goals out of the arms' reach (:class:`UnreachableTargetsError`);
- ``budget``: the stroke takes longer than its budget (the ``stroke_budget`` check);
- ``limits``: anything else the verification or the solver refused (joint limits, tracking,
  hand separation, collisions, a requested duration).

The next step is the first of ``degradation.steps`` that still applies: ``fewer_points``
halves ``sampling.n`` (a multiple of the hands, not below ``min_points``); ``simplify`` turns a
mesh into its convex hull and then its bounding box (primitives are simple already);
``smaller`` scales ``object.size`` by :data:`SHRINK` (not below ``min_scale`` of the original).
Out of reach, only ``smaller`` helps. Joints are never clipped: each step is a new problem,
solved and verified in full. Every step taken is recorded with its reason.
"""

from __future__ import annotations

import dataclasses
import logging
from typing import Any

from optgesture.errors import SolveError, UnreachableTargetsError
from optgesture.spec import LoadedSpec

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
) -> tuple[LoadedSpec, dict[str, Any]] | None:
    """The spec after the next degradation step, and its record; None when none is left.

    Args:
        loaded: the spec that failed.
        original: the spec as given (for ``min_scale``).
        kind: ``workspace``, ``budget`` or ``limits``.
        why: the failure, for the record.
        n_effectors: hands (``sampling.n`` stays a multiple).
        gesture_size: the robot's default object size [m] (when ``object.size`` is unset).

    """
    s = loaded.spec
    d = s.degradation
    if not d.enabled:
        return None
    steps = ["smaller"] if kind == "workspace" else list(d.steps)
    for step in steps:
        change = None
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
        if change is not None:
            return _apply(loaded, step, kind, why, *change)
    return None


def _apply(
    loaded: LoadedSpec, step: str, kind: str, why: str, section: str, key: str, old, new
) -> tuple[LoadedSpec, dict[str, Any]]:
    """The spec with ``section.key = new``, and the step's record."""
    s = loaded.spec
    part = getattr(s, section).model_copy(update={key: new})
    spec = s.model_copy(update={section: part})
    name = f"{section}.{key}"
    log.info("%s: degrading (%s): %s %s -> %s, because %s", loaded.name, step, name, old, new, why)
    record = {"step": step, "failure": kind, "why": why, "key": name, "from": old, "to": new}
    return dataclasses.replace(loaded, spec=spec), record


def classify(failed: list[str]) -> str:
    """The failure kind of a list of failed check names."""
    return "budget" if failed == ["stroke_budget"] else "limits"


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
    return f"{value:.4g}" if isinstance(value, float) else str(value)
