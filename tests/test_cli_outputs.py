"""The view and export commands: outputs, and one-line errors for bad input."""

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time

import pytest
from typer.testing import CliRunner

import optgesture
from optgesture.cli import app

from .utils import PROBLEMS, ROOT

runner = CliRunner()


@pytest.fixture(scope="module")
def result():
    return optgesture.solve(PROBLEMS / "pr2_box_outline.yaml")


@pytest.fixture(scope="module")
def traj(result, tmp_path_factory):
    folder = tmp_path_factory.mktemp("outputs")
    return optgesture.write_trajectory(result, folder / "trajectory.json")


def one_line_error(res, *words):
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, res.stderr
    assert "Traceback" not in res.stderr
    for w in words:
        assert w in lines[0]


def test_corner_stops_split_the_stroke_into_speed_peaks(result):
    """The box's hands stop at its corners: each piece between stops is a speed peak at least."""
    m = result.report.metrics
    stops = result.samples.stops
    assert stops  # the traced box outline stops at its corners
    for hand in result.robot.effector_names:
        assert m[f"stroke_speed_peaks_{hand}"] >= len(stops) + 1
        assert m[f"stroke_sparc_{hand}"] < -2.0  # several sub-movements
    assert m["stroke_acceleration_ratio"] <= m["peak_acceleration_ratio"] + 1e-12


def test_view_writes_page_and_plots(traj, tmp_path):
    page = tmp_path / "gesture.html"
    res = runner.invoke(app, ["view", str(traj), "-o", str(page), "--plots"])
    assert res.exit_code == 0, res.output
    assert page.stat().st_size > 1e6
    pngs = {p.name for p in tmp_path.glob("*.png")}
    assert pngs == {"joints.png", "paths.png", "viewer.png", "speed.png"}


@pytest.mark.parametrize(
    ("fmt", "suffix"), [("ros", ".yaml"), ("csv", ".csv"), ("bml", ".bml.xml")]
)
def test_export_formats(traj, tmp_path, fmt, suffix):
    target = tmp_path / f"t{suffix}"
    res = runner.invoke(app, ["export", str(traj), "--format", fmt, "-o", str(target)])
    assert res.exit_code == 0, res.output
    assert target.is_file() and target.stat().st_size > 0
    if fmt == "ros":
        assert (tmp_path / "t_goal.yaml").is_file()


def test_unknown_export_format(traj, tmp_path):
    res = runner.invoke(app, ["export", str(traj), "--format", "urdf", "-o", str(tmp_path / "x")])
    one_line_error(res, "unknown export format 'urdf'", "ros", "csv", "bml")
    assert not list(tmp_path.iterdir())


def test_bad_rate(traj, tmp_path):
    res = runner.invoke(app, ["export", str(traj), "--rate", "-5", "-o", str(tmp_path / "x.yaml")])
    one_line_error(res, str(traj))


