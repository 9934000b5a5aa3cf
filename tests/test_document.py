"""The trajectory document of a result: its blocks from the result, written atomically."""

import dataclasses
import json

import numpy as np

from optgesture.io.integrity import hash_failure, recheck
from optgesture.io.trajectory import FORMAT, read_trajectory
from optgesture.pipeline.document import (
    audience_block,
    schedule_block,
    to_dict,
    to_dict_text,
    write_trajectory,
)
from optgesture.timing.phases import Schedule
from optgesture.timing.speech import Speech, Word


def test_the_document_is_the_results(box):
    doc = to_dict(box)
    assert doc["format"] == FORMAT and doc["verified"] is box.verified is True
    assert doc["joint_names"] == list(box.robot.joint_names)
    assert np.array_equal(np.asarray(doc["positions"]), box.timed.positions)
    assert doc["spec"]["name"] == box.loaded.spec.name
    assert [c["name"] for c in doc["verification"]["checks"]] == [
        c.name.value for c in box.report.checks
    ]
    text = json.loads(to_dict_text(box))  # the file: the names' plain strings
    assert [c["name"] for c in text["verification"]["checks"]] == [
        c.name.value for c in box.report.checks
    ]
    assert hash_failure(doc) is None and recheck(doc) == []  # the file's own checks pass


def test_each_hand_lists_its_targets_at_the_tuples_times(box):
    doc = to_dict(box)
    assert [ee["name"] for ee in doc["end_effectors"]] == list(box.robot.effector_names)
    for e, ee in enumerate(doc["end_effectors"]):
        assert [t["time"] for t in ee["targets"]] == box.target_times.tolist()
        assert np.allclose([t["position"] for t in ee["targets"]], box.goals.positions[:, e])
        assert ee["action"].endswith("/follow_joint_trajectory")


def test_a_changed_document_fails_its_hash(box):
    doc = to_dict(box)
    doc["positions"][3][0] += 1e-3
    assert hash_failure(doc) is not None


def test_no_schedule_or_audience_no_block(box):
    bare = dataclasses.replace(box, schedule=None, audience=None)
    assert schedule_block(bare) == {} and audience_block(bare) == {}


def test_the_speech_in_the_schedule_block(box):
    speech = Speech((Word("a", 0.0, 0.2), Word("ball", 0.3, 0.7)), keyword=1, estimated=False)
    plan = Schedule({"stroke_start": 1.05}, (1.05, 3.0), speech, speech_start=0.75, budget=2.5)
    block = schedule_block(dataclasses.replace(box, schedule=plan))
    assert block["stroke"] == [1.05, 3.0] and block["stroke_budget"] == 2.5
    assert block["speech"]["keyword"] == "ball" and block["speech"]["start"] == 0.75
    assert [w["start"] for w in block["speech"]["words"]] == [0.75, 1.05]  # trajectory time


def test_written_atomically_and_read_back(box, tmp_path):
    path = write_trajectory(box, tmp_path / "box.json")
    assert [p.name for p in tmp_path.iterdir()] == ["box.json"]  # no temporary file left
    back = read_trajectory(path)
    assert np.array_equal(back["positions"], box.timed.positions)
    assert (
        back["verification"]["content_hash"] == to_dict(box, path)["verification"]["content_hash"]
    )
