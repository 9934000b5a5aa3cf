"""``optgesture batch`` and ``optgesture tune``: exit codes, one-line errors, outputs."""

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from rich.console import Console
from typer.testing import CliRunner

from optgesture.batch import read_index
from optgesture.cli import app, common
from optgesture.spec.load import read_yaml
from tests.utils import PROBLEMS, ROOT, is_one_line, write_yaml

GRID = PROBLEMS / "sweeps" / "pr2_ball_grid.yaml"
ANSI = re.compile(r"\x1b\[[0-9;?]*[a-zA-Z]")


@pytest.fixture(scope="module", autouse=True)
def plain_consoles():
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(common, "out", Console(force_terminal=False, no_color=True, width=200))
        mp.setattr(common, "err", Console(stderr=True, force_terminal=False, no_color=True))
        yield


def invoke(*args):
    result = CliRunner().invoke(app, [str(a) for a in args])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output
    return result


def assert_bad_input(result, *mentions):
    assert result.exit_code == 2, result.output
    lines = [ln for ln in ANSI.sub("", result.stderr).splitlines() if ln.startswith("error: ")]
    assert len(lines) == 1 and is_one_line(lines[0]), result.stderr
    for text in mentions:
        assert text in lines[0], f"{text!r} not in {lines[0]!r}"


def test_dry_run_lists_the_grid_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    result = invoke("batch", GRID, "--dry-run", "-o", out)
    assert result.exit_code == 0, result.output
    names = [ln.split()[0] for ln in result.stdout.splitlines()[:-1]]
    assert len(names) == 12 and names[0] == "ball.size-0.26.duration-4.orientation-1"
    assert result.stdout.splitlines()[-1] == "12 problems"
    assert not out.exists()


def test_dry_run_names_the_anchors(tmp_path):
    result = invoke("batch", GRID, PROBLEMS / "pr2_box_outline.yaml", "--dry-run",
                    "--warm-start", "anchor", "-o", tmp_path / "out")  # fmt: skip
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()[:-1]
    first = "ball.size-0.26.duration-4.orientation-1"
    assert lines[0].startswith(f"{first} (anchor)")
    assert all(f"(from {first})" in ln for ln in lines[1:12])
    assert lines[12].startswith("pr2_box_outline (anchor)")


@pytest.mark.parametrize(
    "args, mentions",
    [
        (["nothing/*.yaml"], ["no file matches this pattern"]),
        ([str(GRID), "--max-problems", "5"], ["expands to 12 problems", "--max-problems = 5"]),
        ([str(PROBLEMS / "pr2_ball.yaml"), "--scheduler", "tcp://127.0.0.1:9",
          "--connect-timeout", "1"], ["cannot reach the Dask scheduler at tcp://127.0.0.1:9"]),
        ([str(PROBLEMS / "pr2_ball.yaml"), "--scheduler", "tcp://x:1", "--cluster", "local"],
         ["not both"]),
        ([str(PROBLEMS / "pr2_ball.yaml"), "--cluster", "slurm"], ["valid clusters are: local"]),
        ([str(GRID), "--warm-start", "nearest"],
         ["unknown warm start 'nearest'", "valid choices are: off, anchor"]),
    ],
)  # fmt: skip
def test_batch_bad_input(tmp_path, args, mentions):
    args = [a.replace("nothing/", f"{tmp_path}/nothing/") for a in args]
    assert_bad_input(invoke("batch", *args, "-o", tmp_path / "out"), *mentions)
    assert not list((tmp_path / "out").glob("*/row.json"))


def test_batch_into_an_unwritable_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = invoke("batch", PROBLEMS / "pr2_ball.yaml", "-o", blocker / "out")
    assert_bad_input(result, str(blocker / "out"), "not writable")


def test_sweep_with_an_empty_axis(tmp_path):
    path = write_yaml(
        tmp_path, f"sweep: {{base: {PROBLEMS / 'pr2_ball.yaml'}, grid: {{robot: []}}}}"
    )
    assert_bad_input(invoke("batch", path, "-o", tmp_path / "o"), "sweep.grid.robot", "nothing")


def test_batch_with_a_failing_problem_exits_1_and_lists_it(tmp_path):
    data = read_yaml(PROBLEMS / "pr2_ball.yaml")
    data["sampling"]["n"] = 8
    del data["name"]  # named after their files
    good = write_yaml(tmp_path, yaml.safe_dump(data), "good.yaml")
    data["optimization"]["max_iterations"] = 2
    data["degradation"] = {"enabled": False}
    bad = write_yaml(tmp_path, yaml.safe_dump(data), "bad.yaml")
    out = tmp_path / "out"
    result = invoke("batch", good, bad, "-o", out, "-j", "1")
    assert result.exit_code == 1, result.output
    assert "2 problems: 1 failed, 1 verified" in result.stdout
    assert "bad" in result.stdout and "Maximum_Iterations_Exceeded" in result.stdout
    index = read_index(out / "index.csv")
    assert [(r["name"], r["status"]) for r in index] == [("good", "verified"), ("bad", "failed")]


# --- full disks and folder locks -------------------------------------------------------------


@pytest.fixture(scope="module")
def ball():
    """A verified result of a small problem, which the tests below return from every solve."""
    import optgesture

    data = read_yaml(PROBLEMS / "pr2_ball.yaml")
    data["sampling"]["n"] = 8
    result = optgesture.solve(data)
    assert result.verified
    return result


