"""The ``optgesture`` command line: exit codes 0 / 1 / 2, one-line errors, no half outputs."""

import json
import os
import re
import subprocess
import sys

import pytest
from rich.console import Console
from typer.testing import CliRunner

import optgesture
from optgesture.cli import app, common
from tests.utils import BAD_INPUTS, PROBLEMS, ROOT, BadInput, is_one_line, write_yaml

REFERENCE = PROBLEMS / "pr2_ball.yaml"
ANSI = re.compile(r"\x1b\[[0-9;?]*[a-zA-Z]")


@pytest.fixture(scope="module", autouse=True)
def plain_consoles():
    """The CLI's consoles as for a pipe, even when FORCE_COLOR asks rich for a terminal."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(common, "out", Console(force_terminal=False, no_color=True))
        mp.setattr(common, "err", Console(stderr=True, force_terminal=False, no_color=True))
        yield


def invoke(*args: str):
    # click >= 8.2 keeps stderr apart (result.stderr); no mix_stderr argument any more
    result = CliRunner().invoke(app, [str(a) for a in args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output
    return result


def assert_bad_input(result, *mentions: str) -> str:
    """Exit code 2 and one line on stderr containing ``mentions``; returns that line."""
    assert result.exit_code == 2, result.output
    err = ANSI.sub("", result.stderr).strip()
    assert is_one_line(err), err
    assert err.startswith("error: ")
    for text in mentions:
        assert text in err, f"{text!r} not in {err!r}"
    return err


def run_module(*args: str, cwd=ROOT) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR", "COLUMNS")}
    env["PYTHONPATH"] = str(ROOT)
    return subprocess.run(
        [sys.executable, "-m", "optgesture", *map(str, args)],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


# --- validate -------------------------------------------------------------------------------


def test_validate_reference_problem():
    result = invoke("validate", REFERENCE)
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("valid: ")
    assert "robot pr2 (14 joints, 2 hands)" in result.stdout
    assert "32 trace targets -> 16 tuples" in result.stdout  # depiction.technique: auto
    assert result.stderr == ""


def test_validate_a_sweep_checks_every_problem(tmp_path):
    result = invoke("validate", PROBLEMS / "sweeps" / "pr2_ball_grid.yaml")
    assert result.exit_code == 0, result.output
    assert "a sweep of 12 problems, each valid; robots: pr2 (12)" in result.stdout
    sweep = write_yaml(
        tmp_path,
        f"""
        sweep:
          base: {REFERENCE}
          name: s
          grid:
            robot: [pr2, baxter]
            object.size: [0.3, 2.0]
        """,
    )
    result = invoke("validate", sweep)
    assert result.exit_code == 2, result.output
    line = result.stderr.strip()
    assert is_one_line(line) and "[s.robot-pr2.size-2]: object" in line, line


@pytest.mark.parametrize("case", BAD_INPUTS, ids=[c.id for c in BAD_INPUTS])
def test_validate_bad_input(tmp_path, case: BadInput):
    path = case.write(tmp_path)
    result = invoke("validate", path)
    err = assert_bad_input(result, str(path), *case.mentions)
    if case.key:
        assert f"{path}: {case.key}: " in err
    assert result.stdout == ""


def test_validate_missing_file(tmp_path):
    path = tmp_path / "nothere.yaml"
    assert_bad_input(invoke("validate", path), str(path), "not found")


def test_validate_directory(tmp_path):
    assert_bad_input(invoke("validate", tmp_path), str(tmp_path), "cannot read")


def test_entry_point_validate_subprocess():
    proc = run_module("validate", "problems/pr2_ball.yaml")
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    assert "valid: problems/pr2_ball.yaml" in proc.stdout


def test_entry_point_bad_input_subprocess(tmp_path):
    # a message with rich markup characters, outside any test runner's stream handling
    path = write_yaml(tmp_path, 'robot: "[/x]"\nobject: {primitive: sphere}\n')
    proc = run_module("validate", path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stdout + proc.stderr
    err = proc.stderr.strip()
    assert is_one_line(err), err
    assert f"{path}: robot: " in err and "[/x]" in err


# --- solve: bad input writes nothing ----------------------------------------------------------


@pytest.mark.parametrize("case", BAD_INPUTS, ids=[c.id for c in BAD_INPUTS])
def test_solve_bad_input_writes_nothing(tmp_path, case: BadInput):
    spec_dir, out = tmp_path / "spec", tmp_path / "out"
    spec_dir.mkdir()
    path = case.write(spec_dir)
    assert_bad_input(invoke("solve", path, "-o", out), str(path))
    assert not out.exists() or list(out.iterdir()) == []


def test_solve_into_a_regular_file(tmp_path):
    target = tmp_path / "taken"
    target.write_text("keep me\n")
    assert_bad_input(invoke("solve", REFERENCE, "-o", target), str(target))
    assert target.read_text() == "keep me\n"


def test_solve_below_a_regular_file(tmp_path):
    target = tmp_path / "taken"
    target.write_text("keep me\n")
    assert_bad_input(invoke("solve", REFERENCE, "-o", target / "sub"), str(target / "sub"))


def test_solve_missing_spec(tmp_path):
    out = tmp_path / "out"
    assert_bad_input(invoke("solve", tmp_path / "nothere.yaml", "-o", out), "nothere.yaml")
    assert not out.exists()


# --- solve: one real run --------------------------------------------------------------------


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    out = tmp_path_factory.mktemp("solve") / "out"
    return invoke("solve", REFERENCE, "-o", out), out


def test_solve_reference_problem(solved):
    result, out = solved
    assert result.exit_code in (0, 1), result.output
    files = sorted(p.name for p in out.iterdir())
    assert not [f for f in files if f.endswith(".tmp") or f.startswith(".")], files
    if result.exit_code == 0:
        assert files == ["trajectory.json"]
        assert "verified" in result.stdout and str(out / "trajectory.json") in result.stdout
    else:
        assert files == ["trajectory.unverified.json"]
        assert "not verified" in result.stderr
    doc = json.loads((out / files[0]).read_text())
    verified = result.exit_code == 0
    assert doc["verified"] is verified
    assert doc["verification"]["passed"] is verified
    assert all(c["passed"] for c in doc["verification"]["checks"]) is verified
    assert doc["format"] == "optgesture.trajectory" and doc["name"] == "pr2_ball"


def test_solve_summary_shows_the_effort(solved):
    """The effort check's row and its peak share, as the velocity and acceleration ones."""
    result, out = solved
    (path,) = out.iterdir()
    doc = json.loads(path.read_text())
    share = doc["verification"]["metrics"]["peak_effort_ratio"]
    assert 0 < share < 1  # the PR2's counterbalanced arms
    text = result.stdout if result.exit_code == 0 else result.output
    assert "check effort" in text and "peak velocity / acceleration / effort" in text
    assert f"% / {100 * share:.0f}% of the limits" in text


