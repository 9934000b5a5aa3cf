"""The blocks of a result's trajectory document, and the cleaning that makes it JSON-ready.

The format is described in :mod:`optgesture.io.trajectory`, whose ``to_dict`` puts these
blocks together: the hands and their targets, the solver's figures (deterministic ones in
``solver``, the run's in ``run``), the schedule of the timing block, and the audience.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from optgesture.pipeline.result import Result

#: The solver's figures that vary from run to run: in the ``run`` block, not ``solver``.
RUN_KEYS = (
    "solve_time",
    "build_time",
    "warm_start_time",
    "total_solve_time",
    "solver_built",
    "discarded_solve_time",
)


def clean(x: Any) -> Any:
    """JSON-ready copy: arrays to lists, numpy scalars to Python, NaN/inf to None."""
    if isinstance(x, dict):
        return {str(k): clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [clean(v) for v in x]
    if isinstance(x, np.ndarray):
        if x.dtype.kind == "f" and np.isfinite(x).all():
            return x.tolist()  # Python floats already: no per-element pass (2 MB files)
        return clean(x.tolist())
    if isinstance(x, np.bool_ | bool):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        v = float(x)
        return v if math.isfinite(v) else None
    return x


def effectors_block(result: Result) -> list[dict[str, Any]]:
    """Per hand: its frame, approach axis, arm joints, ROS controller and targets."""
    r, g = result.robot, result.goals
    times = result.target_times
    drawing = result.samples.drawn(g.indices)
    effectors = []
    for e, ee in enumerate(r.config.end_effectors):
        targets = [
            {
                "tuple": m,
                "sample": int(g.indices[m, e]),
                "position": g.positions[m, e],
                "normal": g.normals[m, e],
                "rotation": g.rotations[m, e],
                "time": float(times[m]),
                "drawing": bool(drawing[m, e]),
            }
            for m in range(g.n_tuples)
        ]
        effectors.append(
            {
                "name": ee.name,
                "frame": ee.tool_frame,
                "approach_axis": ee.approach_axis,
                "joints": list(ee.joints),
                "controller": ee.controller or ee.name,
                "action": ee.action or f"/{ee.controller or ee.name}/follow_joint_trajectory",
                "targets": targets,
            }
        )
    return effectors


def solver_block(stats: dict[str, Any]) -> dict[str, Any]:
    """The solver's statistics without the figures that vary from run to run."""
    return {
        k: v
        if k != "attempts"
        else [{a: b for a, b in att.items() if a not in RUN_KEYS} for att in v]
        for k, v in stats.items()
        if k not in RUN_KEYS
    }


def run_block(stats: dict[str, Any]) -> dict[str, Any]:
    """The solver's figures that vary from run to run (wall-clock times, solver reuse)."""
    return {k: stats[k] for k in RUN_KEYS if k in stats}


def schedule_block(result: Result) -> dict[str, Any]:
    """Phases, sync points and speech of the timing block (empty without a schedule)."""
    plan = getattr(result, "schedule", None)
    if plan is None:
        return {}
    out: dict[str, Any] = {
        "phases": dict(plan.phases),
        "stroke": list(plan.stroke),
        "sync_points": dict(plan.sync_points),
        "stroke_budget": plan.budget,
    }
    if plan.speech is not None:
        out["speech"] = {
            "start": plan.speech_start,
            "keyword": plan.speech.words[plan.speech.keyword].text,
            "keyword_index": plan.speech.keyword,
            "estimated": plan.speech.estimated,
            "words": plan.words(),
        }
    return out


def audience_block(result: Result) -> dict[str, Any]:
    """The viewers (eye positions in the base frame [m], weights) and how they combine."""
    aud = getattr(result, "audience", None)
    if aud is None:
        return {}
    return {
        "combine": aud.combine,
        "viewers": [{"position": v.eye, "weight": v.weight} for v in aud.viewers],
        "view_direction": aud.direction,
    }
