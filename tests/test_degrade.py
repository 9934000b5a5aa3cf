"""Graceful degradation: each path of the policy, recorded, and never a clipped joint."""

import numpy as np
import pytest
import yaml

import optgesture
from optgesture.errors import UnreachableTargetsError
from optgesture.io.trajectory import to_dict
from optgesture.spec import spec_from_dict

from .utils import DATA, PROBLEMS


def _solve(data: dict, base=PROBLEMS):
    return optgesture.solve(spec_from_dict(data, source="spec.yaml", base_dir=base))


def _ball(**sections):
    data = yaml.safe_load((PROBLEMS / "pr2_ball.yaml").read_text())
    data.update(sections)
    return data


def _within_limits(result):
    q = result.timed.positions
    r = result.robot
    return bool(np.all(q >= r.lower - 1e-9) and np.all(q <= r.upper + 1e-9))


def test_over_budget_traces_fewer_points():
    """'This is a ball, round and smooth.' leaves 2.1 s from 'ball' to the end: 32 points take
    5.5 s, 16 take 3.2 s, 8 fit."""
    r = _solve(_ball(timing={"utterance": "This is a ball, round and smooth.", "keyword": "ball"}))
    assert r.verified, r.report.summary()
    assert [(s["step"], s["failure"], s["from"], s["to"]) for s in r.degradation] == [
        ("fewer_points", "budget", 32, 16),
        ("fewer_points", "budget", 16, 8),
    ]
    assert "exceeds its budget" in r.degradation[0]["why"]
    start, end = r.schedule.stroke
    assert end - start <= r.schedule.budget + 1e-6
    assert r.loaded.spec.sampling.n == 8 and _within_limits(r)
    assert to_dict(r)["degradation"] == r.degradation  # the output says what was done
    # the Ipopt work of the two replaced attempts is counted: solve them on their own
    spent = 0
    for n in (32, 16):
        alone = _ball(
            timing={"utterance": "This is a ball, round and smooth.", "keyword": "ball"},
            sampling={"mode": "surface", "n": n, "seed": 0},
            degradation={"enabled": False},
        )
        st = _solve(alone).path.stats
        spent += st.get("total_iterations", st["iterations"])
    assert r.path.stats["discarded_iterations"] == spent


def test_out_of_reach_traces_it_smaller():
    data = _ball(object={"primitive": "sphere", "size": 0.5, "centre": [0.75, 0.0, 0.8]})
    r = _solve(data)
    assert r.verified, r.report.summary()
    assert {s["step"] for s in r.degradation} == {"smaller"}
    assert {s["failure"] for s in r.degradation} == {"workspace"}
    assert r.loaded.spec.object.size < 0.5 and _within_limits(r)
    sizes = [s["from"] for s in r.degradation] + [r.degradation[-1]["to"]]
    assert np.allclose(np.array(sizes[1:]) / sizes[:-1], 0.8)


def test_a_mesh_is_simplified_to_its_hull_then_its_box():
    data = {
        "object": {"mesh": str(DATA / "objects" / "shape_sorter.obj"), "size": 0.3},
        "sampling": {"n": 16},
        "timing": {"utterance": "A toy.", "keyword": "toy"},
        "degradation": {"steps": ["simplify"]},
    }
    r = _solve(data)
    steps = [(s["step"], s["from"], s["to"]) for s in r.degradation]
    assert steps == [("simplify", "none", "hull"), ("simplify", "hull", "box")]
    assert not r.verified  # a box still takes longer than "toy": nothing is left to give up
    assert r.loaded.spec.object.simplify == "box"


def test_disabled_degradation_fails_as_given():
    with pytest.raises(UnreachableTargetsError):
        _solve(
            _ball(
                object={"primitive": "sphere", "size": 0.5, "centre": [0.75, 0.0, 0.8]},
                degradation={"enabled": False},
            )
        )


def test_still_out_of_reach_after_degrading_says_what_was_tried():
    """A ball far out of reach: shrunk to min_scale, still out; the error says so."""
    data = _ball(
        object={"primitive": "sphere", "size": 0.4, "centre": [1.3, 0.0, 0.8]},
        degradation={"min_scale": 0.6},
    )
    with pytest.raises(UnreachableTargetsError) as info:
        _solve(data)
    exc = info.value
    assert (exc.source, exc.key) == ("spec.yaml", "object.centre")
    assert exc.targets and "out of the arms' reach" in exc.reason
    # 0.4 -> 0.32 -> 0.256 (0.2048 would be below 0.6 x 0.4)
    assert str(exc).endswith("after 2 degradation steps (object.size 0.4 -> 0.256)")
    assert "\n" not in str(exc)
    with pytest.raises(UnreachableTargetsError) as plain:
        _solve({**data, "degradation": {"enabled": False}})
    assert "degradation" not in str(plain.value)  # nothing tried, nothing said