@pytest.mark.parametrize("command", ["view", "export", "info"])
@pytest.mark.parametrize(
    "content",
    [
        "not json at all",
        '{"format": "something.else", "version": 1}',
        '{"format": "optgesture.trajectory", "version": 99}',
        None,  # truncated: the first half of a real file
    ],
    ids=["not-json", "other-format", "other-version", "truncated"],
)
def test_bad_trajectory_files(traj, tmp_path, command, content):
    bad = tmp_path / "bad.json"
    bad.write_text(traj.read_text()[: len(traj.read_text()) // 2] if content is None else content)
    out = tmp_path / "out"
    out.mkdir()
    args = [command, str(bad)]
    if command != "info":
        args += ["-o", str(out / "x.html")]
    res = runner.invoke(app, args)
    one_line_error(res, str(bad))
    assert not list(out.iterdir())  # nothing written


def test_missing_trajectory_file(tmp_path):
    res = runner.invoke(app, ["view", str(tmp_path / "nope.json")])
    one_line_error(res, "nope.json", "not found")


def test_export_round_trip_through_cli(traj, tmp_path):
    from optgesture.io.export import read_csv

    target = tmp_path / "t.csv"
    assert runner.invoke(app, ["export", str(traj), "-f", "csv", "-o", str(target)]).exit_code == 0
    back = read_csv(target)
    doc = json.loads(traj.read_text())
    assert back["joint_names"] == doc["joint_names"]
    assert back["positions"].tolist() == doc["positions"]


def test_retiming_failure_is_a_failed_solve(monkeypatch, tmp_path):
    """A valid problem whose retiming fails exits 1 (failed), not 2 (bad input)."""
    import optgesture.pipeline.retime as retime_module
    from optgesture.errors import RetimingError

    def boom(*args, **kwargs):
        raise RetimingError("TOPP-RA found no parametrization")

    monkeypatch.setattr(retime_module, "retime", boom)  # box outline: phases off, the plain retime
    monkeypatch.setattr(retime_module, "stopping", boom)  # ... or its corner stops
    monkeypatch.setattr(retime_module, "human_timing", boom)  # ... or the human profile's
    res = runner.invoke(
        app, ["solve", str(PROBLEMS / "pr2_box_outline.yaml"), "-o", str(tmp_path / "out")]
    )
    assert res.exit_code == 1, res.output
    assert "TOPP-RA found no parametrization" in res.stderr
    assert not list((tmp_path / "out").glob("*.json"))


def test_an_unverified_trajectory_is_not_exported_for_a_robot(traj, tmp_path):
    from optgesture.io.trajectory import read_trajectory

    doc = json.loads(traj.read_text())
    doc["verified"] = False
    for check in doc["verification"]["checks"]:
        if check["name"] == "collisions":
            check["passed"] = False
    bad = tmp_path / "trajectory.unverified.json"
    bad.write_text(json.dumps(doc))
    read_trajectory(bad)  # a valid document: only unverified
    out = tmp_path / "out"
    out.mkdir()
    res = runner.invoke(app, ["export", str(bad), "--format", "ros", "-o", str(out / "t.yaml")])
    assert res.exit_code == 1, res.output
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("refused: "), res.stderr
    assert "did not pass its verification (failed: collisions)" in lines[0]
    assert "--allow-unverified" in lines[0]
    assert not list(out.iterdir())
    res = runner.invoke(
        app,
        ["export", str(bad), "--format", "ros", "-o", str(out / "t.yaml"), "--allow-unverified"],
    )
    assert res.exit_code == 0, res.output
    assert (out / "t.yaml").is_file() and (out / "t_goal.yaml").is_file()


def test_export_per_arm_ros1(traj, tmp_path):
    """One goal per PR2 arm controller, ROS 1 conventions, at 20 Hz."""
    from optgesture.io.export import read_ros

    res = runner.invoke(
        app,
        [
            "export",
            str(traj),
            "--per-arm",
            "--ros",
            "1",
            "--rate",
            "20",
            "-o",
            str(tmp_path / "g.yaml"),
        ],
    )
    assert res.exit_code == 0, res.output
    names = ("g_l_arm_controller", "g_r_arm_controller")
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        f"{n}{s}" for n in names for s in (".yaml", "_goal.yaml")
    )
    assert (
        "g_r_arm_controller_goal.yaml (for /r_arm_controller/follow_joint_trajectory)" in res.stdout
    )
    goal = read_ros(tmp_path / "g_r_arm_controller_goal.yaml")
    assert goal["ros"] == 1 and goal["action"] == "/r_arm_controller/follow_joint_trajectory"
    assert all(j.startswith("r_") for j in goal["joint_names"]) and len(goal["joint_names"]) == 7
    assert abs(goal["times"][1] - 0.05) < 1e-9


def test_export_one_controller(traj, tmp_path):
    from optgesture.io.export import read_csv

    target = tmp_path / "trajectory.json"
    target.write_bytes(traj.read_bytes())
    res = runner.invoke(
        app, ["export", str(target), "-f", "csv", "--controller", "l_arm_controller"]
    )
    assert res.exit_code == 0, res.output
    back = read_csv(tmp_path / "trajectory_l_arm_controller.csv")
    assert all(j.startswith("l_") for j in back["joint_names"])


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--ros", "3"], ("--ros 3", "1, 2")),
        (["-f", "bml", "--per-arm"], ("--per-arm", "ros or csv")),
        (["--per-arm", "--controller", "l_arm_controller"], ("not both",)),
        (
            ["--controller", "arm"],
            ("unknown controller 'arm'", "l_arm_controller", "r_arm_controller"),
        ),
    ],
)
def test_bad_export_options(traj, tmp_path, args, words):
    res = runner.invoke(app, ["export", str(traj), *args, "-o", str(tmp_path / "x.yaml")])
    one_line_error(res, *words)
    assert not list(tmp_path.iterdir())


def test_per_arm_of_an_unverified_trajectory_is_refused(traj, tmp_path):
    doc = json.loads(traj.read_text())
    doc["verified"] = False
    bad = tmp_path / "trajectory.unverified.json"
    bad.write_text(json.dumps(doc))
    out = tmp_path / "out"
    out.mkdir()
    res = runner.invoke(app, ["export", str(bad), "--per-arm", "-o", str(out / "t.yaml")])
    assert res.exit_code == 1, res.output
    assert not list(out.iterdir())


