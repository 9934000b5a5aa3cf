"""BML export: a BML 1.0 ``<bml>`` block with the gesture, its sync points and its speech.

The block (namespace :data:`BML_NS`) holds a ``<gesture>`` and, with speech timing
(``timing.speech``), the utterance as a ``<speech>`` whose text has a ``<sync id="kw"/>``
marker at the keyword's onset. The gesture's sync points are then references to that marker
with the trajectory's offsets [s] from the onset (``strokeStart="speech1:kw"``,
``start="speech1:kw-1.2535"``): a robot trajectory has a fixed timing, so a realizer whose
speech synthesis places the keyword elsewhere moves the whole gesture rather than stretching
it. A BML 1.0 sync attribute holds one value, so the absolute times [s] are then given as the
extension attributes ``optgesture:<syncPoint>``; without speech they are the core attributes'
values. Times are block times: the block starts at the earlier of the gesture's start and the
utterance's (the robot may speak first)::

    <bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:optgesture="urn:optgesture"
         id="bml1" characterId="pr2">
      <speech id="speech1" start="0.187"><text>This is a <sync id="kw"/>ball</text></speech>
      <gesture id="gesture1" lexeme="say_rugby_ball" mode="BOTH_HANDS"
               start="speech1:kw-1.2535" ready="speech1:kw" strokeStart="speech1:kw" ...
               optgesture:start="0.0" optgesture:strokeStart="1.2535" ...
               optgesture:trajectory="trajectory.json" />
    </bml>

Sync point attributes are spelt as BML 1.0 does (:data:`BML_SYNC`: ``strokeStart``,
``strokeEnd``); the trajectory document and the result of
:func:`~optgesture.io.bml_read.read_bml` keep the document's names (:data:`SYNC_POINTS`:
``stroke_start``, ``stroke_end``). ``lexeme`` is the trajectory's ``name``: BML 1.0 gesture
lexemes are an open set naming entries of the realizer's gesture lexicon, where an integrator
registers the trajectory (``optgesture:trajectory``, relative to the BML file); a realizer that
knows neither reports an unknown lexeme instead of playing a canned gesture (as ``BEAT`` would).
``mode`` is ``BOTH_HANDS``, or ``LEFT_HAND`` / ``RIGHT_HAND`` when only the ``left`` or
``right`` end-effector has targets.

Sync points (:func:`sync_points`), from the target times ``t_1 <= ... <= t_m`` (the distinct
``end_effectors[*].targets[*].time``, in s) and the duration ``T`` (the last sample time):
start 0; ready and stroke_start t_1; stroke t_(m // 2 + 1); stroke_end and relax t_m; end T.
When the document has phases, ``timing.sync_points`` (name -> time [s]) replaces these (the
others stay); the result must be non-decreasing in that order.
"""

from __future__ import annotations

import io
import logging
import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from optgesture.atomic import write_atomic
from optgesture.errors import TrajectoryFormatError
from optgesture.io.bml_speech import KEYWORD_SYNC, SPEECH_ID, speech_element, spoken
from optgesture.io.samples import SOURCE, from_document

logger = logging.getLogger(__name__)

BML_NS = "http://www.bml-initiative.org/bml/bml-1.0"
OPTGESTURE_NS = "urn:optgesture"
SYNC_POINTS = ("start", "ready", "stroke_start", "stroke", "stroke_end", "relax", "end")
BML_SYNC = {n: n for n in SYNC_POINTS} | {"stroke_start": "strokeStart", "stroke_end": "strokeEnd"}
"""The document's sync point names -> BML 1.0's spelling."""
MODES = {"left": "LEFT_HAND", "right": "RIGHT_HAND"}


def _is_number(x: Any) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)


def target_times(doc: Mapping[str, Any]) -> list[float]:
    """The distinct target times [s] of a trajectory document, sorted.

    Raises:
        TrajectoryFormatError: no ``end_effectors[*].targets[*].time``, or not numbers.

    """
    times = set()
    effectors = doc.get("end_effectors")
    for ee in effectors if isinstance(effectors, list) else []:
        for target in ee.get("targets", []) if isinstance(ee, Mapping) else []:
            t = target.get("time") if isinstance(target, Mapping) else None
            if not _is_number(t):
                raise TrajectoryFormatError(f"{SOURCE}: a target time is not a number: {t!r}")
            times.add(float(t))
    if not times:
        raise TrajectoryFormatError(
            f"{SOURCE}: no end_effectors[*].targets[*].time to place the BML sync points at"
        )
    return sorted(times)


