"""Export to ROS 2 messages, CSV and BML: round trips, resampling, bad input, atomic writes."""

import copy
import csv
import math
import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import yaml

import optgesture
from optgesture.errors import TrajectoryFormatError, UnknownNameError
from optgesture.io import ros
from optgesture.io.bml import BML_NS, OPTGESTURE_NS, SYNC_POINTS
from optgesture.io.csv_table import HEADER_LINES
from optgesture.io.export import (
    EXPORT_FORMATS,
    export,
    goal_path,
    read_bml,
    read_csv,
    read_ros,
)
from optgesture.io.samples import Samples, resample, resample_times
from optgesture.io.trajectory import read_trajectory
from optgesture.pipeline.document import to_dict
from tests.utils import PROBLEMS, is_one_line

ARRAYS = ("positions", "velocities", "accelerations")
LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # PyYAML's pure-Python loader is slow


def _load(path):
    return yaml.load(path.read_text(), Loader=LOADER)  # a safe loader


@pytest.fixture(scope="module")
def result():
    return optgesture.solve(PROBLEMS / "pr2_box_outline.yaml")


@pytest.fixture(scope="module")
def traj_path(result, tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "trajectory.json"
    optgesture.write_trajectory(result, path)
    return path


@pytest.fixture
def doc(traj_path):
    return read_trajectory(traj_path)  # a fresh copy: tests may modify it


@pytest.fixture(scope="module")
def ros_path(traj_path):
    """The ROS export at the full rate (writing and parsing YAML take ~0.4 s a file)."""
    return export(read_trajectory(traj_path), "ros", traj_path.parent / "gesture.yaml")


@pytest.fixture(scope="module")
def ros_back(ros_path):
    return {"trajectory": read_ros(ros_path), "goal": read_ros(goal_path(ros_path))}


def _target_times(doc):
    return sorted({t["time"] for ee in doc["end_effectors"] for t in ee["targets"]})


def _tiny_doc(times, nv=2):
    """A minimal valid trajectory document with the given sample times.

    Its robot has no URDF to re-check it against: export it with ``allow_unverified=True``.
    """
    t = np.asarray(times, dtype=float)
    q = np.column_stack([np.sin(t + j) for j in range(nv)])
    return {
        "format": "optgesture.trajectory",
        "version": 2,
        "verified": True,
        "joint_names": [f"j{j}" for j in range(nv)],
        "robot": {"name": "tiny", "base_frame": "base"},
        "times": t,
        "positions": q,
        "velocities": np.cos(t)[:, None] + 0 * q,
        "accelerations": -q,
    }


# --- csv ------------------------------------------------------------------------------------


def test_formats():
    assert EXPORT_FORMATS == ("ros", "csv", "bml")


def test_csv_round_trip_exact(doc, tmp_path):
    path = tmp_path / "traj.csv"
    assert export(doc, "csv", path) == path
    back = read_csv(path)
    assert back["joint_names"] == doc["joint_names"]
    np.testing.assert_array_equal(back["times"], doc["times"])
    for k in ARRAYS:
        np.testing.assert_array_equal(back[k], doc[k])


def test_csv_layout_and_numpy(doc, traj_path, tmp_path):
    """The header block names the robot, rate, joints, units and source; numpy reads it."""
    path = export(doc, "csv", tmp_path / "traj.csv", trajectory=traj_path)
    names = doc["joint_names"]
    lines = path.read_text().splitlines()
    comments = lines[: HEADER_LINES - 1]
    assert all(line.startswith("# ") for line in comments)
    assert "# robot: pr2" in comments and "# rate: 200 [Hz]" in comments
    assert f"# joints: {', '.join(names)}" in comments
    assert f"# source: {traj_path}" in comments
    continuous = [n for n, c in zip(names, doc["continuous"], strict=True) if c]
    assert f"# continuous: {', '.join(continuous)} (unwrapped: may exceed pi)" in comments
    assert lines[HEADER_LINES - 1] == ",".join(
        [
            "t [s]",
            *(f"{n} [rad]" for n in names),
            *(f"{n}_vel [rad/s]" for n in names),
            *(f"{n}_acc [rad/s^2]" for n in names),
        ]
    )
    assert len(lines) == HEADER_LINES + len(doc["times"])
    assert not any(s.startswith("#") for s in lines[HEADER_LINES - 1 :])
    table = np.loadtxt(path, delimiter=",", skiprows=HEADER_LINES)
    nv = len(names)
    np.testing.assert_array_equal(table[:, 0], doc["times"])
    np.testing.assert_array_equal(table[:, 1 : 1 + nv], doc["positions"])
    np.testing.assert_array_equal(table[:, 1 + nv : 1 + 2 * nv], doc["velocities"])
    np.testing.assert_array_equal(table[:, 1 + 2 * nv :], doc["accelerations"])
    back = read_csv(path)["meta"]
    assert back["robot"] == "pr2" and back["rate"] == "200 [Hz]"
    assert back["joints"].split(", ") == names


def test_csv_named_columns(doc, tmp_path):
    """With the header line as column names (as pandas.read_csv(comment="#") reads it)."""
    path = export(doc, "csv", tmp_path / "traj.csv", rate=20)
    rows = [r for r in path.read_text().splitlines() if not r.startswith("#")]
    table = list(csv.DictReader(rows))
    t = np.array([float(r["t [s]"]) for r in table])
    assert t[0] == 0.0 and t[-1] == doc["times"][-1] and np.allclose(np.diff(t)[:-1], 0.05)
    assert "# rate: 20 [Hz]" in path.read_text().splitlines()
    j = doc["joint_names"][3]
    q = np.array([float(r[f"{j} [rad]"]) for r in table])
    v = np.array([float(r[f"{j}_vel [rad/s]"]) for r in table])
    col = doc["joint_names"].index(j)
    assert np.max(np.abs(q - np.interp(t, doc["times"], doc["positions"][:, col]))) < 1e-3
    assert np.max(np.abs(v - np.interp(t, doc["times"], doc["velocities"][:, col]))) < 1e-2


def test_list_document_same_output(result, doc, tmp_path):
    """A document from to_dict (lists) exports like one from read_trajectory (arrays)."""
    a = export(doc, "csv", tmp_path / "a.csv")
    b = export(to_dict(result), "csv", tmp_path / "b.csv")
    assert a.read_bytes() == b.read_bytes()


def test_joint_subset(doc, tmp_path):
    left = [n for n in doc["joint_names"] if n.startswith("l_")]
    back = read_csv(export(doc, "csv", tmp_path / "left.csv", joints=left))
    assert back["joint_names"] == left
    idx = [doc["joint_names"].index(n) for n in left]
    np.testing.assert_array_equal(back["positions"], doc["positions"][:, idx])
    with pytest.raises(UnknownNameError, match="unknown joint 'elbow'"):
        export(doc, "ros", tmp_path / "x.yaml", joints=["elbow"])


# --- ros ------------------------------------------------------------------------------------


def test_ros_round_trip(doc, ros_path, ros_back):
    assert ros_path.name == "gesture.yaml"
    for back in ros_back.values():
        assert back["joint_names"] == doc["joint_names"]
        assert back["frame_id"] == "base_footprint"
        assert np.max(np.abs(back["times"] - doc["times"])) <= 1e-9
        for k in ARRAYS:
            np.testing.assert_array_equal(back[k], doc[k])
    assert ros_back["goal"]["goal_time_tolerance"] == pytest.approx(0.2)
    assert "goal_time_tolerance" not in ros_back["trajectory"]


def test_ros_message_shape(doc, ros_path):
    path = ros_path
    assert goal_path(path) == path.parent / "gesture_goal.yaml"
    msg = _load(path)
    assert list(msg) == ["header", "joint_names", "points"]
    assert msg["header"] == {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": "base_footprint"}
    assert len(msg["points"]) == len(doc["times"])
    for p in msg["points"]:
        assert list(p) == [*ARRAYS, "effort", "time_from_start"]
        assert p["effort"] == []
        d = p["time_from_start"]
        assert set(d) == {"sec", "nanosec"} and 0 <= d["nanosec"] < 1_000_000_000
    assert path.read_text().startswith("# trajectory_msgs/JointTrajectory, ROS 2\n")
    goal_text = goal_path(path).read_text()
    assert goal_text.startswith("# control_msgs/FollowJointTrajectory goal, ROS 2\n")
    goal = _load(goal_path(path))  # one YAML document, as `ros2 action send_goal` reads it
    assert list(goal) == ["trajectory", "path_tolerance", "goal_tolerance", "goal_time_tolerance"]
    assert goal["trajectory"] == msg
    assert goal["path_tolerance"] == goal["goal_tolerance"] == []
    assert goal["goal_time_tolerance"] == {"sec": 0, "nanosec": 200_000_000}
    assert "&id" not in goal_text and "*id" not in goal_text  # no YAML aliases


def test_ros_rate(doc, tmp_path):
    path = export(doc, "ros", tmp_path / "slow.yaml", rate=50)
    back = read_ros(path)
    t, t_end = back["times"], doc["times"][-1]
    assert len(t) == math.ceil(t_end * 50 - 1e-6) + 1
    assert t[0] == 0.0 and abs(t[-1] - t_end) <= 1e-9
    steps = np.diff(t)
    np.testing.assert_allclose(steps[:-1], 0.02, atol=2e-9)
    assert 0 < steps[-1] <= 0.02 + 1e-9
    for k in ARRAYS:  # the end samples are the stored ones
        np.testing.assert_array_equal(back[k][[0, -1]], doc[k][[0, -1]])
    for j in range(len(doc["joint_names"])):
        original = np.interp(t, doc["times"], doc["positions"][:, j])
        assert np.max(np.abs(back["positions"][:, j] - original)) < 1e-3
    assert read_ros(goal_path(path))["times"].shape == t.shape


def test_resample_hermite_accuracy():
    t = np.linspace(0.0, 2.0, 201)
    s = Samples(["a"], [False], t, np.sin(t)[:, None], np.cos(t)[:, None], -np.sin(t)[:, None])
    r = resample(s, 33.0)
    assert r.times[-1] == 2.0 and len(r.times) == 67
    np.testing.assert_allclose(r.positions[:, 0], np.sin(r.times), atol=1e-9)
    np.testing.assert_allclose(r.velocities[:, 0], np.cos(r.times), atol=1e-6)
    np.testing.assert_allclose(r.accelerations[:, 0], -np.sin(r.times), atol=1e-6)


def test_resample_times_end_exact():
    np.testing.assert_array_equal(resample_times(0.0, 1.0, 4.0), [0, 0.25, 0.5, 0.75, 1.0])
    np.testing.assert_allclose(resample_times(0.0, 1.1, 4.0), [0, 0.25, 0.5, 0.75, 1.0, 1.1])
    assert resample_times(0.0, 0.3, 10.0)[-1] == 0.3  # 3 * 0.1 != 0.3 in floating point
    assert len(resample_times(0.0, 0.3, 10.0)) == 4


@pytest.mark.parametrize("rate", [0, -1.0, float("nan"), float("inf"), "fast"])
def test_bad_rate(doc, tmp_path, rate):
    with pytest.raises(ValueError, match="rate"):
        export(doc, "csv", tmp_path / "x.csv", rate=rate)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("t", "sec", "nanosec"),
    [
        (0.0, 0, 0),
        (1.5, 1, 500_000_000),
        (0.9999999999, 1, 0),  # rounds to 1e9 ns: carried
        (2.9999999996, 3, 0),
        (2.0000000004, 2, 0),
        (0.0000000006, 0, 1),
        (4.999999999, 4, 999_999_999),
    ],
)
def test_duration_carry(t, sec, nanosec):
    assert ros.duration(t) == {"sec": sec, "nanosec": nanosec}


def test_duration_random():
    rng = np.random.default_rng(1)
    for t in rng.uniform(0, 100, 2000).tolist() + [k - 1e-10 for k in range(1, 50)]:
        d = ros.duration(t)
        assert 0 <= d["nanosec"] < 1_000_000_000
        assert abs(ros.seconds(d) - t) <= 0.5e-9 + 1e-13 * t


def test_carry_in_exported_file(tmp_path):
    tiny = _tiny_doc([0.0, 0.9999999999, 2.0])
    path = export(tiny, "ros", tmp_path / "carry.yaml", allow_unverified=True)
    stamps = [p["time_from_start"] for p in _load(path)["points"]]
    assert stamps == [{"sec": 0, "nanosec": 0}, {"sec": 1, "nanosec": 0}, {"sec": 2, "nanosec": 0}]


def test_large_goal_warns(tmp_path, caplog, monkeypatch):
    """A goal too long for one command-line argument (128 KiB on Linux) is worth a warning."""
    tiny = _tiny_doc(np.linspace(0, 1, 11))
    export(tiny, "ros", tmp_path / "small.yaml", allow_unverified=True)
    assert not any(r.levelname == "WARNING" for r in caplog.records)
    monkeypatch.setattr(ros, "ARG_MAX_STRLEN", 1024)
    export(tiny, "ros", tmp_path / "large.yaml", allow_unverified=True)
    assert any("command-line argument" in r.getMessage() for r in caplog.records)


# --- bml ------------------------------------------------------------------------------------


def test_bml(doc, traj_path, tmp_path):
    path = export(doc, "bml", tmp_path / "gesture.bml", trajectory=traj_path)
    root = ET.parse(path).getroot()
    assert root.tag == f"{{{BML_NS}}}bml" and root.get("characterId") == "pr2"
    gestures = root.findall(f"{{{BML_NS}}}gesture")
    assert len(gestures) == 1 and gestures[0].get("lexeme") == doc["name"]
    assert gestures[0].get("mode") == "BOTH_HANDS"
    names = ["start", "ready", "strokeStart", "stroke", "strokeEnd", "relax", "end"]
    assert [a for a in gestures[0].attrib if a in names] == names  # as BML 1.0 spells them
    assert not any("_" in a for a in gestures[0].attrib if not a.startswith("{"))
    ref = gestures[0].get(f"{{{OPTGESTURE_NS}}}trajectory")
    assert (path.parent / ref).resolve() == traj_path.resolve()
    back = read_bml(path)
    points = back["sync_points"]
    assert list(points) == list(SYNC_POINTS)
    values = list(points.values())
    assert all(a <= b for a, b in zip(values, values[1:], strict=False))
    targets = _target_times(doc)
    assert points["start"] == 0.0
    assert points["end"] == doc["times"][-1]
    assert points["ready"] == points["stroke_start"] == targets[0]
    assert points["stroke"] == targets[len(targets) // 2]
    assert points["stroke_end"] == points["relax"] == targets[-1]
    assert back["trajectory"] == ref


def test_bml_without_reference(doc, tmp_path):
    assert read_bml(export(doc, "bml", tmp_path / "g.bml"))["trajectory"] is None


def test_bml_timing_sync_points(doc, tmp_path):
    end = float(doc["times"][-1])
    given = {"ready": 0.1, "stroke_start": 0.2, "stroke": 0.5, "stroke_end": 1.0, "end": end}
    doc["timing"]["sync_points"] = given
    points = read_bml(export(doc, "bml", tmp_path / "g.bml"))["sync_points"]
    assert {k: points[k] for k in given} == given
    assert points["start"] == 0.0 and points["relax"] == _target_times(doc)[-1]  # defaults


@pytest.mark.parametrize(
    ("sync", "mentions"),
    [({"apex": 1.0}, "unknown sync point 'apex'"), ({"stroke": -1.0}, "not in order")],
)
def test_bml_bad_sync_points(doc, tmp_path, sync, mentions):
    doc["timing"]["sync_points"] = sync
    with pytest.raises(TrajectoryFormatError, match=mentions) as info:
        export(doc, "bml", tmp_path / "g.bml")
    assert is_one_line(str(info.value))
    assert list(tmp_path.iterdir()) == []


def test_bml_needs_targets(doc, tmp_path):
    del doc["end_effectors"]
    with pytest.raises(TrajectoryFormatError, match="targets"):
        export(doc, "bml", tmp_path / "g.bml")


# --- bad input ------------------------------------------------------------------------------


def test_unknown_format(doc, tmp_path):
    with pytest.raises(UnknownNameError) as info:
        export(doc, "urdf", tmp_path / "x")
    msg = str(info.value)
    assert is_one_line(msg) and "'urdf'" in msg
    assert all(f in msg for f in EXPORT_FORMATS)


def _missing(d):
    del d["positions"]


def _transposed(d):
    d["velocities"] = d["velocities"].T


def _backwards(d):
    d["times"] = d["times"][::-1].copy()


def _nan(d):
    d["accelerations"][3, 2] = np.nan


@pytest.mark.parametrize(
    ("edit", "mentions"),
    [
        (_missing, "missing keys"),
        (lambda d: d.update(format="other.format"), "not an optgesture.trajectory"),
        (lambda d: d.update(version=1), "version 1"),
        (_transposed, "velocities has shape"),
        (_backwards, "increase strictly"),
        (_nan, "non-finite"),
        (lambda d: d.update(joint_names="l_elbow"), "joint_names"),
    ],
)
@pytest.mark.parametrize("fmt", EXPORT_FORMATS)
def test_bad_document(doc, tmp_path, fmt, edit, mentions):
    edit(doc)
    with pytest.raises(TrajectoryFormatError, match=mentions) as info:
        export(doc, fmt, tmp_path / "out")
    assert is_one_line(str(info.value))
    assert list(tmp_path.iterdir()) == []


def test_not_a_document(tmp_path):
    with pytest.raises(TrajectoryFormatError, match="expected a mapping"):
        export([1, 2], "csv", tmp_path / "x.csv")


def _written(doc, fmt, folder):
    """An export (ros at 20 Hz, to be quick)."""
    name = {"ros": "t.yaml", "csv": "t.csv", "bml": "t.bml"}[fmt]
    return export(doc, fmt, folder / name, trajectory="trajectory.json", rate=20)


READERS = {"ros": read_ros, "csv": read_csv, "bml": read_bml}
CSV_HEADER = "t [s],a [rad],a_vel [rad/s],a_acc [rad/s^2]"


@pytest.mark.parametrize("fraction", [0.3, 0.97])
@pytest.mark.parametrize("fmt", ["csv", "ros", "goal", "bml"])
def test_read_truncated(doc, tmp_path, fmt, fraction):
    path = _written(doc, "ros" if fmt == "goal" else fmt, tmp_path)
    path = goal_path(path) if fmt == "goal" else path
    text = path.read_text()
    cut = int(len(text) * fraction)
    while fmt == "csv" and text[cut - 1] == "\n":  # cut at a line end: a valid, shorter CSV
        cut -= 1
    path.write_text(text[:cut])
    with pytest.raises(TrajectoryFormatError) as info:
        READERS["ros" if fmt == "goal" else fmt](path)
    msg = str(info.value)
    assert is_one_line(msg) and msg.startswith(f"{path}: ")


def test_ros_truncated_between_points(doc, tmp_path):
    """A YAML file cut between two points is valid YAML: the end marker tells it apart."""
    path = _written(doc, "ros", tmp_path)
    text = path.read_text()
    path.write_text(text[: text.rindex("\n- positions") + 1])
    assert len(_load(path)["points"]) == len(_load(goal_path(path))["trajectory"]["points"]) - 1
    with pytest.raises(TrajectoryFormatError, match="truncated"):
        read_ros(path)


@pytest.mark.parametrize(("fmt", "cut"), [("csv", 1), ("ros", 4), ("bml", 1)])
def test_read_end_missing(doc, tmp_path, fmt, cut):
    """The final newline of a CSV, the end marker of a YAML file: cut, the file is truncated."""
    path = _written(doc, fmt, tmp_path)
    path.write_bytes(path.read_bytes()[:-cut])
    if fmt == "bml":  # the closing tag is complete: a final newline is optional in XML
        assert read_bml(path)["sync_points"]["end"] == doc["times"][-1]
        return
    assert _load(path) if fmt == "ros" else True  # still valid YAML
    with pytest.raises(TrajectoryFormatError, match="truncated"):
        READERS[fmt](path)


@pytest.mark.parametrize(
    ("fmt", "text", "mentions"),
    [
        ("csv", "", "empty file"),
        ("csv", "t,a,a_vel,a_acc\n0,1,2,3\n", "header"),
        ("csv", "time,a,a_vel,a_acc\n0,1,2,3\n", "line 1: header"),  # the unit-less layout
        ("csv", f"# a\n{CSV_HEADER}\n0,1,2\n", "line 3: 3 columns"),
        ("csv", f"{CSV_HEADER}\n0,1,2,x\n", "line 2: a value is not a number"),
        ("csv", f"# a\n# b\n{CSV_HEADER}\n0,1,2,3\n0,1,2,3\n", "line 5: time does not"),
        ("csv", f"{CSV_HEADER}\n", "no samples"),
        ("csv", "# only\n# comments\n", "no header line"),
        ("ros", "- 1\n- 2\n...\n", "not a JointTrajectory"),
        ("ros", "joint_names: [a]\npoints: [{positions: [1]}]\n...\n", "points\\[0\\].velocities"),
        ("ros", "joint_names: [a]\npoints: [\n...\n", "not valid YAML"),
        ("ros", "joint_names: [a]\npoints: [\n", "truncated"),
        ("bml", "<bml/>", "not a BML 1.0 block"),
        ("bml", f'<bml xmlns="{BML_NS}"><gesture id="g" start="0"/></bml>', "no ready"),
        ("bml", f'<bml xmlns="{BML_NS}"><gesture', "not valid XML"),
    ],
)
def test_read_malformed(tmp_path, fmt, text, mentions):
    path = tmp_path / f"bad.{fmt}"
    path.write_text(text)
    with pytest.raises(TrajectoryFormatError, match=mentions) as info:
        READERS[fmt](path)
    assert is_one_line(str(info.value)) and str(info.value).startswith(f"{path}: ")


@pytest.mark.parametrize("fmt", ["csv", "ros", "bml"])
def test_read_missing_file(tmp_path, fmt):
    with pytest.raises(TrajectoryFormatError, match="file not found"):
        READERS[fmt](tmp_path / "nope")


# --- atomic writes --------------------------------------------------------------------------


@pytest.mark.parametrize("fail_at", [1, 2])
@pytest.mark.parametrize("fmt", EXPORT_FORMATS)
def test_atomic_failure_leaves_nothing(doc, tmp_path, monkeypatch, fmt, fail_at):
    calls = []
    real_replace = os.replace

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == fail_at:
            raise OSError("disk full")
        real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    if fail_at == 2 and fmt != "ros":  # one file only: nothing fails
        _written(doc, fmt, tmp_path)
        assert len(calls) == 1
        return
    with pytest.raises(OSError, match="disk full"):
        _written(doc, fmt, tmp_path)
    assert list(tmp_path.iterdir()) == []  # no temporary file, no goal without its trajectory


def test_atomic_failure_keeps_old_file(doc, tmp_path, monkeypatch):
    path = tmp_path / "t.csv"
    path.write_text("old\n")

    def replace(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError):
        export(doc, "csv", path)
    assert path.read_text() == "old\n" and list(tmp_path.iterdir()) == [path]


def test_document_not_modified(doc, tmp_path):
    before = copy.deepcopy(doc)
    for fmt in EXPORT_FORMATS:
        _written(doc, fmt, tmp_path)
    for k in ("times", *ARRAYS):
        np.testing.assert_array_equal(doc[k], before[k])


@pytest.mark.parametrize("fmt", ["ros", "csv", "bml"])
def test_an_unverified_trajectory_is_refused_unless_allowed(fmt, tmp_path):
    from optgesture.errors import VerificationError

    doc = dict(_tiny_doc(np.linspace(0, 1, 11)))
    doc["verified"] = False
    doc["verification"] = {
        "passed": False,
        "checks": [
            {"name": "finite", "passed": True},
            {"name": "collisions", "passed": False},
            {"name": "stroke_duration", "passed": False},
        ],
    }
    target = tmp_path / f"gesture.{fmt}"
    with pytest.raises(VerificationError, match=r"\(failed: collisions, stroke_duration\)") as info:
        export(doc, fmt, target)
    assert info.value.report == ["collisions", "stroke_duration"]
    assert list(tmp_path.iterdir()) == []  # nothing written, not even a goal
    if fmt != "bml":  # (the tiny document has no targets to place BML's sync points at)
        assert export(doc, fmt, target, allow_unverified=True) == target
    del doc["verified"]  # a document that does not say: not verified either
    with pytest.raises(VerificationError):
        export(doc, fmt, tmp_path / "again")
