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
  by :func:`optgesture.timing.fit_step.steps_from`)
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
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

from optgesture.errors import TrajectoryFormatError
from optgesture.io.files import read_text
from optgesture.io.migrate import migrate
from optgesture.io.provenance import FILE_KEY

if TYPE_CHECKING:
    pass

FORMAT = "optgesture.trajectory"
VERSION = 2
REQUIRED = ("joint_names", "times", "positions", "velocities", "accelerations", "robot")
ARRAYS = ("positions", "velocities", "accelerations")


def _rows(values: list) -> str:
    """A sampled array as JSON, one sample per line.

    orjson writes the shortest text that reads back to the same float, as the json module
    does, 13x faster (3 ms against 32 ms for 2200 x 14 numbers). The values are
    (:func:`optgesture.io.document.clean`: no NaN: orjson would write null where json refuses).
    """
    text = orjson.dumps(values).decode()
    if text.startswith("[["):  # (T, nv): a line per row
        return "[\n  " + text[1:-1].replace("],[", "],\n  [") + "\n ]"
    return text


def dumps(doc: dict[str, Any]) -> str:
    """A trajectory document (JSON-ready) as the text of a trajectory file.

    Indented one space per level, except the sampled arrays (``times``, ``positions``,
    ``velocities``, ``accelerations``): one sample per line, without spaces.
    """
    sampled = ("times", *ARRAYS)
    marks = {k: f"@@optgesture-{k}@@" for k in sampled}
    text = json.dumps({k: marks.get(k, v) for k, v in doc.items()}, indent=1, allow_nan=False)
    for k in sampled:
        text = text.replace(json.dumps(marks[k]), _rows(doc[k]), 1)
    return text + "\n"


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
