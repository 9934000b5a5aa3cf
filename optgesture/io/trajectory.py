"""The trajectory file format (JSON), written atomically and read back with validation.

Format ``optgesture.trajectory`` version 2, one JSON object:

- ``format``, ``version``, ``name``, ``verified`` (bool), ``generator`` (optgesture version)
- ``robot``: what finds the robot again on another machine and recomputes its hands
  (:mod:`optgesture.io.provenance`): ``name``, ``bundled``, ``config`` (a user config's path
  relative to the file), ``config_path`` (a hint), ``config_sha256``, ``urdf`` (a portable
  reference such as ``example-robot-data:robots/pr2_description/urdf/pr2.urdf``),
  ``urdf_path`` (a hint), ``urdf_sha256``, ``base_frame``, ``meshes`` (false: the robot's
  meshes are not installed and collisions and playback used the config's capsule proxies;
  see ``verification.metrics.collision_geometry``), ``locked`` (every other URDF joint's
  value [rad or m]), ``tools`` (per hand its URDF frame and 4x4 ``T_frame_tool``)
- ``joint_names`` (nv), ``continuous`` (nv bools)
- ``times`` (T) [s]; ``positions``, ``velocities``, ``accelerations`` (T x nv) [rad, rad/s,
  rad/s^2], sampled uniformly at ``timing.rate`` [Hz]
- ``end_effectors``: per hand ``name``, ``frame``, ``approach_axis``, ``joints`` (its arm's),
  ``controller`` and ``action`` (its ROS joint trajectory controller and FollowJointTrajectory
  action, from the robot config), and ``targets``: per goal
  ``tuple``, ``sample``, ``position`` [m], ``normal``, ``rotation`` (3x3 ``R_base_goal``),
  ``time`` [s] at which it is reached, ``drawing`` (whether the hand draws there: false where
  it holds still while the other draws; the legibility reading takes a hand's path between
  two consecutive targets as drawn when it draws at both)
- ``object``: ``source``, ``size`` [m], ``T_base_object``, ``T_object_file`` (4x4),
  ``depiction`` (the stroke technique that drew the targets and why, or null)
- ``spec``: the spec as resolved (every default filled in)
- ``solver``: status, iterations, objective, knots, warm_start
- ``timing``: duration, minimal_duration, requested_duration, duration_feasible, limit_scale,
  rate, and with phases: ``phases`` (preparation, stroke, retraction durations [s]), ``stroke``
  (start, end [s]), ``sync_points`` (BML 1.0 name -> time [s]), ``stroke_budget`` [s] or
  null, and with speech ``speech`` (``start``: when the utterance starts in trajectory time
  [s], ``keyword``, ``keyword_index``, ``estimated``, ``words``: word, start, end [s] in
  trajectory time);
- ``audience``: combine, viewers (position [m], weight), view_direction
- ``fit``: ``summary`` (one line: whether the stroke fits its budget and what fitting changed,
  or null without a budget) and ``steps``: the fitting steps taken over the stroke budget
  before any degradation (:mod:`optgesture.timing.fit`: lever, key, before, after, bound,
  stroke_before, stroke_after, budget, why); files written before it have none (read back
  by :func:`optgesture.timing.fit.steps_from`)
- ``degradation``: the steps taken when the shape could not be traced as given (step,
  failure, why, key, from, to); ``spec`` is then the degraded spec (and fitted)
- ``verification``: ``passed``, ``checks`` (name, passed, value, limit, detail), ``targets``
  (per goal errors), ``metrics``, ``content_hash`` (``sha256:...`` over the samples, the
  robot and the hands: :mod:`optgesture.io.integrity`; export re-checks it)
- ``run``: figures that vary from run to run (wall-clock times, whether a built solver was
  reused); everything else is deterministic for a given spec and seed.

The file is indented one space per level, except the sampled arrays: one sample per line.

Version 1 files (absolute paths into the writer's install, no hashes) are read and migrated
(:mod:`optgesture.io.migrate`); they have no content hash, so export refuses them.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

from optgesture.errors import TrajectoryFormatError
from optgesture.io.atomic import write_atomic
from optgesture.io.files import read_text
from optgesture.io.integrity import content_hash
from optgesture.io.migrate import migrate
from optgesture.io.provenance import FILE_KEY, robot_block

if TYPE_CHECKING:
    from optgesture.pipeline.result import Result

FORMAT = "optgesture.trajectory"
VERSION = 2
REQUIRED = ("joint_names", "times", "positions", "velocities", "accelerations", "robot")
ARRAYS = ("positions", "velocities", "accelerations")


def _clean(x: Any) -> Any:
    """JSON-ready copy: arrays to lists, numpy scalars to Python, NaN/inf to None."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    if isinstance(x, np.ndarray):
        if x.dtype.kind == "f" and np.isfinite(x).all():
            return x.tolist()  # Python floats already: no per-element pass (2 MB files)
        return _clean(x.tolist())
    if isinstance(x, np.bool_ | bool):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        v = float(x)
        return v if math.isfinite(v) else None
    return x


