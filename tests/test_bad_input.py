"""Bad gesture problems: a typed, one-line error naming the file and the YAML key.

Only the stages before the optimizer run (``tests.utils.check_spec``), so these tests are fast.
"""

import re

import pytest

from optgesture import pipeline
from optgesture.errors import OptGestureError, RobotConfigError, SpecError
from optgesture.spec import load_spec, spec_from_dict, spec_from_yaml
from tests.utils import (
    BAD_INPUTS,
    FLAT_SQUARE_OBJ,
    PROBLEMS,
    ROOT,
    BadInput,
    alias_bomb,
    check_spec,
    is_one_line,
    write_robot_config,
    write_yaml,
)


def _raises(path, error: type[Exception] = SpecError):
    with pytest.raises(error) as info:
        check_spec(path)
    return info.value


@pytest.mark.parametrize("case", BAD_INPUTS, ids=[c.id for c in BAD_INPUTS])
def test_bad_input_names_file_and_key(tmp_path, case: BadInput):
    path = case.write(tmp_path)
    exc = _raises(path, case.error)
    assert type(exc) is case.error
    assert isinstance(exc, OptGestureError)
    assert exc.source == str(path)
    assert exc.key == case.key
    msg = str(exc)
    assert is_one_line(msg), msg
    assert msg.startswith(f"{path}: {case.key}: " if case.key else f"{path}: ")
    for text in case.mentions:
        assert text in msg, f"{text!r} not in {msg!r}"
    assert "Traceback" not in msg


def test_malformed_yaml_reports_line_and_column(tmp_path):
    path = write_yaml(tmp_path, "object:\n  primitive: sphere\n bad: 1\n")
    exc = _raises(path)
    assert exc.key == ""
    assert "malformed YAML: line 3, column 2" in str(exc)


def test_tab_indentation_is_malformed_yaml(tmp_path):
    path = write_yaml(tmp_path, "object:\n\tprimitive: sphere\n")
    assert "malformed YAML: line 2" in str(_raises(path))


def test_missing_spec_file(tmp_path):
    path = tmp_path / "nothere.yaml"
    exc = _raises(path)
    assert (exc.source, exc.key) == (str(path), "")
    assert "not found" in str(exc)


def test_spec_not_utf8(tmp_path):
    path = tmp_path / "spec.yaml"
    path.write_bytes(b"object: {primitive: \xff\xfe}\n")
    exc = _raises(path)
    assert exc.source == str(path)
    assert is_one_line(str(exc)) and "cannot read" in str(exc)


def test_several_problems_are_counted_in_one_line(tmp_path):
    path = write_yaml(tmp_path, "object: {primitive: sphere}\nfoo: 1\nbar: 2\n")
    exc = _raises(path)
    assert exc.key == "foo"
    assert is_one_line(str(exc)) and "(and 1 more problem)" in str(exc)


def test_unknown_key_lists_valid_keys(tmp_path):
    path = write_yaml(tmp_path, "object: {primitive: sphere}\nsampling: {nn: 4}\n")
    exc = _raises(path)
    assert exc.key == "sampling.nn"
    assert "did you mean 'n'?" in str(exc)
    for key in ("mode", "n", "seed", "view_direction"):
        assert key in exc.reason


@pytest.mark.parametrize(
    "value, key",
    [
        ("[0, 0, 0]", "sampling.view_direction"),
        ("[0, .inf, 0]", "sampling.view_direction[1]"),
        ("[1, 0, 0, 0]", "sampling.view_direction"),
        ("up", "sampling.view_direction"),
    ],
)
def test_bad_view_direction(tmp_path, value, key):
    path = write_yaml(
        tmp_path, f"object: {{primitive: sphere}}\nsampling: {{view_direction: {value}}}\n"
    )
    exc = _raises(path)
    assert exc.key == key
    assert is_one_line(str(exc))


def test_flat_mesh_seen_face_on_is_fine(tmp_path):
    (tmp_path / "flat.obj").write_text(FLAT_SQUARE_OBJ)
    spec = "object: {mesh: flat.obj}\nsampling: {mode: outline, n: 8, view_direction: [0, 0, 1]}\n"
    goals = check_spec(write_yaml(tmp_path, spec))
    assert goals.n_tuples == 4


