"""BML export checked by a validator written to the BML 1.0 standard (not by our reader).

The validator checks what a BML 1.0 parser relies on: the namespace, the core elements'
names and attributes (the seven gesture sync points spelt ``start``, ``ready``,
``strokeStart``, ``stroke``, ``strokeEnd``, ``relax``, ``end``; extensions only in another
namespace), ``<speech><text>`` with ``<sync id>`` markers, sync references
``behaviour:sync[+-offset]`` that resolve to ids in the block, and the sync points' order.
"""

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

import optgesture
from optgesture.io.bml import write_bml
from optgesture.io.export import export, read_bml
from optgesture.io.trajectory import read_trajectory
from optgesture.spec import spec_from_dict
from tests.utils import PROBLEMS

NS = "http://www.bml-initiative.org/bml/bml-1.0"
GESTURE_SYNC = ("start", "ready", "strokeStart", "stroke", "strokeEnd", "relax", "end")
ATTRIBUTES = {  # BML 1.0 core attributes of the behaviours exported
    "gesture": {"id", "lexeme", "mode", *GESTURE_SYNC},
    "speech": {"id", "start", "end"},
}
SYNC_OF = {"gesture": GESTURE_SYNC, "speech": ("start", "end")}
MODES = {"LEFT_HAND", "RIGHT_HAND", "BOTH_HANDS"}
REFERENCE = re.compile(r"^(?:(\w+):)?(\w+):(\w+)\s*(?:([+-])\s*(\d+(?:\.\d*)?(?:e-?\d+)?))?$")
UTTERANCE = "Look, this is a box that I found in the garden."


def validate(path, marker_times):
    """Check a BML 1.0 block; return each gesture sync point's block time [s].

    ``marker_times`` gives the time [s] of each speech sync marker (``speech1:kw``), as a
    realizer's speech synthesis would report it.
    """
    root = ET.parse(path).getroot()
    assert root.tag == f"{{{NS}}}bml", root.tag
    assert root.get("id") and {"id", "characterId", "composition"} >= set(root.attrib)
    behaviours = {}
    for el in root:
        ns, _, name = el.tag[1:].partition("}")
        assert ns == NS and name in ATTRIBUTES, el.tag
        core = {a for a in el.attrib if not a.startswith("{")}
        assert core <= ATTRIBUTES[name], f"{name}: not BML 1.0: {core - ATTRIBUTES[name]}"
        assert all(not a.startswith(f"{{{NS}}}") for a in el.attrib)
        assert el.get("id") and el.get("id") not in behaviours
        behaviours[el.get("id")] = (name, el)
    markers = {}
    for bid, (name, el) in behaviours.items():
        if name == "speech":
            (text,) = list(el)
            assert text.tag == f"{{{NS}}}text"
            for sync in text:
                assert sync.tag == f"{{{NS}}}sync" and not list(sync)
                assert set(sync.attrib) == {"id"}
                markers[f"{bid}:{sync.get('id')}"] = marker_times[f"{bid}:{sync.get('id')}"]
        else:
            assert el.get("lexeme")
            assert el.get("mode") in MODES | {None}
            assert all(el.get(s) is not None for s in GESTURE_SYNC)
    times = {}

    def resolve(value, seen=()):
        try:
            return float(value)
        except ValueError:
            pass
        m = REFERENCE.match(value.strip())
        assert m, f"not a time or a sync reference: {value!r}"
        block, bid, sync, sign, offset = m.groups()
        assert block in (None, root.get("id")), value
        assert bid in behaviours, f"{value}: no behaviour {bid!r}"
        kind, el = behaviours[bid]
        key = f"{bid}:{sync}"
        if key in markers:
            t = markers[key]
        else:
            assert sync in SYNC_OF[kind], f"{value}: {kind} has no sync point {sync!r}"
            assert key not in seen, f"circular reference {value}"
            t = resolve(el.get(sync), (*seen, key)) if el.get(sync) else None
            assert t is not None, f"{value}: unresolved"
        d = float(offset or 0)
        return t + d if sign != "-" else t - d

    for name, el in behaviours.values():
        if name == "gesture":
            times = {s: resolve(el.get(s)) for s in GESTURE_SYNC}
            values = [times[s] for s in GESTURE_SYNC]
            assert values == sorted(values), f"sync points out of order: {times}"
            assert values[0] >= 0
    return times


def _solve(timing=None):
    data = yaml.safe_load((PROBLEMS / "pr2_box_outline.yaml").read_text())
    if timing:
        data["timing"] = {**data.get("timing", {}), **timing}
    spec = spec_from_dict(data, source="pr2_box_outline.yaml", base_dir=PROBLEMS)
    return optgesture.solve(spec)


@pytest.fixture(scope="module")
def spoken_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("bml") / "trajectory.json"
    # the human profile's box takes 7 s, past the utterance's end: a budget that holds it
    timing = {"utterance": UTTERANCE, "keyword": "box", "stroke_budget": 15.0}
    optgesture.write_trajectory(_solve(timing), path)
    return path