def to_dict(result: Result, path: str | Path | None = None) -> dict[str, Any]:
    """The trajectory document of a result.

    Args:
        result: the solve's result.
        path: the file the document is written to: a user robot config is named relative
            to its folder; None names it by its absolute path only.

    """
    from optgesture import __version__

    r, g, tm = result.robot, result.goals, result.timed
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
    st = result.path.stats.to_dict()
    run_keys = (
        "solve_time",
        "build_time",
        "warm_start_time",
        "total_solve_time",
        "solver_built",
        "discarded_solve_time",
    )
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
        "end_effectors": effectors,
        "object": {
            "source": result.obj.source,
            "size": result.obj.size,
            "T_base_object": result.obj.T_base_object,
            "T_object_file": result.obj.T_object_file,
            "depiction": result.samples.depiction or None,
        },
        "spec": result.loaded.spec.model_dump(mode="json"),
        "solver": {
            k: v
            if k != "attempts"
            else [{a: b for a, b in att.items() if a not in run_keys} for att in v]
            for k, v in st.items()
            if k not in run_keys
        },
        "timing": {
            "duration": tm.duration,
            "minimal_duration": tm.minimal_duration,
            "requested_duration": tm.requested_duration,
            "duration_feasible": tm.duration_feasible,
            "limit_scale": tm.limit_scale,
            "rate": result.loaded.spec.timing.rate,
            **_schedule(result),
        },
        "audience": _audience(result),
        "fit": fit_block(result),
        "degradation": list(getattr(result, "degradation", [])),
        "verification": {
            "passed": result.report.passed,
            "checks": [asdict(c) for c in result.report.checks],
            "targets": list(result.report.targets),
            "metrics": result.report.metrics,
        },
        "run": {k: st[k] for k in run_keys if k in st},
    }
    doc = _clean(doc)
    doc["verification"]["content_hash"] = content_hash(doc)
    return doc


def _schedule(result: Result) -> dict[str, Any]:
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


def fit_block(result: Result) -> dict[str, Any]:
    """The fitting block: its one-line summary and its steps."""
    from optgesture.timing.fit import summary

    steps = tuple(getattr(result, "fit", ()))
    return {
        "summary": summary(steps, getattr(result, "schedule", None)),
        "steps": [st.to_dict() for st in steps],
    }


def _audience(result: Result) -> dict[str, Any]:
    """The viewers (eye positions in the base frame [m], weights) and how they combine."""
    aud = getattr(result, "audience", None)
    if aud is None:
        return {}
    return {
        "combine": aud.combine,
        "viewers": [{"position": v.eye, "weight": v.weight} for v in aud.viewers],
        "view_direction": aud.direction,
    }


