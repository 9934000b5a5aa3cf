"""The trajectory file: written atomically, read back with validation, deterministic."""

import json
import math
import os
import stat
import subprocess
import sys

import numpy as np
import pytest

import optgesture
from optgesture import atomic
from optgesture.atomic import write_atomic
from optgesture.errors import TrajectoryFormatError
from optgesture.io.trajectory import FORMAT, VERSION, read_trajectory
from optgesture.pipeline.document import to_dict, write_trajectory
from optgesture.spec import spec_from_dict
from tests.utils import PROBLEMS, is_one_line

REFERENCE = PROBLEMS / "pr2_ball.yaml"


@pytest.fixture(scope="module")
def result():
    return optgesture.solve(REFERENCE)


@pytest.fixture(scope="module")
def written(result, tmp_path_factory):
    path = tmp_path_factory.mktemp("io") / "trajectory.json"
    assert write_trajectory(result, path) == path
    return path


@pytest.fixture
def umask():
    """Set the process umask for one test and restore it."""
    old = os.umask(0o022)
    yield lambda mask: os.umask(mask)
    os.umask(old)


def _no_constants(name):
    raise AssertionError(f"non-finite number {name} in the trajectory file")


# --- round trip -----------------------------------------------------------------------------


def test_round_trip_arrays(result, written):
    doc = read_trajectory(written)
    tm = result.timed
    assert isinstance(doc["times"], np.ndarray) and doc["times"].shape == tm.times.shape
    np.testing.assert_array_equal(doc["times"], tm.times)
    np.testing.assert_array_equal(doc["positions"], tm.positions)
    np.testing.assert_array_equal(doc["velocities"], tm.velocities)
    np.testing.assert_array_equal(doc["accelerations"], tm.accelerations)
    assert doc["positions"].shape == (len(tm.times), result.robot.nv)


def test_round_trip_fields(result, written):
    doc = read_trajectory(written)
    assert (doc["format"], doc["version"]) == (FORMAT, VERSION) == ("optgesture.trajectory", 2)
    assert doc["name"] == "pr2_ball"
    assert doc["generator"] == f"optgesture {optgesture.__version__}"
    assert doc["verified"] is result.verified
    assert doc["verification"]["passed"] is result.report.passed
    assert doc["joint_names"] == list(result.robot.joint_names)
    assert len(doc["continuous"]) == len(doc["joint_names"])
    assert doc["robot"]["name"] == "pr2"
    assert doc["robot"]["base_frame"] == "base_footprint"
    assert [e["name"] for e in doc["end_effectors"]] == ["left", "right"]
    for e, ee in enumerate(doc["end_effectors"]):
        assert len(ee["targets"]) == result.goals.n_tuples
        for m, t in enumerate(ee["targets"]):
            assert t["tuple"] == m
            assert t["sample"] == int(result.goals.indices[m, e])
            np.testing.assert_array_equal(t["position"], result.goals.positions[m, e])
            assert np.asarray(t["rotation"]).shape == (3, 3)
            assert 0.0 <= t["time"] <= doc["times"][-1]
    assert np.asarray(doc["object"]["T_base_object"]).shape == (4, 4)
    assert doc["object"]["source"] == "primitive:sphere"
    assert doc["timing"]["rate"] == 200.0
    assert doc["timing"]["duration"] == pytest.approx(doc["times"][-1])
    # wall-clock figures only (they differ from run to run; see the determinism test)
    assert "solve_time" in doc["run"]
    assert all(isinstance(v, int | float) and v >= 0 for v in doc["run"].values())
    assert not set(doc["run"]) & set(doc["solver"])
    # the resolved spec, every default filled in, loads back to the same spec
    assert spec_from_dict(doc["spec"]).spec == result.loaded.spec


def test_file_is_strict_json(result, written):
    text = written.read_text(encoding="utf-8")
    assert text.endswith("\n")
    doc = json.loads(text, parse_constant=_no_constants)  # NaN / Infinity would raise
    assert doc == to_dict(result)  # to_dict is JSON-ready already

    def walk(x):
        if isinstance(x, dict):
            assert all(isinstance(k, str) for k in x)
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
        else:
            assert x is None or isinstance(x, bool | int | float | str), type(x)
            if isinstance(x, float):
                assert math.isfinite(x)

    walk(doc)


