"""Preparation, stroke and retraction in one trajectory; their schedule against the speech."""

from pathlib import Path

import numpy as np
import pytest
import yaml

import optgesture
from optgesture.io.bml import write_bml
from optgesture.io.bml_read import read_bml
from optgesture.pipeline.document import to_dict
from optgesture.spec import spec_from_dict
from optgesture.timing.phases import SYNC_TOLERANCE, with_phases

from .utils import PROBLEMS

V = np.array([1.0, 2.0, 1.5])
A = np.array([3.0, 4.0, 2.0])


def test_phases_join_at_rest_and_pass_every_knot():
    rng = np.random.default_rng(0)
    X = np.vstack([np.zeros(3), rng.normal(size=(6, 3)), np.zeros(3)])
    timed, (t0, t1) = with_phases(X, 1, 6, V, A, None, 200.0)
    assert len(timed.knot_times) == len(X) and np.all(np.diff(timed.knot_times) > 0)
    assert np.allclose(timed.evaluate(timed.knot_times), X, atol=1e-6)
    for t in (t0, t1):  # the hands stop at ready and relax
        assert np.allclose(timed.evaluate(t, 1), 0, atol=1e-6)
    assert np.allclose(timed.positions[0], 0) and np.allclose(timed.positions[-1], 0)
    assert np.all(np.abs(timed.velocities) <= V * (1 + 1e-6))
    assert np.all(np.abs(timed.accelerations) <= A * (1 + 1e-6))
    dt = np.diff(timed.times)
    assert np.allclose(dt, dt[0]) and dt[0] <= 1 / 200.0 + 1e-12  # one uniform grid


def test_requested_stroke_duration():
    X = np.vstack([np.zeros(3), [[0.3, 0.2, 0.1], [0.5, -0.2, 0.3], [0.1, 0.1, 0.1]], np.zeros(3)])
    timed, (t0, t1) = with_phases(X, 1, 3, V, A, 4.0, 200.0)
    assert np.isclose(t1 - t0, 4.0, atol=1e-9) and timed.duration > 4.0


UTTERANCE = (
    "Look, this is a ball that I found in the garden yesterday, and it is round like the moon."
)


def _solve(timing: dict, degrade: bool = True):
    data = yaml.safe_load((PROBLEMS / "pr2_ball.yaml").read_text())
    data["timing"] = timing
    data["degradation"] = {"enabled": degrade}
    return optgesture.solve(spec_from_dict(data, source="pr2_ball.yaml", base_dir=PROBLEMS))


@pytest.fixture(scope="module")
def spoken():
    return _solve({"utterance": UTTERANCE, "keyword": "ball"})


def test_stroke_starts_on_the_keyword(spoken, tmp_path: Path):
    """Independently of the schedule: at the keyword's onset (trajectory time = word time +
    the utterance's start) the hands are at the first tuple's goals; the BML file written
    and read back carries the same stroke_start."""
    assert spoken.verified, spoken.report.summary()
    doc = to_dict(spoken)
    speech = doc["timing"]["speech"]
    onset = next(w["start"] for w in speech["words"] if w["word"] == "ball")
    A_on = np.column_stack(
        [np.interp([onset], spoken.timed.times, q) for q in spoken.timed.positions.T]
    )
    hands = spoken.robot.effector_positions(A_on)[0]
    first = spoken.goals.positions[0]
    tol = [t["tolerance_mm"] for t in spoken.report.targets if t["tuple"] == 0]
    assert np.all(1e3 * np.linalg.norm(hands - first, axis=1) <= np.array(tol) + 1.0)
    write_bml(doc, tmp_path / "g.bml")
    bml = read_bml(tmp_path / "g.bml")["sync_points"]
    assert abs(bml["stroke_start"] - onset) <= SYNC_TOLERANCE
    assert list(bml) == ["start", "ready", "stroke_start", "stroke", "stroke_end", "relax", "end"]
    assert np.all(np.diff(list(bml.values())) >= 0)
    # the preparation ends as the stroke starts; the retraction ends at the trajectory's end
    assert np.isclose(bml["ready"], bml["stroke_start"]) and np.isclose(
        bml["end"], doc["timing"]["duration"]
    )


def test_stroke_over_budget_is_not_a_success():
    short = _solve({"utterance": "This is a ball.", "keyword": "ball"}, degrade=False)
    assert not short.verified
    assert [c.name for c in short.report.failures] == ["stroke_budget"]
    assert "exceeds its budget" in next(c.detail for c in short.report.failures)


def test_requested_stroke_duration_in_the_pipeline():
    slow = _solve({"duration": 7.0})
    assert slow.verified, slow.report.summary()
    start, end = slow.schedule.stroke
    assert np.isclose(end - start, 7.0, atol=1e-6)
    assert slow.timed.duration > 7.0  # preparation and retraction around it


def test_reversals_split_the_stroke():
    """A path that turns back (a hammer's swing) stops at each turn: TOPP-RA cannot time a
    smooth path through a point where every joint reverses at once."""
    from optgesture.timing.phases import _with_phases, reversals

    up, down = np.array([0.2, 0.5, 0.0]), np.array([0.2, 0.1, 0.0])
    X = np.vstack([np.zeros(3), up, down, up, down, np.zeros(3)])
    assert reversals(X, 1, 4) == [2, 3]
    timed, (t0, t1) = _with_phases(X, 1, 4, [2, 3], V, A, None, 200.0)
    for k in (2, 3):  # the turns
        assert np.allclose(timed.evaluate(timed.knot_times[k], 1), 0, atol=1e-6)
    assert np.allclose(timed.evaluate(timed.knot_times), X, atol=1e-6)


def test_a_still_joint_does_not_break_the_retiming():
    """Joints that move by solver noise only (1e-5 rad against 0.3 rad) are eased along."""
    from optgesture.timing.retime import retime

    q = np.array([[0.0, 0.0, 1.0], [1e-5, 0.3, 1.0]])
    timed = retime(q, V, A, rate=200.0)
    assert np.allclose(timed.positions[[0, -1]], q, atol=1e-12)
    assert np.all(np.abs(timed.velocities) <= V * (1 + 1e-6))


def test_the_stroke_stops_at_its_stops():
    """The stroke's stops (a traced box's corners) are passed at rest, with or without the
    preparation and retraction; a requested duration is shared among the pieces."""
    from optgesture.timing.phases import stopping

    rng = np.random.default_rng(3)
    X = np.vstack([np.zeros(3), rng.normal(size=(6, 3)), np.zeros(3)])
    timed, _ = with_phases(X, 1, 6, V, A, None, 200.0, stops=(3, 4))
    through, _ = with_phases(X, 1, 6, V, A, None, 200.0)
    assert np.abs(through.evaluate(through.knot_times[3], 1)).max() > 0.1  # it did not stop
    for k in (3, 4):
        assert np.allclose(timed.evaluate(timed.knot_times[k], 1), 0, atol=1e-6)
    assert np.allclose(timed.evaluate(timed.knot_times), X, atol=1e-6)
    stroke = X[1:7]
    alone = stopping(stroke, (2,), V, A, 20.0, 200.0)
    assert len(alone.knot_times) == len(stroke) and alone.knot_times[0] == 0.0
    assert np.isclose(alone.duration, 20.0) and alone.duration_feasible
    assert np.allclose(alone.evaluate(alone.knot_times), stroke, atol=1e-6)
    assert np.allclose(alone.evaluate(alone.knot_times[2], 1), 0, atol=1e-6)
    assert np.all(np.abs(alone.velocities) <= V * (1 + 1e-6))