def test_flat_mesh_edge_on_after_rotation(tmp_path):
    # face-on from +x once the square is pitched by 90 deg about y; edge-on from +z then
    (tmp_path / "flat.obj").write_text(FLAT_SQUARE_OBJ)
    spec = (
        "object: {mesh: flat.obj, rotation_deg: [0, 90, 0]}\n"
        "sampling: {mode: outline, n: 8, view_direction: [%s]}\n"
    )
    assert check_spec(write_yaml(tmp_path, spec % "1, 0, 0")).n_tuples == 4
    exc = _raises(write_yaml(tmp_path, spec % "0, 0, 1"))
    assert exc.key == "sampling.view_direction"


def test_mesh_is_a_directory(tmp_path):
    (tmp_path / "adir.obj").mkdir()
    exc = _raises(write_yaml(tmp_path, "object: {mesh: adir.obj}\n"))
    assert exc.key == "object.mesh" and "directory" in str(exc)


def test_reference_problem_is_valid():
    goals = check_spec(PROBLEMS / "pr2_ball.yaml")
    assert goals.n_tuples == 16 and goals.n_effectors == 2


# --- library-level details ------------------------------------------------------------------


def test_in_memory_spec_errors_name_the_source():
    with pytest.raises(SpecError) as info:
        spec_from_dict({"object": {"primitive": "sphere"}, "sampling": {"n": -3}})
    assert (info.value.source, info.value.key) == ("<spec>", "sampling.n")
    assert str(info.value).startswith("<spec>: sampling.n: ")
    with pytest.raises(SpecError) as info:
        spec_from_yaml("object: [1, 2\n", source="inline.yaml")
    assert (info.value.source, info.value.key) == ("inline.yaml", "")


def test_malformed_robot_config_names_the_robot_file(tmp_path):
    robot = write_yaml(tmp_path, "name: broken\nurdf: x.urdf\n", name="broken.yaml")
    path = write_yaml(tmp_path, f"robot: {robot}\nobject: {{primitive: sphere}}\n")
    with pytest.raises(RobotConfigError) as info:
        pipeline.resolve_robot(load_spec(path))
    assert info.value.source == str(robot)
    assert info.value.key  # a key of the robot config
    assert is_one_line(str(info.value))


# --- alias bombs and other oversized input --------------------------------------------------


def test_a_shared_structure_in_memory_is_shown_cut():
    # the library's own spec_from_dict gets no YAML check: its message must not expand it
    value = ["x"] * 9
    for _ in range(8):
        value = [value] * 9
    with pytest.raises(SpecError) as info:
        spec_from_dict({"name": value, "object": {"primitive": "sphere"}})
    exc = info.value
    assert exc.key == "name"
    assert is_one_line(str(exc)) and len(str(exc)) < 200
    assert "(got [[[[" in str(exc) and "...)" in str(exc)


def test_alias_bomb_in_a_robot_config_names_the_robot_file(tmp_path):
    robot = write_yaml(tmp_path, f"name: {alias_bomb()}\n", name="bomb.yaml")
    path = write_yaml(tmp_path, f"robot: {robot}\nobject: {{primitive: sphere}}\n")
    with pytest.raises(RobotConfigError) as info:
        pipeline.resolve_robot(load_spec(path))
    assert (info.value.source, info.value.key) == (str(robot), "name[5][0]")
    assert "aliases expand" in str(info.value)


def test_yaml_size_check_leaves_real_files_alone():
    # the files shipped hold at most a few hundred values (the catalog: 289), 7 levels deep
    from optgesture.spec.load import read_yaml

    files = [
        *PROBLEMS.rglob("*.yaml"),
        *ROOT.glob("**/robots/*.yaml"),
        *ROOT.glob("**/catalog/*.yaml"),
    ]
    assert len(files) >= 10
    for path in files:
        assert read_yaml(path)


@pytest.mark.parametrize("command", ["validate", "solve", "batch"])
@pytest.mark.parametrize("where", ["name", "params"])
def test_alias_bomb_cli_exit_2(tmp_path, command, where):
    from typer.testing import CliRunner

    from optgesture.cli import app

    text = (
        f"name: {alias_bomb()}\n" + "object: {primitive: sphere}\n"
        if where == "name"
        else f"object: {{primitive: box, params: {{x: {alias_bomb()}}}}}\n"
    )
    path = write_yaml(tmp_path, text)
    out = tmp_path / "out"
    args = [command, str(path)] + (["-o", str(out)] if command != "validate" else [])
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2, result.output
    err = re.sub(r"\x1b\[[0-9;?]*[a-zA-Z]", "", result.stderr).strip()
    assert is_one_line(err) and "Traceback" not in err
    assert f"{path}: " in err and "aliases expand" in err
    assert not out.exists() or not any(out.iterdir())


# --- robot configs: finite numbers in physical ranges ---------------------------------------