def test_written_file_is_atomic_and_alone(written):
    names = sorted(p.name for p in written.parent.iterdir())
    assert names == ["trajectory.json"]


# --- reading bad files ----------------------------------------------------------------------


def _doc(written) -> dict:
    return json.loads(written.read_text())


def _expect_format_error(path, *mentions) -> str:
    with pytest.raises(TrajectoryFormatError) as info:
        read_trajectory(path)
    msg = str(info.value)
    assert is_one_line(msg), msg
    assert msg.startswith(f"{path}: ")
    for text in mentions:
        assert text in msg, f"{text!r} not in {msg!r}"
    return msg


def _transposed(doc):
    doc["positions"] = np.asarray(doc["positions"]).T.tolist()


def _missing_joint(doc):
    doc["joint_names"] = doc["joint_names"][:-1]


def _extra_column(doc):
    doc["velocities"] = [row + [0.0] for row in doc["velocities"]]


def _short_rows(doc):
    doc["accelerations"] = doc["accelerations"][:-1]


def _ragged(doc):
    doc["positions"][3] = doc["positions"][3][:-1]


@pytest.mark.parametrize(
    "change, mentions",
    [
        (lambda d: d.update(format="something.else"), ("not an optgesture.trajectory file",)),
        (lambda d: d.pop("format"), ("not an optgesture.trajectory file",)),
        (lambda d: d.update(version=3), ("version 3", "versions 1 to 2")),
        (lambda d: d.update(version=1.0), ("version 1.0",)),
        (lambda d: d.update(version="1"), ("version '1'",)),
        (lambda d: d.pop("times"), ("missing keys", "times")),
        (lambda d: d.pop("robot"), ("missing keys", "robot")),
        (lambda d: d.pop("positions"), ("missing keys", "positions")),
        (_missing_joint, ("positions", "13 joint_names")),
        (_extra_column, ("velocities",)),
        (_short_rows, ("accelerations",)),
        (_transposed, ("positions", "[14, ")),
        (_ragged, ("positions",)),
        (lambda d: d.update(times=[]), ("times",)),
        (lambda d: d.update(times=[[0.0, 0.1]]), ("times",)),
        (lambda d: d.update(times="soon"), ("times",)),
        (lambda d: d.update(joint_names="l_shoulder_pan_joint"), ("joint_names",)),
        (lambda d: d.update(robot="pr2"), ("robot",)),
        (lambda d: d.update(verification=[]), ("verification",)),
    ],
    ids=[
        "other_format",
        "no_format",
        "other_version",
        "version_float",
        "version_string",
        "no_times",
        "no_robot",
        "no_positions",
        "fewer_joint_names",
        "extra_column",
        "short_rows",
        "transposed",
        "ragged",
        "empty_times",
        "times_2d",
        "times_string",
        "joint_names_string",
        "robot_string",
        "verification_list",
    ],
)
def test_read_inconsistent_documents(tmp_path, written, change, mentions):
    doc = _doc(written)
    change(doc)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    _expect_format_error(path, *mentions)


