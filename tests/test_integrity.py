"""Export re-checks a verified trajectory: its content hash, its URDF, the URDF's limits."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import optgesture
from optgesture.cli import app
from optgesture.errors import IntegrityError
from optgesture.io.export import EXPORT_FORMATS, export
from optgesture.io.integrity import content_hash
from optgesture.io.trajectory import read_trajectory
from optgesture.pipeline.document import to_dict
from tests.utils import DATA, is_one_line

FAST_BALL = DATA / "pr2_ball_fast.yaml"  # the quickstart problem, 8 goals at 100 Hz
ELBOW = "l_elbow_flex_joint"  # URDF limits [-2.32, 0] rad

runner = CliRunner()


@pytest.fixture(scope="module")
def result():
    result = optgesture.solve(FAST_BALL)
    assert result.verified
    return result


@pytest.fixture(scope="module")
def good(result, tmp_path_factory):
    return optgesture.write_trajectory(result, tmp_path_factory.mktemp("good") / "trajectory.json")


def _edited(src, dst, edit, rehash: bool = False):
    """``src`` with ``edit`` applied to its JSON; ``rehash``: its content hash computed anew,
    as someone who edits the file on purpose can."""
    doc = json.loads(src.read_text())
    edit(doc)
    if rehash:
        doc["verification"]["content_hash"] = content_hash(doc)
    dst.write_text(json.dumps(doc))
    return dst


def _shift_joint(doc, joint=ELBOW, by=3.0):
    j = doc["joint_names"].index(joint)
    for row in doc["positions"]:
        row[j] += by


def _export_cli(path, out):
    out.mkdir(exist_ok=True)
    return runner.invoke(app, ["export", str(path), "-f", "csv", "-o", str(out / "t.csv")])


def _refusal(res) -> str:
    assert res.exit_code == 1, res.output
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("refused: "), res.stderr
    return lines[0]


# --- the hash -------------------------------------------------------------------------------


def test_hash_written_and_the_same_on_lists_and_arrays(result, good):
    raw = json.loads(good.read_text())
    stored = raw["verification"]["content_hash"]
    assert stored.startswith("sha256:") and len(stored) == len("sha256:") + 64
    assert content_hash(raw) == stored == content_hash(read_trajectory(good))
    assert content_hash(to_dict(result)) == stored


@pytest.mark.parametrize(
    "edit",
    [
        lambda d: d["positions"][5].__setitem__(2, np.nextafter(d["positions"][5][2], 9.0)),
        lambda d: d["velocities"].pop(),
        lambda d: d.update(verified=False),
        lambda d: d["robot"]["locked"].update(torso_lift_joint=0.1),
        lambda d: d["robot"].update(urdf="example-robot-data:robots/other.urdf"),
        lambda d: d["end_effectors"][0]["targets"][0]["position"].__setitem__(0, 0.0),
    ],
    ids=["one_ulp", "one_sample_less", "verified_flag", "locked", "urdf", "target"],
)
def test_hash_changes_with_any_hashed_part(good, edit):
    doc = json.loads(good.read_text())
    before = content_hash(doc)
    edit(doc)
    assert content_hash(doc) != before


def test_hash_ignores_what_varies_from_run_to_run(good):
    doc = json.loads(good.read_text())
    before = content_hash(doc)
    doc["run"]["solve_time"] = 99.0
    assert content_hash(doc) == before


# --- export refuses a file that no longer matches -------------------------------------------


def test_a_joint_edited_by_3_rad_is_not_exported(good, tmp_path):
    """The issue's reproduction: +3 rad on one joint in the JSON, exported to CSV with exit 0."""
    bad = _edited(good, tmp_path / "trajectory.json", _shift_joint)
    line = _refusal(_export_cli(bad, tmp_path / "out"))
    assert "(failed: content_hash, position_limits)" in line
    assert f"{ELBOW} at " in line and "rad is outside its URDF limits [-2.321, 0] rad" in line
    assert "--allow-unverified" in line
    assert not list((tmp_path / "out").iterdir())
    with pytest.raises(IntegrityError) as info:  # the library refuses it too
        export(read_trajectory(bad), "csv", tmp_path / "out" / "lib.csv")
    assert info.value.report == ["content_hash", "position_limits"]
    assert is_one_line(str(info.value))
    assert not list((tmp_path / "out").iterdir())


def test_a_forged_hash_does_not_pass_the_limits(good, tmp_path):
    bad = _edited(good, tmp_path / "trajectory.json", _shift_joint, rehash=True)
    line = _refusal(_export_cli(bad, tmp_path / "out"))
    assert "(failed: position_limits)" in line
    assert not list((tmp_path / "out").iterdir())


def test_velocities_over_the_urdf_limits_are_refused(good, tmp_path):
    def faster(doc):
        j = doc["joint_names"].index("r_shoulder_pan_joint")  # URDF: 2.088 rad/s
        for row in doc["velocities"]:
            row[j] = 1.5 * row[j] + 2.2

    bad = _edited(good, tmp_path / "trajectory.json", faster, rehash=True)
    line = _refusal(_export_cli(bad, tmp_path / "out"))
    assert "(failed: velocity_limits)" in line and "r_shoulder_pan_joint" in line
    assert "of its URDF velocity limit 2.088 rad/s" in line


def test_an_edit_within_the_limits_breaks_the_hash(good, tmp_path):
    bad = _edited(good, tmp_path / "trajectory.json", lambda d: _shift_joint(d, by=-0.01))
    for fmt in EXPORT_FORMATS:
        with pytest.raises(IntegrityError) as info:
            export(read_trajectory(bad), fmt, tmp_path / f"t.{fmt}")
        assert info.value.report == ["content_hash"]
    assert [p.name for p in tmp_path.iterdir()] == ["trajectory.json"]
    line = _refusal(_export_cli(bad, tmp_path / "out"))
    assert "(failed: content_hash)" in line and "edited or corrupted" in line
    res = runner.invoke(
        app, ["export", str(bad), "-f", "csv", "-o", str(tmp_path / "x.csv"), "--allow-unverified"]
    )
    assert res.exit_code == 0, res.output  # for inspection


def test_verified_flipped_to_true_is_refused(good, tmp_path):
    """An unverified file (its hash written over verified: false) turned verified by hand."""

    def unverified(doc):
        doc["verified"] = False
        doc["verification"]["passed"] = False

    made = _edited(good, tmp_path / "unverified.json", unverified, rehash=True)
    forged = _edited(made, tmp_path / "trajectory.json", lambda d: d.update(verified=True))
    line = _refusal(_export_cli(forged, tmp_path / "out"))
    assert "(failed: content_hash)" in line


def test_a_joint_the_urdf_lacks_is_refused(good, tmp_path):
    def rename(doc):
        doc["joint_names"][0] = "no_such_joint"

    bad = _edited(good, tmp_path / "trajectory.json", rename, rehash=True)
    line = _refusal(_export_cli(bad, tmp_path / "out"))
    assert "(failed: joints)" in line and "no_such_joint" in line


def test_a_urdf_not_found_is_refused(good, tmp_path):
    def elsewhere(doc):
        doc["robot"]["urdf"] = "example-robot-data:robots/none/robot.urdf"

    bad = _edited(good, tmp_path / "trajectory.json", elsewhere, rehash=True)
    line = _refusal(_export_cli(bad, tmp_path / "out"))
    assert "(failed: urdf)" in line and "cannot be re-checked" in line
    assert "robots/none/robot.urdf" in line and "--allow-unverified" in line


def test_the_untouched_file_exports(good, tmp_path):
    res = _export_cli(good, tmp_path / "out")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out" / "t.csv").is_file()