@pytest.fixture(scope="module")
def silent_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("bml") / "trajectory.json"
    optgesture.write_trajectory(_solve(), path)
    return path


def test_speech_and_keyword(spoken_path, tmp_path):
    """The stroke is tied to the keyword's marker; the block validates; times are kept."""
    doc = read_trajectory(spoken_path)
    speech, points = doc["timing"]["speech"], doc["timing"]["sync_points"]
    path = export(doc, "bml", tmp_path / "g.bml", trajectory=spoken_path)
    root = ET.parse(path).getroot()
    (text,) = root.find(f"{{{NS}}}speech")
    assert "".join(text.itertext()) == UTTERANCE
    assert text.text == "Look, this is a " and text[0].get("id") == "kw"
    assert text[0].tail.startswith("box that")
    gesture = root.find(f"{{{NS}}}gesture")
    stroke_start = gesture.get("strokeStart")
    assert re.fullmatch(r"speech1:kw([+-]0\.0[0-2]\d*)?", stroke_start), stroke_start
    refs = [gesture.get(n) for n in GESTURE_SYNC]
    assert all(r.startswith("speech1:kw") and "e" not in r[len("speech1:kw") :] for r in refs)
    assert gesture.get("lexeme") not in ("BEAT", None)
    # The synthesis places the keyword where the spec's timing did: the trajectory's times.
    origin = min(0.0, speech["start"])
    onset = speech["words"][speech["keyword_index"]]["start"]
    times = validate(path, {"speech1:kw": onset - origin})
    bml_names = ("start", "ready", "strokeStart", "stroke", "strokeEnd", "relax", "end")
    for ours, bml in zip(points, bml_names, strict=True):
        assert times[bml] == pytest.approx(points[ours] - origin, abs=1e-8)
    # Another synthesis moves the whole gesture with the keyword, in order.
    later = validate(path, {"speech1:kw": onset - origin + 0.4})
    assert all(later[k] == pytest.approx(times[k] + 0.4) for k in times)
    back = read_bml(path)
    assert back["speech"]["keyword"] == "box"
    assert back["speech"]["start"] == pytest.approx(speech["start"])
    assert back["sync_points"] == pytest.approx(points)


def test_without_speech(silent_path, tmp_path):
    doc = read_trajectory(silent_path)
    path = export(doc, "bml", tmp_path / "g.bml")
    assert ET.parse(path).getroot().find(f"{{{NS}}}speech") is None
    times = validate(path, {})
    assert times["strokeStart"] == doc["timing"]["sync_points"]["stroke_start"]
    assert times["end"] == doc["times"][-1]


def test_validator_rejects_the_old_spelling(silent_path, tmp_path):
    """The check can fail: stroke_start / stroke_end are not BML 1.0 attributes."""
    path = write_bml(read_trajectory(silent_path), tmp_path / "g.bml")
    text = (
        path.read_text()
        .replace("strokeStart=", "stroke_start=")
        .replace("strokeEnd=", "stroke_end=")
    )
    path.write_text(text)
    with pytest.raises(AssertionError, match="not BML 1.0"):
        validate(path, {})


def test_validator_rejects_dangling_references(spoken_path, tmp_path):
    path = write_bml(read_trajectory(spoken_path), tmp_path / "g.bml")
    path.write_text(
        path.read_text().replace('strokeStart="speech1:kw"', 'strokeStart="speech2:kw"')
    )
    with pytest.raises(AssertionError, match="no behaviour 'speech2'"):
        validate(path, {"speech1:kw": 1.0})


def test_speech_from_words_only(spoken_path, tmp_path):
    """Word timings without the utterance: the words, joined by spaces."""
    doc = read_trajectory(spoken_path)
    doc["spec"]["timing"]["utterance"] = None
    path = export(doc, "bml", tmp_path / "g.bml")
    (text,) = ET.parse(path).getroot().find(f"{{{NS}}}speech")
    assert text.text == "Look this is a " and text[0].tail.startswith("box that I")


def test_offsets_read_back_exactly():
    """A keyword offset is the float itself, without exponent: the gesture's start resolves
    to exactly 0 s, not -2.5e-10 s (an offset rounded to 1 ns did that on a 'say' gesture)."""
    from optgesture.io.bml import _offset

    rng = np.random.default_rng(0)
    for dt in [1.2535067437528145, -1.2535067437528145, 1e-5, -3e-12, *rng.normal(0, 3, 200)]:
        ref = _offset(float(dt))
        assert "e" not in ref[len("speech1:kw") :], ref
        assert float(ref[len("speech1:kw") :]) == dt
    onset = 1.2535067437528145
    assert onset + float(_offset(-onset)[len("speech1:kw") :]) == 0.0