def sync_points(doc: Mapping[str, Any]) -> dict[str, float]:
    """The BML sync points [s] of a trajectory document (see the module docstring).

    Raises:
        TrajectoryFormatError: the document is malformed, ``timing.sync_points`` names an
            unknown sync point or a non-number, or the points are not non-decreasing.

    """
    end = float(from_document(doc).times[-1])
    ts = target_times(doc)
    points = {
        "start": 0.0,
        "ready": ts[0],
        "stroke_start": ts[0],
        "stroke": ts[len(ts) // 2],
        "stroke_end": ts[-1],
        "relax": ts[-1],
        "end": end,
    }
    timing = doc.get("timing")
    given = timing.get("sync_points") if isinstance(timing, Mapping) else None
    if given is not None:
        if not isinstance(given, Mapping):
            raise TrajectoryFormatError(f"{SOURCE}: timing.sync_points must be a mapping")
        for name, t in given.items():
            if name not in SYNC_POINTS:
                raise TrajectoryFormatError(
                    f"{SOURCE}: timing.sync_points: unknown sync point {name!r}; "
                    f"valid: {', '.join(SYNC_POINTS)}"
                )
            if not _is_number(t):
                raise TrajectoryFormatError(f"{SOURCE}: timing.sync_points.{name} is {t!r}")
            points[name] = float(t)
    values = [points[k] for k in SYNC_POINTS]
    if any(b < a for a, b in zip(values, values[1:], strict=False)):
        raise TrajectoryFormatError(
            f"{SOURCE}: sync points are not in order: "
            + ", ".join(f"{k}={points[k]:g}" for k in SYNC_POINTS)
        )
    return points


def _reference(trajectory: str | Path, path: Path) -> str:
    ref = str(trajectory)
    if "://" in ref:
        return ref
    try:
        ref = os.path.relpath(ref, start=path.parent)
    except ValueError:  # another drive (Windows)
        pass
    return Path(ref).as_posix()


def _mode(doc: Mapping[str, Any]) -> str | None:
    """``BOTH_HANDS``, or the one hand (``left``/``right``) that has targets; None otherwise."""
    effectors = doc.get("end_effectors") or []
    hands = [e.get("name") for e in effectors if isinstance(e, Mapping) and e.get("targets")]
    if len(hands) == 1:
        return MODES.get(str(hands[0]))
    return "BOTH_HANDS" if len(hands) == 2 else None


def _lexeme(doc: Mapping[str, Any]) -> str:
    name = doc.get("name")
    text = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") if isinstance(name, str) else ""
    return text or "optgesture_gesture"


def _offset(dt: float) -> str:
    """A sync reference to the keyword marker, ``dt`` [s] after it (``speech1:kw-0.5``)."""
    ref = f"{SPEECH_ID}:{KEYWORD_SYNC}"
    text = np.format_float_positional(abs(dt), trim="-")  # round-trip, never 1e-05
    return ref if dt == 0 else f"{ref}{'+' if dt > 0 else '-'}{text}"


def write_bml(
    doc: Mapping[str, Any],
    path: str | Path,
    *,
    trajectory: str | Path | None = None,
    bml_id: str = "bml1",
    gesture_id: str = "gesture1",
) -> Path:
    """Write the BML block of a trajectory document, atomically.

    Args:
        doc: the trajectory document.
        path: the BML file.
        trajectory: the trajectory file the gesture refers to (``optgesture:trajectory``),
            written relative to the BML file's folder (a URI, containing ``://``, as is);
            None leaves the attribute out.
        bml_id: the block's id.
        gesture_id: the gesture's id.

    Returns:
        ``path``.

    Raises:
        TrajectoryFormatError: the document is malformed (see :func:`sync_points`,
            :func:`~optgesture.io.bml_speech.spoken`).

    """
    path = Path(path)
    points = sync_points(doc)
    said = spoken(doc)
    origin = min(0.0, said.start) if said is not None else 0.0  # trajectory time of block 0
    robot = doc.get("robot")
    character = robot.get("name") if isinstance(robot, Mapping) else None
    root = ET.Element("bml", {"xmlns": BML_NS, "xmlns:optgesture": OPTGESTURE_NS, "id": bml_id})
    if isinstance(character, str) and character:
        root.set("characterId", character)
    if said is not None:
        speech_element(root, said, said.start - origin)
    gesture = ET.SubElement(root, "gesture", {"id": gesture_id, "lexeme": _lexeme(doc)})
    mode = _mode(doc)
    if mode is not None:
        gesture.set("mode", mode)
    for name in SYNC_POINTS:
        at = points[name] - origin
        if said is None:
            gesture.set(BML_SYNC[name], repr(at))
        else:
            gesture.set(BML_SYNC[name], _offset(points[name] - said.onset))
    if said is not None:
        for name in SYNC_POINTS:
            gesture.set(f"optgesture:{BML_SYNC[name]}", repr(points[name] - origin))
    if trajectory is not None:
        gesture.set("optgesture:trajectory", _reference(trajectory, path))
    ET.indent(root)
    buf = io.BytesIO()
    ET.ElementTree(root).write(buf, encoding="utf-8", xml_declaration=True)
    out = write_atomic(path, buf.getvalue() + b"\n")
    logger.info("wrote %s", out)
    return out
