"""Strokes that fit the speech: faster, then smaller, then degradation; each step recorded."""

import copy
import re

import pytest

import optgesture
from optgesture.cli.summary import print_result
from optgesture.front.say import choose, gesture_spec
from optgesture.io.trajectory import read_trajectory
from optgesture.pipeline.document import to_dict, write_trajectory
from optgesture.robot.model import load_robot
from optgesture.spec import spec_from_dict
from optgesture.timing.fit import EFFECTIVE, MARGIN, measured, next_fit, summary
from optgesture.timing.fit_step import FitStep, steps_from
from optgesture.timing.phases import Schedule
from tests.test_cli import assert_bad_input, invoke, plain_consoles  # noqa: F401 (a fixture)
from tests.utils import DATA, check_spec, is_one_line, write_yaml

BALL = "This is a ball, round and smooth."


@pytest.fixture(scope="module")
def say_ball(tmp_path_factory) -> dict:
    """The spec ``say`` writes for the ball sentence (the PR2 traces a rugby ball)."""
    robot = load_robot("pr2")
    return gesture_spec(choose(BALL, robot), robot, None, tmp_path_factory.mktemp("say"))


def _solve(data: dict, tmp_path, **timing):
    data = copy.deepcopy(data)
    for key, value in timing.items():
        data["timing"][key] = value
    return optgesture.solve(spec_from_dict(data, source="say", base_dir=tmp_path))


def _stroke(result) -> float:
    start, end = result.schedule.stroke
    return end - start


@pytest.fixture(scope="module")
def unfitted(say_ball, tmp_path_factory):
    """Fitting off, one degradation step allowed: today's degradation, and the stroke as given."""
    data = copy.deepcopy(say_ball)
    data["degradation"] = {"steps": ["fewer_points"], "min_points": 12}
    # 2.5 s: the ball, timed at comfort 0.5, takes 3.42 s (its own 3.5 s budget fits)
    r = _solve(data, tmp_path_factory.mktemp("off"), fit={"enabled": False}, stroke_budget=2.5)
    seen = re.match(r"stroke_budget: stroke ([0-9.]+) s exceeds", r.degradation[0]["why"])
    assert seen, r.degradation
    return r, float(seen.group(1))


def test_disabled_fitting_degrades_at_once(unfitted):
    r, first = unfitted
    assert r.fit == ()
    assert [(s["step"], s["failure"], s["from"], s["to"]) for s in r.degradation] == [
        ("fewer_points", "budget", 24, 12)
    ]
    assert first > r.schedule.budget  # the stroke as given was over its budget
    assert r.loaded.spec.timing.comfort.acceleration is None  # the comfort left as it was
    assert to_dict(r)["fit"]["steps"] == []


def test_a_stroke_a_little_over_its_budget_is_timed_faster(say_ball, unfitted, tmp_path, capsys):
    """85% of the stroke's time: comfort 0.5 x (1 / (0.85 x 0.95))^2 = 0.77 (acceleration-bound)."""
    _, first = unfitted
    budget = round(0.85 * first, 3)
    r = _solve(say_ball, tmp_path, stroke_budget=budget)
    assert r.verified, r.report.summary()
    assert r.degradation == []  # no points dropped
    assert r.loaded.spec.sampling.n == 24 and r.loaded.spec.object.size == 0.28
    (step,) = r.fit
    assert step.stroke_before == pytest.approx(first, abs=1e-3)  # the message's 3 decimals
    raised = round(0.5 * (step.stroke_before / (MARGIN * budget)) ** 2, 4)  # D ~ comfort^(-1/2)
    assert (step.lever, step.key, step.before, step.after) == (
        "faster",
        "timing.comfort",
        (0.5, 0.5),
        (raised, raised),
    )
    assert step.bound == "acceleration" and "capped" not in step.why and raised < 0.8
    assert step.predicted == pytest.approx(step.stroke_before * (0.5 / raised) ** 0.5)
    assert step.kept
    assert step.stroke_before == pytest.approx(first, abs=1e-3) and step.budget == budget
    assert step.stroke_after == pytest.approx(_stroke(r)) and _stroke(r) <= budget
    # timed within the raised comfort: its peak acceleration is at 80% of the hardware's
    m = r.report.metrics
    assert m["comfort_acceleration"] == raised
    assert 0.5 < m["peak_acceleration_ratio"] <= raised + 1e-6
    assert summary(r.fit, r.schedule).startswith(f"fitted: {first:.2f} -> {_stroke(r):.2f} s")
    # the trajectory file says so, and reads back to the same steps
    path = write_trajectory(r, tmp_path / "t.json")
    doc = read_trajectory(path)
    assert steps_from(doc, str(path)) == r.fit
    assert doc["fit"]["summary"] == summary(r.fit, r.schedule)
    print_result(r)  # the CLI's summary: a row per step and the one-line fit
    rows = capsys.readouterr().out
    assert re.search(r"fitted\s+│ faster: stroke", rows) and re.search(r"fit\s+│ fitted: ", rows)