def test_read_truncated_file(tmp_path, written):
    text = written.read_text()
    path = tmp_path / "cut.json"
    path.write_text(text[: len(text) // 2])
    _expect_format_error(path, "not valid JSON", "truncated")


@pytest.mark.parametrize(
    "content, mentions",
    [
        ("hello\n", ("not valid JSON",)),
        ("", ("not valid JSON",)),
        ("[1, 2, 3]\n", ("not an optgesture.trajectory file", "list")),
        ('"optgesture.trajectory"\n', ("not an optgesture.trajectory file",)),
    ],
)
def test_read_not_a_trajectory(tmp_path, content, mentions):
    path = tmp_path / "other.json"
    path.write_text(content)
    _expect_format_error(path, *mentions)


def test_read_binary_and_missing(tmp_path):
    path = tmp_path / "binary.json"
    path.write_bytes(b"\xff\xfe\x00garbage")
    _expect_format_error(path, "cannot read")
    _expect_format_error(tmp_path / "none.json", "not found")


# --- atomic writes --------------------------------------------------------------------------


def _fail(*args, **kwargs):
    raise OSError(28, "No space left on device")


def test_failed_replace_keeps_old_file(tmp_path, monkeypatch):
    path = tmp_path / "out.json"
    path.write_text("old content\n")
    monkeypatch.setattr(atomic.os, "replace", _fail)
    with pytest.raises(OSError):
        write_atomic(path, "new content\n")
    assert path.read_text() == "old content\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_failed_write_keeps_old_trajectory(tmp_path, monkeypatch, result):
    path = tmp_path / "trajectory.json"
    path.write_text("old content\n")
    monkeypatch.setattr(atomic.os, "fsync", _fail)  # fails after the data went to the temp file
    with pytest.raises(OSError):
        write_trajectory(result, path)
    assert path.read_text() == "old content\n"
    assert [p.name for p in tmp_path.iterdir()] == ["trajectory.json"]


def test_failed_first_write_leaves_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(atomic.os, "replace", _fail)
    with pytest.raises(OSError):
        write_atomic(tmp_path / "new.json", b"data")
    assert list(tmp_path.iterdir()) == []


def test_interrupted_write_leaves_nothing(tmp_path, monkeypatch):
    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic.os, "replace", interrupt)
    with pytest.raises(KeyboardInterrupt):
        write_atomic(tmp_path / "new.json", "data")
    assert list(tmp_path.iterdir()) == []


def _dead_pid() -> int:
    proc = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        text=True,
        capture_output=True,
        check=True,
    )
    return int(proc.stdout)


def test_temp_files_of_dead_processes_are_removed_by_the_next_write(tmp_path):
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        dead = f".trajectory.json.{_dead_pid()}.abcd_123.tmp"
        alive = f".trajectory.json.{live.pid}.abcd_123.tmp"  # another process writing now
        mine = f".knots.json.{os.getpid()}.abcd_123.tmp"
        other = ".notes.tmp"  # not named as ours
        for name in (dead, alive, mine, other):
            (tmp_path / name).write_text("partial")
        write_atomic(tmp_path / "trajectory.json", "{}\n")
        left = sorted(p.name for p in tmp_path.iterdir())
        assert left == sorted([alive, mine, other, "trajectory.json"])
        assert [p.name for p in atomic.remove_stale_temps(tmp_path)] == []
    finally:
        live.kill()
        live.wait()
    assert [p.name for p in atomic.remove_stale_temps(tmp_path)] == [alive]


def test_temp_file_is_named_by_the_writing_process(tmp_path, monkeypatch):
    seen = []
    real = os.replace

    def look(src, dst):
        seen.append(os.path.basename(src))
        return real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", look)
    write_atomic(tmp_path / "page.html", "x")
    (name,) = seen
    m = atomic.TEMP_NAME.match(name)
    assert m is not None and (m["name"], int(m["pid"])) == ("page.html", os.getpid())


def test_atomic_write_replaces_and_returns_path(tmp_path):
    path = tmp_path / "f.txt"
    assert write_atomic(path, "one\n") == path
    assert write_atomic(str(path), "two ü\n") == path
    assert path.read_text(encoding="utf-8") == "two ü\n"
    write_atomic(path, b"\x00\x01")
    assert path.read_bytes() == b"\x00\x01"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)])
def test_file_mode_respects_umask(tmp_path, umask, mask, mode):
    umask(mask)
    path = write_atomic(tmp_path / "f.json", "{}\n")
    assert stat.S_IMODE(path.stat().st_mode) == mode
    assert os.umask(mask) == mask  # the umask itself is left as it was


def test_trajectory_file_mode_is_not_private(written):
    # written under the test run's umask, usually 022; mkstemp alone would give 0600
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(written.stat().st_mode) == 0o666 & ~mask


# --- determinism ----------------------------------------------------------------------------


def test_two_solves_give_the_same_document(result):
    again = optgesture.solve(REFERENCE)
    a, b = to_dict(result), to_dict(again)
    run_a, run_b = a.pop("run"), b.pop("run")
    assert set(run_a) == set(run_b)
    assert a == b
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def test_sampled_rows_read_back_exactly():
    from optgesture.io.trajectory import _rows

    values = [[1e-05, -0.0, 5e-324, 1.7976931348623157e308], [0.1 + 0.2, None, 1e16, -2.5e-310]]
    text = _rows(values)
    assert text.count("\n") == 3  # one sample per line
    back = json.loads(text)
    assert back == values and math.copysign(1.0, back[0][1]) == -1.0
