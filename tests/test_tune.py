"""Tuning: the score, the search space, a resumable study on real solves, bad input."""

import pytest
import yaml

from optgesture.errors import OptGestureError
from optgesture.pipeline import solve
from optgesture.spec import load_spec, spec_from_dict
from optgesture.spec.load import read_yaml
from optgesture.timing.smoothness import trajectory_jerk
from optgesture.tune import TERMS, parse_priorities, score, search_space, terms_of, tune
from optgesture.tune.objective import FLOORS
from tests.utils import PROBLEMS, write_yaml


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The reference ball with 12 points (fast), written to a file."""
    data = read_yaml(PROBLEMS / "pr2_ball.yaml")
    data["sampling"]["n"] = 12
    data["name"] = "small_ball"
    folder = tmp_path_factory.mktemp("tune")
    path = folder / "small_ball.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_score_is_one_on_the_reference_and_follows_priorities():
    ref = {"tracking": 2.0, "legibility": 0.04, "smoothness": 1e5, "duration": 0.0}
    ref |= {"boundary": 0.5, "identification": 0.4, "sparc": 1.7, "power_law": 0.03}
    prios = dict.fromkeys(TERMS, 1.0) | dict.fromkeys(
        ("boundary", "identification", "sparc", "power_law"), 0.0
    )
    assert score(ref, ref, prios) == pytest.approx(1.0)
    better = dict(ref, tracking=1.0)
    expected = (1.0 + FLOORS["tracking"]) / (2.0 + FLOORS["tracking"])
    assert score(better, ref, prios) == pytest.approx((expected + 3) / 4)
    only_tracking = dict.fromkeys(TERMS, 0.0) | {"tracking": 1.0}
    assert score(better, ref, only_tracking) == pytest.approx(expected)
    legible = dict(ref, boundary=0.2)  # F 0.5 -> 0.8
    only_boundary = dict.fromkeys(TERMS, 0.0) | {"boundary": 1.0}
    assert score(legible, ref, only_boundary) == pytest.approx(0.21 / 0.51)
    assert score(legible, ref, prios) == pytest.approx(1.0)  # not asked for
    smoother = dict(ref, sparc=1.5, power_law=0.0)  # SPARC -1.7 -> -1.5, exponent -1/3
    only_motion = dict.fromkeys(TERMS, 0.0) | {"sparc": 1.0, "power_law": 1.0}
    assert score(smoother, ref, only_motion) == pytest.approx((1.51 / 1.71 + 0.01 / 0.04) / 2)
    assert score(smoother, ref, prios) == pytest.approx(1.0)


def test_parse_priorities():
    assert parse_priorities(["tracking=2", "duration=0"]) == {
        "tracking": 2.0,
        "legibility": 1.0,
        "smoothness": 1.0,
        "duration": 0.0,
        "boundary": 0.0,
        "identification": 0.0,
        "sparc": 0.0,
        "power_law": 0.0,
    }
    assert parse_priorities(["boundary=1"])["boundary"] == 1.0
    assert parse_priorities(["sparc=1"])["sparc"] == 1.0
    for bad, msg in [
        (["speed=1"], "unknown term 'speed'; terms are: tracking"),
        (["tracking"], "TERM=VALUE"),
        (["tracking=x"], "not a number"),
        (["tracking=-1"], ">= 0"),
        ([f"{t}=0" for t in TERMS], "at least one"),
    ]:
        with pytest.raises(OptGestureError, match=msg):
            parse_priorities(bad)


def test_search_space_defaults_and_overrides(small):
    loaded = load_spec(small)
    space = {p.name: p for p in search_space(loaded)}
    w = loaded.spec.optimization.weights
    assert space["orientation"].low == pytest.approx(w.orientation / 10)
    assert space["orientation"].high == pytest.approx(w.orientation * 10)
    assert space["orientation"].log and not space["legibility"].log
    assert (space["legibility"].low, space["legibility"].high) == (0.0, 0.9)
    assert "position" not in space  # the cost's scale
    space = {p.name: p for p in search_space(loaded, ["rest=off", "velocity=0.5:2"])}
    assert "rest" not in space and (space["velocity"].low, space["velocity"].high) == (0.5, 2)
    for bad, msg in [
        ("speed=1:2", "NAME one of: orientation"),
        ("velocity=2:1", "LOW < HIGH"),
        ("velocity=0:1", "LOW > 0"),
        ("velocity=a:b", "two numbers"),
        ("legibility=0:1.5", r"\[0, 1\)"),
    ]:
        with pytest.raises(OptGestureError, match=msg):
            search_space(loaded, [bad])
    every = [f"{n}=off" for n in ("orientation", "velocity", "acceleration", "rest", "legibility")]
    with pytest.raises(OptGestureError, match="nothing to tune"):
        search_space(loaded, every)


def test_terms_of_a_solved_result(small):
    result = solve(load_spec(small))
    terms = terms_of(result)
    m = result.report.metrics
    assert terms["tracking"] == pytest.approx(m["position_error_mean_mm"])
    assert terms["legibility"] == pytest.approx(m["fidelity"])
    jerk = trajectory_jerk(result.timed)
    assert terms["smoothness"] == pytest.approx(jerk) and jerk > 0
    assert terms["duration"] == 0.0
    assert terms["boundary"] == pytest.approx(1 - m["boundary_f"]) and 0 <= terms["boundary"] < 1
    margin = m["identification_margin"]
    assert terms["identification"] == pytest.approx((1 - margin) / 2) and -1 <= margin <= 1
    assert terms["sparc"] == pytest.approx(-m["stroke_sparc"]) and terms["sparc"] > 1.4
    assert terms["power_law"] == pytest.approx(abs(m["power_law_exponent"] + 1 / 3))


def _record(calls: list):
    return lambda done, best: calls.append((done, best))


def test_study_resumes_and_writes_weights_that_reproduce_its_best(small, tmp_path):
    storage = f"sqlite:///{tmp_path / 'tune.db'}"
    first = tune(small, 3, storage, seed=1, overrides=["legibility=off"])
    assert first.trials == 3
    # trial 0 is the spec's own weights: the reference, scoring 1
    trial0 = first.study.trials[0]
    w = load_spec(small).spec.optimization.weights
    assert trial0.params["orientation"] == pytest.approx(w.orientation)
    assert trial0.value == pytest.approx(1.0)
    assert first.reference == pytest.approx(trial0.user_attrs["terms"])
    before = [t.params for t in first.study.trials]
    started = []
    again = tune(small, 5, storage, seed=1, overrides=["legibility=off"], on_start=_record(started))
    assert again.trials == 5  # two more, not five
    assert started == [(3, pytest.approx(first.best_value))]  # what the study held
    assert [t.params for t in again.study.trials[:3]] == before
    assert again.best_value <= first.best_value
    # the snippet, pasted into the spec, gives the best trial's terms
    snippet = yaml.safe_load(again.snippet)
    data = read_yaml(small)
    data["optimization"]["weights"].update(snippet["optimization"]["weights"])
    redo = solve(spec_from_dict(data, str(small), small.parent))
    terms = terms_of(redo)
    for t in ("tracking", "legibility", "duration"):
        assert terms[t] == pytest.approx(again.best_terms[t], rel=1e-3, abs=1e-6)
    assert terms["smoothness"] == pytest.approx(again.best_terms["smoothness"], rel=1e-2)


def test_unverified_trials_are_pruned(small, tmp_path):
    # 5 mm tolerance -> 0.001 mm: no trial verifies
    data = read_yaml(small)
    data["verify"]["position_mm"] = 0.001
    data["degradation"] = {"enabled": False}
    strict = write_yaml(tmp_path, yaml.safe_dump(data), "strict.yaml")
    with pytest.raises(OptGestureError, match="no trial of study 'small_ball' verified"):
        tune(strict, 2, None, overrides=["legibility=off"])


def test_unopenable_storage(small, tmp_path):
    started = []
    with pytest.raises(OptGestureError, match="cannot open the Optuna storage"):
        tune(small, 1, f"sqlite:///{tmp_path / 'no' / 'such' / 'x.db'}", on_start=_record(started))
    assert started == []  # bad input: no trial was about to start
