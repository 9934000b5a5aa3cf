"""Reading a BML block back: the gesture's sync points and references, and its speech.

The block is the one :func:`optgesture.io.bml.write_bml` writes (its layout is described
there); times come back in trajectory time, from the gesture's start.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from optgesture.errors import TrajectoryFormatError
from optgesture.io.bml import BML_NS, BML_SYNC, OPTGESTURE_NS, SYNC_POINTS


def _time(gesture: ET.Element, name: str, src: str) -> float:
    """A sync point's block time [s]: the core attribute's number, else the extension's."""
    bml = BML_SYNC[name]
    for key in (f"{{{OPTGESTURE_NS}}}{bml}", bml):
        value = gesture.get(key)
        if value is None:
            continue
        try:
            return float(value)
        except ValueError:
            if key == bml and f"{{{OPTGESTURE_NS}}}{bml}" not in gesture.attrib:
                raise TrajectoryFormatError(
                    f"{src}: the gesture's {bml} is not a time in seconds: {value!r}"
                ) from None
    raise TrajectoryFormatError(f"{src}: the gesture has no {bml} sync point")


def read_bml(path: str | Path) -> dict[str, Any]:
    """Read a BML file written by export (its first ``<gesture>`` and ``<speech>``).

    Args:
        path: the BML file.

    Returns:
        ``bml_id``, ``character_id`` (or None), ``gesture_id``, ``lexeme``, ``mode`` (or
        None), ``trajectory`` (the ``optgesture:trajectory`` reference, or None),
        ``sync_points``: sync point name (:data:`SYNC_POINTS`) -> time [s] in trajectory
        time (from the gesture's start), ``references``: BML sync point name -> the core
        attribute's text (a time or a sync reference), and ``speech``: None, or ``id``,
        ``start`` [s] in trajectory time, ``text`` (without markers) and ``keyword`` (the
        word after the ``kw`` marker).

    Raises:
        TrajectoryFormatError: unreadable, not XML (truncated?), not a BML 1.0 block, no
            gesture, or a sync point missing or not a number; one line naming the file.

    """
    src = str(path)
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        raise TrajectoryFormatError(f"{src}: file not found") from None
    except OSError as exc:
        raise TrajectoryFormatError(f"{src}: cannot read ({exc.__class__.__name__})") from None
    try:
        root = ET.fromstring(raw)
    except ET.ParseError as exc:
        line, col = exc.position
        raise TrajectoryFormatError(
            f"{src}: not valid XML (truncated?) at line {line}, column {col + 1}"
        ) from None
    if root.tag != f"{{{BML_NS}}}bml":
        raise TrajectoryFormatError(f"{src}: not a BML 1.0 block (root element {root.tag!r})")
    gesture = root.find(f"{{{BML_NS}}}gesture")
    if gesture is None:
        raise TrajectoryFormatError(f"{src}: no <gesture> in the BML block")
    block = {name: _time(gesture, name, src) for name in SYNC_POINTS}
    origin = block["start"]
    return {
        "bml_id": root.get("id"),
        "character_id": root.get("characterId"),
        "gesture_id": gesture.get("id"),
        "lexeme": gesture.get("lexeme"),
        "mode": gesture.get("mode"),
        "trajectory": gesture.get(f"{{{OPTGESTURE_NS}}}trajectory"),
        "sync_points": {name: t - origin for name, t in block.items()},
        "references": {BML_SYNC[n]: gesture.get(BML_SYNC[n]) for n in SYNC_POINTS},
        "speech": _speech(root, origin),
    }


def _speech(root: ET.Element, origin: float) -> dict[str, Any] | None:
    """The block's first ``<speech>``: id, start [s] in trajectory time, text, keyword."""
    speech = root.find(f"{{{BML_NS}}}speech")
    if speech is None:
        return None
    text = speech.find(f"{{{BML_NS}}}text")
    marker = text.find(f"{{{BML_NS}}}sync") if text is not None else None
    after = (marker.tail or "") if marker is not None else ""
    return {
        "id": speech.get("id"),
        "start": float(speech.get("start", "0")) - origin,
        "text": "".join(text.itertext()) if text is not None else "",
        "keyword": after.split()[0].strip(".,;:!?") if after.split() else None,
    }