def test_a_budget_only_degradation_meets_fits_first_then_degrades(say_ball, unfitted, tmp_path):
    _, first = unfitted
    data = copy.deepcopy(say_ball)
    data["degradation"] = {"steps": ["fewer_points"], "min_points": 12}
    r = _solve(data, tmp_path, stroke_budget=round(0.4 * first, 3))
    assert [s.lever for s in r.fit] == ["faster", "smaller"]  # each once: capped, floored
    assert [s["step"] for s in r.degradation] == ["fewer_points"]
    assert r.fit[0].kept and r.fit[0].stroke_after < first
    for s in r.fit:  # kept when it gained at least a quarter of what its bound predicted
        gain = s.stroke_before - s.stroke_after
        assert s.kept == (gain >= EFFECTIVE * (s.stroke_before - s.predicted))
    kept = [s for s in r.fit if s.kept]
    # the degradation step starts from the last kept attempt: its stroke, comfort and size
    assert f"stroke {kept[-1].stroke_after:.3f} s exceeds" in r.degradation[0]["why"]
    size = next((s.after for s in reversed(kept) if s.lever == "smaller"), 0.28)
    assert r.loaded.spec.object.size == size
    assert r.loaded.spec.timing.comfort.acceleration == 0.8 and r.loaded.spec.sampling.n == 12
    assert not r.verified  # nothing is left to give up
    assert summary(r.fit, r.schedule).startswith("fell short: ")
    doc = to_dict(r)
    assert [s["lever"] for s in doc["fit"]["steps"]] == ["faster", "smaller"]
    assert doc["degradation"] == r.degradation


def test_a_step_that_gains_little_is_undone():
    step = FitStep("smaller", "object.size", 0.28, 0.196, "acceleration", 4.38, 3.66, None, 3.5, "")
    assert not measured(step, _plan(4.33, 3.5)).kept  # 0.05 of 0.72 s predicted
    assert measured(step, _plan(4.1, 3.5)).kept  # 0.28 s: over a quarter
    undone = measured(step, _plan(4.33, 3.5))
    faster = FitStep(
        "faster",
        "timing.comfort",
        (0.5, 0.5),
        (0.8, 0.8),
        "acceleration",
        5.54,
        4.38,
        4.38,
        3.5,
        "",
    )
    line = summary((faster, undone), _plan(2.66, 3.5))
    assert "timing.comfort 0.5 -> 0.8; object.size undone (4.33 s, 3.66 s predicted)" in line
    assert line.startswith("fell short: 5.54 -> 4.38 s of 3.50 s in 2 steps")


def _plan(stroke: float, budget: float | None) -> Schedule:
    return Schedule({}, (1.0, 1.0 + stroke), budget=budget)


def _loaded(say_ball, size: float | None = None, **timing):
    data = copy.deepcopy(say_ball)
    data["timing"].update(timing)
    if size is not None:
        data["object"]["size"] = size
    return spec_from_dict(data, source="say")


ACCEL = {"stroke_velocity_ratio": 0.3, "stroke_acceleration_ratio": 0.5}  # at comfort 0.5
VELOCITY = {"stroke_velocity_ratio": 0.5, "stroke_acceleration_ratio": 0.3}
PR2 = load_robot("pr2").config


def _next(loaded, plan, metrics, taken=0, original=None, skip=frozenset()):
    return next_fit(loaded, original or loaded, plan, metrics, PR2.comfort, 0.3, taken, skip)


