"""The trajectory document of a result: what a trajectory file is made from.

:func:`to_dict` puts the blocks together (the format is :mod:`optgesture.io.trajectory`'s):
the robot, the samples, the hands and their targets, the object, the resolved spec, the
solver's figures, the timing and its schedule, the audience, the fitting and degradation
steps, the verification and its content hash. :func:`write_trajectory` writes it atomically.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

from optgesture.atomic import write_atomic
from optgesture.io.document import clean, run_block, solver_block
from optgesture.io.integrity import content_hash
from optgesture.io.provenance import robot_block
from optgesture.io.trajectory import FORMAT, VERSION, dumps
from optgesture.pipeline.result import Result
from optgesture.timing.fit import summary
from optgesture.version import __version__


def to_dict(result: Result, path: str | Path | None = None) -> dict[str, Any]:
    """The trajectory document of a result.

    Args:
        result: the solve's result.
        path: the file the document is written to: a user robot config is named relative
            to its folder; None names it by its absolute path only.

    """
    r, tm = result.robot, result.timed
    st = result.path.stats.to_dict()
    doc = {
        "format": FORMAT,
        "version": VERSION,
        "name": result.loaded.name,
        "verified": result.verified,
        "generator": f"optgesture {__version__}",
        "robot": robot_block(r, path),
        "joint_names": list(r.joint_names),
        "continuous": r.continuous,
        "times": tm.times,
        "positions": tm.positions,
        "velocities": tm.velocities,
        "accelerations": tm.accelerations,
        "end_effectors": effectors_block(result),
        "object": {
            "source": result.obj.source,
            "size": result.obj.size,
            "T_base_object": result.obj.T_base_object,
            "T_object_file": result.obj.T_object_file,
            "depiction": result.samples.depiction or None,
        },
        "spec": result.loaded.spec.model_dump(mode="json"),
        "solver": solver_block(st),
        "timing": {
            "duration": tm.duration,
            "minimal_duration": tm.minimal_duration,
            "requested_duration": tm.requested_duration,
            "duration_feasible": tm.duration_feasible,
            "limit_scale": tm.limit_scale,
            "rate": result.loaded.spec.timing.rate,
            **schedule_block(result),
        },
        "audience": audience_block(result),
        "fit": fit_block(result),
        "degradation": list(result.degradation),
        "verification": {
            "passed": result.report.passed,
            "checks": [asdict(c) for c in result.report.checks],
            "targets": list(result.report.targets),
            "metrics": result.report.metrics,
        },
        "run": run_block(st),
    }
    out: dict[str, Any] = clean(doc)
    out["verification"]["content_hash"] = content_hash(out)
    return out


def fit_block(result: Result) -> dict[str, Any]:
    """The fitting block: its one-line summary and its steps."""
    steps = result.fit
    return {
        "summary": summary(steps, result.schedule),
        "steps": [st.to_dict() for st in steps],
    }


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


def schedule_block(result: Result) -> dict[str, Any]:
    """Phases, sync points and speech of the timing block (empty without a schedule)."""
    plan = result.schedule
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
    aud = result.audience
    if aud is None:
        return {}
    return {
        "combine": aud.combine,
        "viewers": [{"position": v.eye, "weight": v.weight} for v in aud.viewers],
        "view_direction": aud.direction,
    }


def to_dict_text(result: Result, path: str | Path | None = None) -> str:
    """The trajectory document of a result, as the text of a trajectory file.

    ``path`` as :func:`to_dict` takes it; the layout is :func:`optgesture.io.trajectory.dumps`'s.
    """
    return dumps(to_dict(result, path))


def write_trajectory(result: Result, path: str | Path) -> Path:
    """Write a result's trajectory file atomically (temp file in the same folder, rename)."""
    return write_atomic(path, to_dict_text(result, path))
