"""Graceful degradation: each path of the policy, recorded, and never a clipped joint."""

import re

import numpy as np
import pytest
import yaml

import optgesture
from optgesture.errors import SolveError, UnreachableTargetsError
from optgesture.pipeline.degrade import Body, classify, next_step, with_steps
from optgesture.pipeline.document import to_dict
from optgesture.robot.config import ROBOTS_DIR
from optgesture.spec import spec_from_dict
from optgesture.verify import CheckName

from .utils import DATA, PROBLEMS, baseline_problem, needs_icub


def _solve(data: dict, base=PROBLEMS):
    return optgesture.solve(spec_from_dict(data, source="spec.yaml", base_dir=base))


def _ball(**sections):
    data = baseline_problem("pr2_ball")  # the degradation of the seed's points
    data.update(sections)
    return data


def _within_limits(result):
    q = result.timed.positions
    r = result.robot
    return bool(np.all(q >= r.lower - 1e-9) and np.all(q <= r.upper + 1e-9))


def test_over_budget_traces_fewer_points():
    """'This is a ball, round and smooth.' leaves 2.1 s from 'ball' to the end: 32 points take
    5.5 s, 16 take 3.2 s, 8 fit."""
    # the budget steps on TOPP-RA's timings (the human profile's 8-point stroke takes 3.5 s),
    # degradation alone (no fitting first: optgesture.timing.fit)
    timing = {
        "utterance": "This is a ball, round and smooth.",
        "keyword": "ball",
        "fit": {"enabled": False},
    }
    r = _solve(_ball(timing=timing | {"profile": "optimal"}))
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
            timing=timing,
            sampling={"mode": "surface", "n": n, "seed": 0},
            degradation={"enabled": False},
        )
        st = _solve(alone).path.stats
        spent += st.total_iterations
    assert r.path.stats.discarded_iterations == spent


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


def _cylinder(**sections):
    data = yaml.safe_load((PROBLEMS / "baxter_cylinder.yaml").read_text())
    data.update(sections)
    return spec_from_dict(data, source="spec.yaml", base_dir=PROBLEMS)


BAXTER_BODY = Body(shoulders=(0.064, 0.0, 0.13), up=(0.0, 0.0, 1.0), gesture_centre=(0.85, 0, 0.3))


def test_over_the_effort_limits_the_object_comes_closer_first():
    """Horizontally, 0.8 of the way from the shoulders each time, to min_scale of the first."""
    loaded = _cylinder()
    centres = [loaded.spec.object.centre]
    for _ in range(10):
        step = next_step(loaded, _cylinder(), "effort", "effort: ...", 2, 0.3, BAXTER_BODY)
        if step[1]["step"] != "closer":
            break
        assert step[1]["key"] == "object.centre" and step[1]["from"] == centres[-1]
        loaded = step[0]
        centres.append(loaded.spec.object.centre)
    assert step[1]["step"] == "fewer_points"  # then the others, in their order
    x = np.array([c[0] for c in centres]) - 0.064
    assert np.allclose(x[1:] / x[:-1], 0.8, atol=1e-4)  # rounded to 0.1 mm
    assert len(x) == 4 and x[-1] >= 0.5 * x[0] > 0.8 * x[-1]  # 0.786 -> 0.402 m
    assert {c[1:] for c in centres} == {(0.0, 0.3)}  # the height and the side are kept
    # other failures do not move the object; a policy without 'closer' never does
    assert next_step(_cylinder(), _cylinder(), "limits", "", 2, 0.3, BAXTER_BODY)[1]["step"] == (
        "fewer_points"
    )
    plain = _cylinder(degradation={"steps": ["smaller"]})
    assert next_step(plain, plain, "effort", "", 2, 0.3, BAXTER_BODY)[1]["step"] == "smaller"
    assert classify(["effort", "collisions"]) == "effort" and classify(["effort"]) == "effort"


def test_baxter_with_gravity_on_its_s1_motors_gestures_closer(tmp_path):
    """Without s1's springs, holding the can 0.85 m out takes 59.5 Nm of s1's 50 (119%); shrinking
    the can does not help (112% at half its size), bringing it closer does."""
    cfg = yaml.safe_load((ROBOTS_DIR / "baxter.yaml").read_text())
    cfg["dynamics"]["counterbalanced_joints"] = []
    (tmp_path / "baxter.yaml").write_text(yaml.safe_dump(cfg))
    data = baseline_problem("baxter_cylinder")
    data["robot"] = str(tmp_path / "baxter.yaml")
    r = _solve(data)
    assert r.verified, r.report.summary()
    first = r.degradation[0]
    assert (first["step"], first["failure"]) == ("closer", "effort")
    peak = re.match(r"effort: peak (\d+\.\d+) Nm on left_s1", first["why"])
    assert peak and float(peak.group(1)) > 50.0  # over s1's 50 Nm (59.5-60.2 measured)
    effort = next(c for c in r.report.checks if c.name == "effort")
    assert effort.passed and re.search(r"on (left|right)_s1", effort.detail)  # s1 still peaks
    assert r.loaded.spec.object.centre[0] < 0.7 and _within_limits(r)


