"""Warm starts in a batch: each problem starts from the solution of its group's anchor.

Problems of a batch that trace the same object with the same robot, targets and knots (a
sweep over sizes, centres, durations, weights or viewers) have similar solutions. With
``warm_start="anchor"`` the first problem of each such group (in the batch's order: the
*anchor*) is solved first, from the spec's own initial guess; every other problem of the
group starts Ipopt from the anchor's joint angles at the knots. On the reference class this
cuts Ipopt's iterations about 3.5x (``benchmarks/batch_bench.py``) and reaches the same
objective.

The outputs stay deterministic: a problem's result depends on its spec and its anchor's spec
alone, not on the backend, the number of workers, the order in which jobs finish, or on
which run of a resumed batch solved the anchor. A warm-started job's digest combines both
specs' digests, so a changed anchor makes its dependents stale. Each solved problem's knots
are written beside its trajectory (:data:`KNOTS_FILE`): a resumed batch reads the anchor's
from there.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from optgesture.batch.sweep import Job

KNOTS_FILE = "knots.json"
MODES = ("off", "anchor")


def group_key(job: Job) -> tuple:
    """What problems must share to start from one another's solution (a hashable key).

    The robot, the object (primitive, mesh or keyframes), the sampling mode and count, the
    depiction technique, the grouping, the knots and phases, the orientation mode and the
    planner: the NLP's structure and the kind of path. Sizes, centres, durations, weights and
    viewers may differ.
    """
    s = job.loaded().spec
    o = s.object
    shape = o.mesh or o.primitive or ("keyframes", len(o.keyframes or []))
    return (
        s.robot,
        json.dumps(shape, default=str),
        s.sampling.mode,
        s.technique,
        s.sampling.n,
        s.goals.grouping,
        json.dumps(s.goals.tuples),
        s.optimization.knots,
        s.optimization.phase_knots,
        s.timing.phases,
        s.optimization.orientation,
        s.optimization.planner,
    )


def anchors(jobs: list[Job]) -> dict[str, Job]:
    """Each job's anchor (the first job of its group, in order); anchors map to themselves."""
    first: dict[tuple, Job] = {}
    out: dict[str, Job] = {}
    for job in jobs:
        out[job.name] = first.setdefault(group_key(job), job)
    return out


def depend(job: Job, anchor: Job) -> Job:
    """The job, warm-started from ``anchor``: its digest combines both specs'."""
    digest = hashlib.sha256(f"{job.digest}:anchor:{anchor.digest}".encode()).hexdigest()[:16]
    return dataclasses.replace(job, digest=digest, warm_from=anchor.name)


def knots_text(angles: np.ndarray) -> str:
    """The knots file of a solved problem: ``{"angles": [[...], ...]}`` [rad]."""
    rows = np.asarray(angles, float).tolist()
    return json.dumps({"angles": rows}, separators=(",", ":")) + "\n"


def parse_knots(text: str) -> np.ndarray | None:
    """The (K, nv) knots of a knots file's text, or None if it holds none."""
    try:
        data: Any = json.loads(text)
        angles = np.asarray(data["angles"], float)
    except (ValueError, KeyError, TypeError):
        return None
    if angles.ndim != 2 or not np.all(np.isfinite(angles)):
        return None
    return angles


def read_knots(folder: Path) -> np.ndarray | None:
    """The knots a finished problem wrote into its folder, or None."""
    try:
        return parse_knots((folder / KNOTS_FILE).read_text(encoding="utf-8"))
    except OSError:
        return None