def test_the_rule_predicts_by_the_bound(say_ball):
    loaded = _loaded(say_ball, fit={"max_comfort": 1.0})
    target = MARGIN * 4.0
    _, accel = _next(loaded, _plan(4.4, 4.0), ACCEL)
    assert accel.after[1] == pytest.approx(round(0.5 * (4.4 / target) ** 2, 4))
    _, vel = _next(loaded, _plan(4.4, 4.0), VELOCITY)
    assert vel.bound == "velocity" and vel.after[0] == pytest.approx(round(0.5 * 4.4 / target, 4))
    assert "velocity-bound: x(4.40/3.80)" in vel.why and "^2" not in vel.why
    assert _next(loaded, _plan(4.4, 4.0), ACCEL) == _next(loaded, _plan(4.4, 4.0), ACCEL)


def test_at_its_ceiling_the_stroke_is_made_smaller_to_its_floor(say_ball):
    original = _loaded(say_ball)
    at_ceiling = _loaded(say_ball, comfort={"velocity": 0.8, "acceleration": 0.8})
    spec, step = _next(at_ceiling, _plan(6.0, 3.5), ACCEL, original=original)
    assert (step.lever, step.key, step.before) == ("smaller", "object.size", 0.28)
    assert step.after == 0.196
    assert "floored at 0.7 of 0.28 m" in step.why and spec.spec.object.size == 0.196
    floored = _loaded(say_ball, 0.196, comfort={"velocity": 0.8, "acceleration": 0.8})
    assert _next(floored, _plan(6.0, 3.5), ACCEL, original=original) is None  # degradation next
    # a small overrun: the size shrinks by the prediction, not to its floor
    _, step = _next(at_ceiling, _plan(3.6, 3.5), ACCEL, original=original)
    assert step.after == pytest.approx(round(0.28 * (MARGIN * 3.5 / 3.6) ** 2, 4))


def test_no_lever_without_an_overrun_or_past_the_attempts(say_ball):
    loaded = _loaded(say_ball)
    assert _next(loaded, _plan(3.0, 3.5), ACCEL) is None
    assert _next(loaded, _plan(6.0, None), ACCEL) is None
    assert _next(loaded, _plan(6.0, 3.5), ACCEL, taken=4) is None
    spec, step = _next(loaded, _plan(6.0, 3.5), ACCEL)
    assert step.lever == "faster"
    assert _next(loaded, _plan(6.0, 3.5), ACCEL, skip=frozenset({"faster"}))[1].lever == "smaller"
    assert _next(_loaded(say_ball, fit={"enabled": False}), _plan(6.0, 3.5), ACCEL) is None
    assert _next(_loaded(say_ball, duration=6.0), _plan(6.0, 3.5), ACCEL) is None


def test_a_fits_at_once_summary_and_old_files():
    assert summary((), _plan(1.8, 3.5)) == "fits: 1.80 s of 3.50 s"
    assert summary((), _plan(1.8, None)) is None
    assert steps_from({}, "old.json") == ()  # files written before fitting
    old = read_trajectory(next((DATA / "trajectories").glob("*.json")))
    assert steps_from(old, "old.json") == ()
    step = FitStep("smaller", "object.size", 0.28, 0.2, "velocity", 4.0, 2.9, 3.4, 3.5, "why")
    assert steps_from({"fit": {"steps": [step.to_dict()]}}, "f.json") == (step,)
    with pytest.raises(optgesture.errors.TrajectoryFormatError, match="f.json: fit.steps"):
        steps_from({"fit": {"steps": [{"lever": "faster"}]}}, "f.json")


@pytest.mark.parametrize(
    ("key", "value"),
    [("max_comfort", 1.5), ("min_size", 0), ("attempts", 0), ("enabled", "sometimes")],
)
def test_bad_fit_keys_name_the_key(tmp_path, key, value):
    path = write_yaml(
        tmp_path,
        f"object: {{primitive: sphere}}\ntiming: {{keyword: ball, utterance: A ball., "
        f"fit: {{{key}: {value}}}}}\n",
    )
    with pytest.raises(optgesture.errors.SpecError) as info:
        check_spec(path)
    assert info.value.key == f"timing.fit.{key}" and is_one_line(str(info.value))
    out = tmp_path / "out"
    assert_bad_input(invoke("solve", path, "-o", out), f"timing.fit.{key}")
    assert not out.exists()