def test_solve_summary_shows_the_motion(solved):
    """The stroke's motion figures: in the file per hand and combined, and one summary row."""
    result, out = solved
    (path,) = out.iterdir()
    m = json.loads(path.read_text())["verification"]["metrics"]
    for key in ("stroke_sparc", "stroke_speed_peaks", "power_law_exponent", "power_law_r"):
        hands = [m[f"{key}_{hand}"] for hand in ("left", "right")]
        assert m[key] in hands  # the worst hand's (a mirror pair: both alike)
    assert m["stroke_sparc"] < -1.4 and m["stroke_speed_peaks"] >= 1
    assert 0 < m["stroke_velocity_ratio"] <= m["peak_velocity_ratio"]
    text = ANSI.sub("", result.stdout if result.exit_code == 0 else result.output)
    row = next(ln for ln in text.splitlines() if "SPARC" in ln)
    assert "motion" in row and f"SPARC {m['stroke_sparc']:.2f}" in row
    assert f"{m['stroke_speed_peaks']} speed peak" in row


def test_info_on_solved_trajectory(solved):
    _, out = solved
    (path,) = out.iterdir()
    result = invoke("info", path)
    assert result.exit_code == 0, result.output
    assert "pr2_ball on pr2, 14 joints" in result.stdout
    doc = json.loads(path.read_text())
    assert f"verified: {doc['verification']['passed']}" in result.stdout