def _rows(values: list) -> str:
    """A sampled array as JSON, one sample per line.

    orjson writes the shortest text that reads back to the same float, as the json module
    does, 13x faster (3 ms against 32 ms for 2200 x 14 numbers). The values are
    :func:`_clean` (no NaN: orjson would write null where json refuses).
    """
    text = orjson.dumps(values).decode()
    if text.startswith("[["):  # (T, nv): a line per row
        return "[\n  " + text[1:-1].replace("],[", "],\n  [") + "\n ]"
    return text


def to_dict_text(result: Result, path: str | Path | None = None) -> str:
    """The trajectory document of a result, as the text of a trajectory file.

    Indented one space per level, except the sampled arrays (``times``, ``positions``,
    ``velocities``, ``accelerations``): one sample per line, without spaces. ``path`` as
    :func:`to_dict` takes it.
    """
    doc = to_dict(result, path)
    sampled = ("times", *ARRAYS)
    marks = {k: f"@@optgesture-{k}@@" for k in sampled}
    text = json.dumps({k: marks.get(k, v) for k, v in doc.items()}, indent=1, allow_nan=False)
    for k in sampled:
        text = text.replace(json.dumps(marks[k]), _rows(doc[k]), 1)
    return text + "\n"


def write_trajectory(result: Result, path: str | Path) -> Path:
    """Write a result's trajectory file atomically (temp file in the same folder, rename)."""
    return write_atomic(path, to_dict_text(result, path))


def read_trajectory(path: str | Path) -> dict[str, Any]:
    """Read and check a trajectory file.

    Returns:
        The document at the current version (older versions migrated), with ``times`` (T,)
        and ``positions``/``velocities``/``accelerations`` (T, nv) as numpy arrays, and
        ``file``: the file's absolute path (relative references start from its folder).

    Raises:
        TrajectoryFormatError: not JSON, truncated, another format or version, or arrays of
            inconsistent shapes.

    """
    src = str(path)
    text = read_text(path)
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise TrajectoryFormatError(
            f"{src}: not valid JSON (truncated?) at line {exc.lineno}, column {exc.colno}"
        ) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        got = doc.get("format") if isinstance(doc, dict) else type(doc).__name__
        raise TrajectoryFormatError(f"{src}: not an {FORMAT} file (format: {got!r})")
    version = doc.get("version")
    if type(version) is not int or not 1 <= version <= VERSION:
        raise TrajectoryFormatError(
            f"{src}: format version {doc.get('version')!r} is not supported (this optgesture "
            f"reads versions 1 to {VERSION})"
        )
    missing = [k for k in REQUIRED if k not in doc]
    if missing:
        raise TrajectoryFormatError(f"{src}: missing keys {missing}")
    names = doc["joint_names"]
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise TrajectoryFormatError(f"{src}: joint_names must be a list of joint names")
    for k in ("robot", "verification"):
        if k in doc and not isinstance(doc[k], dict):
            raise TrajectoryFormatError(f"{src}: {k} must be an object")
    nv = len(names)
    arrays = {}
    for k in ("times", *ARRAYS):
        try:
            arrays[k] = np.asarray(doc[k], dtype=float)
        except (TypeError, ValueError):
            raise TrajectoryFormatError(f"{src}: {k} must be a (nested) list of numbers") from None
    times = arrays.pop("times")
    if times.ndim != 1 or len(times) == 0:
        raise TrajectoryFormatError(f"{src}: times must be a non-empty list of numbers")
    for k, a in arrays.items():
        if a.shape != (len(times), nv):  # no reshape: a transposed array must not pass
            raise TrajectoryFormatError(
                f"{src}: {k} has shape {list(a.shape)}, expected [{len(times)}, {nv}] "
                f"({len(times)} times x {nv} joint_names)"
            )
    doc["times"] = times
    doc.update(arrays)
    doc = migrate(doc)
    doc[FILE_KEY] = str(Path(path).resolve())
    return doc