def _set(*keys_value):
    *keys, value = keys_value

    def edit(cfg):
        node = cfg
        for k in keys[:-1]:
            node = node.setdefault(k, {})
        node[keys[-1]] = value

    return edit


ROBOT_CASES = [
    # a NaN rest posture passed validate; solve exited 1 after 5 degradation steps
    ("rest.l_shoulder_pan_joint", _set("rest", "l_shoulder_pan_joint", float("nan")), "finite"),
    ("locked.torso_lift_joint", _set("locked", "torso_lift_joint", float("inf")), "finite"),
    (
        "limits.acceleration.l_shoulder_pan_joint",
        _set("limits", "acceleration", "l_shoulder_pan_joint", float("inf")),
        "finite",
    ),
    ("limits.velocity_scale", _set("limits", "velocity_scale", 1e-300), "0.01"),
    (
        "gesture_space.centre[1]",
        _set("gesture_space", "centre", [0.6, float("nan"), 0.8]),
        "finite",
    ),
    ("gesture_space.size", _set("gesture_space", "size", 1e308), "5"),
    ("viewer[0]", _set("viewer", [float("-inf"), 0, 1]), "finite"),
    ("rest.r_elbow_flex_joint", _set("rest", "r_elbow_flex_joint", 1e300), "100"),
    ("comfort.velocity", _set("comfort", "velocity", 1.5), "less than or equal to 1"),
    ("comfort.acceleration", _set("comfort", "acceleration", -0.2), "greater than 0"),
]


@pytest.mark.parametrize(("key", "edit", "mention"), ROBOT_CASES, ids=[c[0] for c in ROBOT_CASES])
def test_robot_config_numbers_name_the_robot_file_and_key(tmp_path, key, edit, mention):
    robot = write_robot_config(tmp_path, edit)
    path = write_yaml(tmp_path, f"robot: {robot}\nobject: {{primitive: sphere}}\n")
    exc = _raises(path, RobotConfigError)
    assert (exc.source, exc.key) == (str(robot), key)
    assert is_one_line(str(exc)) and mention in str(exc)


def test_robot_config_nan_rest_fails_validate(tmp_path):
    from typer.testing import CliRunner

    from optgesture.cli import app

    robot = write_robot_config(tmp_path, _set("rest", "l_shoulder_pan_joint", float("nan")))
    path = write_yaml(tmp_path, f"robot: {robot}\nobject: {{primitive: sphere}}\n")
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    err = re.sub(r"\x1b\[[0-9;?]*[a-zA-Z]", "", result.stderr).strip()
    assert is_one_line(err)
    assert err.startswith(f"error: {robot}: rest.l_shoulder_pan_joint: ")


@pytest.mark.parametrize(
    ("timing", "key"),
    [
        ("{profile: fast}", "timing.profile"),
        ("{comfort: {velocity: 1.5}}", "timing.comfort.velocity"),
        ("{comfort: {acceleration: 0}}", "timing.comfort.acceleration"),
    ],
)
def test_timing_profile_and_comfort_cli_exit_2(tmp_path, timing, key):
    from typer.testing import CliRunner

    from optgesture.cli import app

    path = write_yaml(tmp_path, f"object: {{primitive: sphere}}\ntiming: {timing}\n")
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["solve", str(path), "-o", str(out)])
    assert result.exit_code == 2, result.output
    err = re.sub(r"\x1b\[[0-9;?]*[a-zA-Z]", "", result.stderr).strip()
    assert is_one_line(err) and "Traceback" not in err
    assert err.startswith(f"error: {path}: {key}: ")
    assert not out.exists() or not any(out.iterdir())


def test_a_duration_the_human_profile_cannot_meet_cli_exit_2(tmp_path):
    from typer.testing import CliRunner

    from optgesture.cli import app

    path = write_yaml(
        tmp_path,
        "robot: pr2\nobject: {primitive: sphere, size: 0.3, centre: [0.6, 0.0, 0.79]}\n"
        "sampling: {n: 8}\ntiming: {profile: human, duration: 0.5}\n",
    )
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["solve", str(path), "-o", str(out)])
    assert result.exit_code == 2, result.output
    err = re.sub(r"\x1b\[[0-9;?]*[a-zA-Z]", "", result.stderr).strip()
    assert is_one_line(err) and "Traceback" not in err
    assert err.startswith(f"error: {path}: timing.duration: ")
    shortest = float(re.search(r"at least ([0-9.]+) s", err).group(1))
    assert shortest > 0.5 and "timing.comfort" in err
    assert not out.exists() or not any(out.iterdir())
