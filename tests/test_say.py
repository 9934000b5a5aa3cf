"""``optgesture say`` and the library's choose: all four modules, and the bad inputs."""

import json

import pytest

from optgesture.errors import LanguageError
from optgesture.front.salience.context import Context
from optgesture.front.say import choose, gesture_spec
from optgesture.robot.model import load_robot
from tests.test_cli import assert_bad_input, invoke
from tests.utils import DATA, write_yaml

EXTRA = DATA / "catalog" / "extra.yaml"


def test_choose_reports_every_choice():
    d = choose("These are two boxes", "pr2", Context(seed=1))
    rep = d.report()
    assert rep["category"] == "box" and rep["nouns"][0]["count"] == 2
    assert {c["object"] for c in rep["candidates"]} == {"cube", "shoebox"}
    assert rep["chosen"]["object"] == rep["candidates"][0]["object"]
    assert "box" in rep["why"] and set(rep["candidates"][0]["scores"]) == {
        "interaction",
        "strategy",
        "speech",
        "kinematic",
    }


def test_outline_spec_is_a_slab_facing_the_viewer(tmp_path):
    d = choose("Look at this star", "pr2")
    spec = gesture_spec(d, load_robot("pr2"), None, tmp_path)
    assert "mode" not in spec["sampling"] and "depiction" not in spec  # technique: auto
    assert spec["object"]["rotation_deg"] == [0, 0, 0]
    assert (tmp_path / "star_outline.obj").is_file()
    assert spec["timing"]["keyword"] == "star"


def test_say_writes_a_verified_gesture_and_its_choices(tmp_path):
    r = invoke("say", "This is a ball", "-o", tmp_path, "--seed", "1")
    assert r.exit_code == 0, r.output
    choices = json.loads((tmp_path / "choices.json").read_text())
    doc = json.loads((tmp_path / "trajectory.json").read_text())
    assert choices["verified"] and choices["category"] == "ball"
    chosen = choices["chosen"]["object"]
    assert doc["spec"]["name"] == f"say_{chosen.replace(' ', '_')}"
    assert doc["timing"]["speech"]["keyword"] == "ball"
    assert (
        abs(
            doc["timing"]["sync_points"]["stroke_start"]
            - next(w["start"] for w in doc["timing"]["speech"]["words"] if w["word"] == "ball")
        )
        <= 0.02
    )


def test_user_catalog_on_the_command_line(tmp_path):
    r = invoke(
        "say",
        "Here is a medal",
        "-o",
        tmp_path,
        "--catalog",
        EXTRA,
        "--viewers",
        "4",
        "--setting",
        "public",
    )
    assert r.exit_code in (0, 1), r.output
    choices = json.loads((tmp_path / "choices.json").read_text())
    chosen = choices["chosen"]
    assert (chosen["object"], chosen["representation"]) == ("badge", "form")  # public: 3D


@pytest.mark.parametrize("utterance", ["Hello, how are you?", "Hmm, well, yes.", "Ummm... okay."])
def test_no_noun_is_no_gesture(tmp_path, utterance):
    # the README: an utterance with no noun gives no gesture and says so (exit 0)
    r = invoke("say", utterance, "-o", tmp_path / "out")
    assert r.exit_code == 0, r.output
    assert r.stdout.strip() == f"no iconic gesture: '{utterance}' names no object (no noun)"
    assert not (tmp_path / "out").exists()  # nothing written


@pytest.mark.parametrize(
    ("args", "mentions"),
    [
        (["say", ""], ("empty",)),
        (["say", "This is a zebra"], ("unknown object 'zebra'", "known categories")),
        (["say", "This is a ball", "--robot", "r2d2"], ("r2d2",)),
        (["say", "This is a ball", "--setting", "stadium"], ("--setting", "public")),
    ],
)
def test_bad_input(tmp_path, args, mentions):
    r = invoke(*args, "-o", tmp_path)
    assert_bad_input(r, *mentions)
    assert not any(tmp_path.iterdir())  # nothing half-written


def test_bad_catalog_names_file_and_key(tmp_path):
    cat = write_yaml(tmp_path, "objects:\n  - {name: a, category: x, size: 0}\n", "bad.yaml")
    r = invoke("say", "This is a ball", "--catalog", cat, "-o", tmp_path / "out")
    line = assert_bad_input(r, "bad.yaml", "objects[0]")
    assert "size" in line or "form" in line


def test_library_raises_typed_errors():
    with pytest.raises(LanguageError):
        choose("", "pr2")


def test_weights_and_audience(tmp_path):
    d = choose("Look at the ring", "pr2", Context(importance=0.0, weights={"speech": 0.0}))
    assert d.chosen.entry.name == "hoop"  # without speech, the larger ring's scale fit wins
    spec = gesture_spec(d, load_robot("pr2"), Context(viewers=3), tmp_path)
    area = spec["audience"]["area"]
    assert area["n"] == [1, 3] and area["size"] == [0.0, pytest.approx(1.2)]
    r = invoke("say", "This is a ball", "--weight", "speed=2", "-o", tmp_path / "w")
    assert_bad_input(r, "speed", "kinematic")


def test_use_gesture_is_solved_by_the_same_optimizer(tmp_path):
    """'hammer' with the use strategy: the keyframes (left hand holds, right strikes three
    times) become the goals; the stroke stops at each turn and every keyframe is reached."""
    # the human profile's strikes take 11 s at comfort 0.5 (three strikes, stopping at each
    # turn): even the most important word's budget (6 s) does not hold them once fitted
    # (comfort 0.8: 8.8 s) and degraded (a smaller hammer: 7.2 s), so the result is unverified
    # on its stroke budget alone (a known limit: README, Status); the keyframes are reached
    r = invoke(
        "say", "Look at this hammer", "--strategy", "use", "--importance", "1", "-o", tmp_path
    )
    assert r.exit_code in (0, 1), r.output
    name = "trajectory.json" if r.exit_code == 0 else "trajectory.unverified.json"
    doc = json.loads((tmp_path / name).read_text())
    failed = [c["name"] for c in doc["verification"]["checks"] if not c["passed"]]
    assert failed in ([], ["stroke_budget"]), failed
    choices = json.loads((tmp_path / "choices.json").read_text())
    assert choices["chosen"]["representation"] == "use"
    assert len(doc["spec"]["object"]["keyframes"]) == 6
    errors = [t["position_error_mm"] for t in doc["verification"]["targets"]]
    assert len(errors) == 12 and max(errors) < 1.0


def test_context_file(tmp_path):
    ctx = write_yaml(tmp_path, "importance: 0.0\nweights: {speech: 0.0}\nseed: 2\n", "ctx.yaml")
    r = invoke("say", "Look at the ring", "--context", ctx, "-o", tmp_path / "o")
    choices = json.loads((tmp_path / "o" / "choices.json").read_text())
    assert choices["chosen"]["object"] == "hoop"  # speech weighs nothing (as in the file)
    assert r.exit_code in (0, 1)
    bad = write_yaml(tmp_path, "weights: {speed: 1}\n", "bad_ctx.yaml")
    assert_bad_input(
        invoke("say", "a ball", "--context", bad, "-o", tmp_path / "b"), "bad_ctx.yaml", "weights"
    )