def _sweep(folder, n):
    return write_yaml(
        folder,
        f"""
        sweep:
          base: {PROBLEMS / "pr2_ball.yaml"}
          name: d
          grid:
            sampling.n: {[8 + 2 * i for i in range(n)]}
        """,
        "sweep.yaml",
    )


def _solves_as(monkeypatch, result):
    import optgesture.pipeline

    monkeypatch.setattr(optgesture.pipeline, "solve", lambda loaded, initial=None: result)


@pytest.fixture
def tmpfs(tmp_path):
    """Mount a tmpfs (``mount(size)``; ``mount(size, remount=True)`` resizes it)."""
    folder = tmp_path / "disk"
    folder.mkdir()
    mounted = []

    def mount(size: str, remount: bool = False) -> Path:
        opts = f"remount,size={size}" if remount else f"size={size}"
        done = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(folder)],
            capture_output=True,
            text=True,
        )
        if done.returncode != 0:
            pytest.skip(f"mounting a tmpfs is not permitted here: {done.stderr.strip()}")
        mounted.append(folder)
        return folder

    if shutil.which("mount") is None or os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root and mount(8) (a CI runner may have neither)")
    yield mount
    if mounted:
        subprocess.run(["umount", str(folder)], check=False)


def test_a_batch_on_a_real_full_disk_stops_in_one_line_and_resumes(
    tmp_path, tmpfs, ball, monkeypatch
):
    from optgesture.pipeline.document import to_dict_text

    size = len(to_dict_text(ball).encode())
    disk = tmpfs(f"{int(1.6 * size) // 1024}k")  # room for one problem's files, not two
    out = disk / "runs"
    _solves_as(monkeypatch, ball)
    sweep = _sweep(tmp_path, 5)
    result = invoke("batch", sweep, "-o", out, "-j", "1")
    assert result.exit_code == 1, result.output
    lines = [ln for ln in ANSI.sub("", result.stderr).splitlines() if ln.startswith("error: ")]
    assert lines == [
        f"error: {out}: no space left on device; 1 of 5 problems written, "
        "run the batch again to resume"
    ], result.stderr
    index = read_index(out / "index.csv")  # the index still fits
    assert [r["status"] for r in index] == ["verified"] + ["write_failed"] * 3
    assert not list(out.rglob("*.tmp"))
    tmpfs("64m", remount=True)
    again = invoke("batch", sweep, "-o", out, "-j", "1")
    assert again.exit_code == 0, again.output
    assert "1 problems finished earlier: skipped" in again.stderr
    assert "ran 4 in" in again.stdout
    assert {r["status"] for r in read_index(out / "index.csv")} == {"verified"}


def test_a_second_batch_into_a_folder_is_refused_until_the_first_is_killed(
    tmp_path, ball, monkeypatch
):
    sweep = _sweep(tmp_path, 3)
    out = tmp_path / "out"
    env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR",)}
    env["PYTHONPATH"] = str(ROOT)
    cmd = [sys.executable, "-m", "optgesture", "batch", str(sweep), "-o", str(out), "-j", "1"]
    first = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        lock = out / ".optgesture.lock"
        deadline = time.time() + 120
        while time.time() < deadline and not (
            lock.is_file() and lock.read_text() == f"{first.pid}\n"
        ):
            time.sleep(0.05)
        second = invoke("batch", sweep, "-o", out, "-j", "1")
        assert_bad_input(second, str(out), f"another optgesture batch (pid {first.pid})")
        assert first.poll() is None  # it was running all along
    finally:
        first.kill()  # SIGKILL: nothing of it runs, the kernel releases its lock
        first.wait()
    _solves_as(monkeypatch, ball)
    third = invoke("batch", sweep, "-o", out, "-j", "1")
    assert third.exit_code == 0, third.output
    assert [r["status"] for r in read_index(out / "index.csv")] == ["verified"] * 3


def test_tune_writes_a_snippet_and_a_plot(tmp_path):
    data = read_yaml(PROBLEMS / "pr2_ball.yaml")
    data["sampling"]["n"] = 8
    spec = write_yaml(tmp_path, yaml.safe_dump(data), "s.yaml")
    snippet, plot = tmp_path / "best.yaml", tmp_path / "study.png"
    result = invoke(
        "tune", spec, "--trials", "2", "--param", "legibility=off", "--priority", "smoothness=2",
        "-o", snippet, "--plot", plot, "--storage", f"sqlite:///{tmp_path / 't.db'}",
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    best = yaml.safe_load(snippet.read_text())
    assert set(best["optimization"]["weights"]) == {
        "orientation",
        "velocity",
        "acceleration",
        "rest",
    }
    assert "legibility" not in best
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "args, mentions",
    [
        (["--param", "speed=1:2"], ["--param 'speed=1:2'", "orientation"]),
        (["--priority", "speed=1"], ["--priority 'speed=1'", "terms are: tracking"]),
        (["-o", "/no/such/folder/best.yaml"], ["its folder does not exist"]),
    ],
)
def test_tune_bad_input(args, mentions):
    result = invoke("tune", PROBLEMS / "pr2_ball.yaml", *args)
    assert_bad_input(result, *mentions)
    # the error alone: no progress bar is shown before the input is checked
    assert len(ANSI.sub("", result.stderr).strip().splitlines()) == 1, result.stderr