@needs_icub
def test_a_degraded_spec_its_technique_cannot_draw_ends_degrading():
    """iCub's 0.10 m ball traced, within 0.5 mm: 16 targets miss (by 1 mm, after the re-solve
    with the hands' hulls closer), 8 too, and the next step (a smaller ball) is narrower than
    the hands' separation allows: the solve ends unverified with the attempt before it, not
    with a spec error on a spec that validates."""
    raw = yaml.safe_load((PROBLEMS / "icub_ball.yaml").read_text())
    raw["depiction"] = {"technique": "trace"}
    raw["verify"]["position_mm"] = 0.5  # traced as given, it verifies
    res = optgesture.solve(raw)
    assert not res.verified
    assert [c.name for c in res.report.failures] == ["position_tracking"]
    assert [s["step"] for s in res.degradation] == ["fewer_points"]
    assert res.loaded.spec.sampling.n == res.degradation[-1]["to"] == 8


# --- the policy, step by step (no solve) ----------------------------------------------------


def _spec(**sections):
    data = {"robot": "pr2", "object": {"primitive": "sphere", "size": 0.3}, "sampling": {"n": 32}}
    data.update(sections)
    return spec_from_dict(data, source="spec.yaml")


def _steps(kind, loaded, n=2, limit=10):
    """The steps ``next_step`` takes for one failure kind until none is left."""
    original, taken = loaded, []
    for _ in range(limit):
        nxt = next_step(loaded, original, kind, f"{kind}: ...", n, 0.3)
        if nxt is None:
            return taken
        loaded, record = nxt
        taken.append((record["step"], record["key"], record["from"], record["to"]))
    raise AssertionError(f"more than {limit} steps: {taken}")


def test_out_of_reach_only_shrinks_down_to_min_scale():
    taken = _steps("workspace", _spec())
    assert [t[:2] for t in taken] == [("smaller", "object.size")] * 3  # 0.3 x 0.8^3 >= 0.15
    assert [t[3] for t in taken] == pytest.approx([0.24, 0.192, 0.1536])


def test_over_budget_or_limits_fewer_points_then_smaller():
    for kind in ("budget", "limits", "effort"):  # effort without a body: no 'closer'
        taken = _steps(kind, _spec())
        assert [(t[0], t[2], t[3]) for t in taken[:2]] == [
            ("fewer_points", 32, 16),
            ("fewer_points", 16, 8),  # min_points: 8
        ]
        assert {t[0] for t in taken[2:]} == {"smaller"}  # a primitive is simple already


def test_fewer_points_halves_to_a_multiple_of_the_hands_not_below_min_points():
    for n, want in ((20, [10, 8]), (36, [18, 8]), (64, [32, 16, 8])):
        taken = _steps("budget", _spec(sampling={"n": n}))
        assert [t[3] for t in taken if t[0] == "fewer_points"] == want  # 18 // 2 = 9: 8
    taken = _steps("budget", _spec(sampling={"n": 32}, degradation={"min_points": 12}))
    assert [t[3] for t in taken if t[0] == "fewer_points"] == [16, 12]
    # three hands: min_points 8 is not a multiple of 3; the floor is 9 (it was 30 -> 15 -> 8)
    taken = _steps("budget", _spec(sampling={"n": 30}), n=3)
    assert [t[3] for t in taken if t[0] == "fewer_points"] == [15, 9]


def test_a_mesh_is_simplified_before_it_is_shrunk():
    mesh = {"mesh": str(DATA / "objects" / "shape_sorter.obj"), "size": 0.3}
    taken = _steps("limits", _spec(object=mesh, sampling={"n": 8}))
    assert [t[:4] for t in taken[:2]] == [
        ("simplify", "object.simplify", "none", "hull"),
        ("simplify", "object.simplify", "hull", "box"),
    ]
    assert taken[2][0] == "smaller"


def test_disabled_takes_no_step():
    assert next_step(_spec(degradation={"enabled": False}), _spec(), "limits", "", 2, 0.3) is None


@pytest.mark.parametrize(
    ("failed", "kind"),
    [
        (["stroke_budget"], "budget"),
        (["stroke_budget", "effort"], "effort"),
        (["position_limits"], "limits"),
        (["stroke_budget", "duration"], "limits"),
    ],
)
def test_classify(failed, kind):
    assert classify([CheckName(f) for f in failed]) == kind


def test_the_final_error_names_what_degrading_changed():
    steps = [
        {"key": "sampling.n", "from": 32, "to": 16},
        {"key": "object.size", "from": 0.3, "to": 0.24000001},
        {"key": "sampling.n", "from": 16, "to": 8},
    ]
    exc = with_steps(SolveError("did not converge", None), steps)
    assert str(exc) == (
        "did not converge, after 3 degradation steps (sampling.n 32 -> 8, object.size 0.3 -> 0.24)"
    )
    assert with_steps(ValueError("x"), []).args == ("x",)