# --- solve's outputs: one current trajectory, no stale file beside it -----------------------


def _unverified(result):
    """The result as if its first check had failed."""
    first, *rest = result.report.checks
    report = dataclasses.replace(
        result.report, checks=(dataclasses.replace(first, passed=False), *rest)
    )
    return dataclasses.replace(result, report=report)


def _solve_as(monkeypatch, result, folder):
    import optgesture.pipeline

    monkeypatch.setattr(optgesture.pipeline, "solve", lambda loaded: result)
    return runner.invoke(app, ["solve", str(PROBLEMS / "pr2_box_outline.yaml"), "-o", str(folder)])


def test_solve_moves_an_earlier_verified_trajectory_aside_and_back(result, tmp_path, monkeypatch):
    assert result.verified
    out = tmp_path / "out"
    assert _solve_as(monkeypatch, result, out).exit_code == 0
    first = (out / "trajectory.json").read_bytes()
    for name in ("joints.png", "paths.png", "viewer.png", "speed.png", "gesture.html"):
        (out / name).write_bytes(b"earlier")
    res = _solve_as(monkeypatch, _unverified(result), out)
    assert res.exit_code == 1, res.output
    # the verified file no longer looks like the current result, and is not lost
    assert sorted(p.name for p in out.iterdir()) == [
        "trajectory.previous.json",
        "trajectory.unverified.json",
    ]
    assert (out / "trajectory.previous.json").read_bytes() == first
    assert json.loads((out / "trajectory.unverified.json").read_text())["verified"] is False
    assert "moved the earlier trajectory.json to trajectory.previous.json" in res.stderr
    res = _solve_as(monkeypatch, result, out)  # verified again: the unverified file goes
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == [
        "trajectory.json",
        "trajectory.previous.json",
    ]
    assert "removed the earlier trajectory.unverified.json" in res.stderr


def test_solve_that_cannot_write_keeps_the_earlier_files(result, tmp_path, monkeypatch):
    import errno

    from optgesture import atomic

    out = tmp_path / "out"
    assert _solve_as(monkeypatch, result, out).exit_code == 0
    before = (out / "trajectory.json").read_bytes()

    def full(*args):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(atomic.os, "fsync", full)
    res = _solve_as(monkeypatch, _unverified(result), out)
    one_line_error(res, str(out / "trajectory.unverified.json"), "No space left on device")
    assert [p.name for p in out.iterdir()] == ["trajectory.json"]  # untouched, no temp file
    assert (out / "trajectory.json").read_bytes() == before


_BLOCKED_VIEW = """
import os, sys, time
from pathlib import Path
real = os.replace
def blocked(src, dst, *args, **kwargs):  # the page is written; the rename waits
    if Path(dst).name == "gesture.html":
        time.sleep(120)
    return real(src, dst, *args, **kwargs)
os.replace = blocked
from optgesture.cli import main
sys.argv = ["optgesture", "view", sys.argv[1], "-o", sys.argv[2]]
main()
"""


def _view_stopped_mid_write(traj, out, sig):
    """Run ``view`` in a process, send it ``sig`` inside its page's write.

    Returns:
        Its pid, return code and stderr.

    """
    env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR",)}
    env["PYTHONPATH"] = str(ROOT)
    out.mkdir()
    cmd = [sys.executable, "-c", _BLOCKED_VIEW, str(traj), str(out / "gesture.html")]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.time() + 120
    while time.time() < deadline and not any(
        p.stat().st_size > 1e6 for p in out.glob(".gesture.html.*.tmp")
    ):
        time.sleep(0.05)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert b"Traceback" not in err, err
    return proc.pid, proc.returncode, err


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigterm_inside_a_write_leaves_no_temporary_file(traj, tmp_path):
    _, code, err = _view_stopped_mid_write(traj, tmp_path / "out", signal.SIGTERM)
    assert code == 128 + signal.SIGTERM
    assert err.decode().strip() == "interrupted (SIGTERM): nothing half-written is left"
    assert list((tmp_path / "out").iterdir()) == []


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_the_next_solve_removes_a_killed_writers_temporary_file(
    traj, result, tmp_path, monkeypatch
):
    out = tmp_path / "out"
    pid, code, _ = _view_stopped_mid_write(traj, out, signal.SIGKILL)
    assert code == -signal.SIGKILL
    (left,) = out.iterdir()  # SIGKILL runs no cleanup: the page's temp file, named by its pid
    assert left.name.startswith(f".gesture.html.{pid}.") and left.name.endswith(".tmp")
    assert _solve_as(monkeypatch, result, out).exit_code == 0
    assert [p.name for p in out.iterdir()] == ["trajectory.json"]