def test_info_on_bad_trajectory(tmp_path, solved):
    _, out = solved
    (path,) = out.iterdir()
    cut = tmp_path / "cut.json"
    text = path.read_text()
    cut.write_text(text[: len(text) // 2])
    assert_bad_input(invoke("info", cut), str(cut), "not valid JSON")
    assert_bad_input(invoke("info", tmp_path / "none.json"), "none.json", "not found")
    empty = tmp_path / "empty_times.json"
    doc = json.loads(text)
    doc.update(times=[], positions=[], velocities=[], accelerations=[])
    empty.write_text(json.dumps(doc))
    assert_bad_input(invoke("info", empty), str(empty), "times")


def test_solve_not_converging_exits_1_and_writes_nothing(tmp_path):
    # two Ipopt iterations cannot converge: a SolveError, not bad input
    spec = write_yaml(
        tmp_path,
        "object: {primitive: sphere, size: 0.3, centre: [0.6, 0, 0.79]}\n"
        "optimization: {max_iterations: 2}\n",
    )
    out = tmp_path / "out"
    result = invoke("solve", spec, "-o", out)
    assert result.exit_code == 1, result.output
    err = ANSI.sub("", result.stderr).strip()
    assert is_one_line(err), err
    assert err.startswith(f"failed: {spec}: ") and "Maximum_Iterations_Exceeded" in err
    assert not out.exists() or list(out.iterdir()) == []


# --- start-up: the light verbs import no heavy library ---------------------------------------

HEAVY = ("pinocchio", "coal", "trimesh", "casadi")
V1_TRAJECTORY = ROOT / "tests" / "data" / "trajectories" / "pr2_ball_fast_v1.json"


def imported(*args: str) -> set[str]:
    """The modules ``python -m optgesture ARGS`` imports (read from ``-X importtime``)."""
    env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR", "COLUMNS")}
    env["PYTHONPATH"] = str(ROOT)
    run = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "optgesture", *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    lines = [line for line in run.stderr.splitlines() if line.startswith("import time:")]
    return {line.rsplit("|", 1)[-1].strip() for line in lines[1:]}  # [0]: the header


@pytest.mark.parametrize("args", [["--help"], ["schema"], ["info", V1_TRAJECTORY]], ids=str)
def test_light_verbs_import_no_heavy_library(args):
    modules = imported(*map(str, args))
    assert "optgesture.cli" in modules  # the reading works
    assert not {m.split(".")[0] for m in modules} & set(HEAVY), sorted(
        m for m in modules if m.split(".")[0] in HEAVY
    )[:5]


def test_a_verb_that_prepares_a_scene_imports_them():
    """The reading sees the heavy libraries where a verb does import them: validate prepares
    the scene (Pinocchio, trimesh, Coal's view checks) and builds no NLP (no CasADi)."""
    modules = {m.split(".")[0] for m in imported("validate", str(REFERENCE))}
    assert {"pinocchio", "coal", "trimesh"} <= modules
    assert "casadi" not in modules


# --- schema and version ---------------------------------------------------------------------


def test_schema_to_file(tmp_path):
    target = tmp_path / "schema.json"
    result = invoke("schema", "-o", target)
    assert result.exit_code == 0, result.output
    assert json.loads(target.read_text()) == optgesture.json_schema()
    assert [p.name for p in tmp_path.iterdir()] == ["schema.json"]


def test_schema_to_stdout():
    result = invoke("schema")
    assert result.exit_code == 0
    assert json.loads(result.stdout) == optgesture.json_schema()


def test_schema_on_a_terminal_is_highlighted(monkeypatch):
    monkeypatch.setattr(common, "out", Console(force_terminal=True, width=100))
    result = invoke("schema")
    assert result.exit_code == 0
    assert "\x1b[" in result.stdout  # rich's colours
    assert json.loads(ANSI.sub("", result.stdout)) == optgesture.json_schema()


def test_schema_through_a_pipe_is_the_json_text():
    run = run_module("schema")
    assert run.returncode == 0, run.stderr
    assert run.stdout == json.dumps(optgesture.json_schema(), indent=2) + "\n"


def test_schema_into_missing_folder(tmp_path):
    target = tmp_path / "nofolder" / "schema.json"
    assert_bad_input(invoke("schema", "-o", target), str(target))
    assert not target.parent.exists()


def test_schema_onto_a_folder(tmp_path):
    assert_bad_input(invoke("schema", "-o", tmp_path), str(tmp_path))
    assert list(tmp_path.iterdir()) == []


def test_version():
    result = invoke("--version")
    assert result.exit_code == 0
    assert result.stdout.strip() == f"optgesture {optgesture.__version__}"


def test_no_arguments_shows_help():
    result = invoke()
    assert "solve" in result.output and "validate" in result.output


def test_unknown_option_is_a_usage_error():
    result = invoke("validate", REFERENCE, "--frobnicate")
    assert result.exit_code == 2
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("verbose, shown", [(0, False), (1, False), (2, True)])
def test_toppra_warnings_are_shown_only_when_debugging(verbose, shown, capsys):
    """optgesture recovers from TOPP-RA's failures itself: their warnings are shown at -vv."""
    import logging

    root, toppra = logging.getLogger(), logging.getLogger("toppra")
    saved = root.handlers[:], root.level, toppra.level
    try:
        root.handlers.clear()
        common.setup_logging(verbose)
        logging.getLogger("toppra.algorithm").warning("A numerical error occurs: test")
        logging.getLogger("toppra.algorithm").error("a toppra error: test")
        logging.getLogger("optgesture.timing.retime").warning("an optgesture warning: test")
    finally:
        root.handlers[:], toppra.level = saved[0], saved[2]
        root.setLevel(saved[1])
    text = capsys.readouterr().err
    assert ("A numerical error occurs" in text) is shown
    assert "a toppra error" in text and "an optgesture warning" in text
