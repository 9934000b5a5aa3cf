"""``optgesture robot check``: limits, geometry, workspaces and the proposed gesture space."""

import re

import numpy as np
import pytest
import yaml
from rich.console import Console
from typer.testing import CliRunner

from optgesture.cli import app, common
from optgesture.collision.robot_check import check_robot
from optgesture.nlp.ik import solve_ik
from optgesture.robot.config import ROBOTS_DIR
from optgesture.robot.workspace import _UNITS, _sides
from tests.utils import DATA, is_one_line, needs_icub

TALOS = DATA / "robots" / "talos.yaml"
ANSI = re.compile(r"\x1b\[[0-9;?]*[a-zA-Z]")


@pytest.fixture(scope="module")
def pr2_check():
    return check_robot("pr2", samples=60000)


def test_pr2_is_ready(pr2_check):
    assert pr2_check.passed, pr2_check.problems
    assert pr2_check.configured_reached
    assert pr2_check.geometry == "collision" and pr2_check.active_pairs > 100
    reasons = {why.split(":")[0] for _, _, why in pr2_check.excluded}
    # the pairs verification checks: none left out because random samples never met
    assert reasons <= {"adjacent", "reach", "config"} and "reach" in reasons
    assert (
        pr2_check.proposed is not None and pr2_check.proposed.size > 0.3
    )  # the configured one fits


def test_the_proposed_space_is_reached_by_inverse_kinematics(pr2_check):
    """Independent of the sampled grid: IK reaches the ball's points on each hand's side."""
    robot, gs = pr2_check.robot, pr2_check.proposed
    point, normal, side = _sides(robot)
    band = 0.5 * robot.config.min_effector_distance
    pts = gs.centre + 0.5 * gs.size * _UNITS
    s = (pts - point) @ normal
    rng = np.random.default_rng(0)
    left = pts[side[0] * s > band]
    right = pts[side[1] * s > band]
    k = 12
    goals = np.stack(
        [
            left[rng.choice(len(left), k, replace=False)],
            right[rng.choice(len(right), k, replace=False)],
        ],
        axis=1,
    )
    ik = solve_ik(robot, goals, None, max_iterations=200)
    assert ik.position_error.max() < 0.005, ik.position_error.max()


@needs_icub
def test_placeholder_velocity_limits_are_problems(tmp_path):
    data = yaml.safe_load((ROBOTS_DIR / "icub.yaml").read_text())
    del data["limits"]["velocity"]  # iCub's URDF says 50000 rad/s
    path = tmp_path / "icub_raw.yaml"
    path.write_text(yaml.safe_dump(data))
    res = check_robot(path, samples=20000)
    flagged = [p for p in res.problems if "placeholder" in p]
    assert len(flagged) == 14
    assert "set limits.velocity.l_shoulder_pitch [rad/s]" in flagged[0]
    assert not res.passed


@needs_icub
def test_placeholder_effort_limits_are_noted():
    res = check_robot("icub", samples=5000)  # its URDF says 50000 Nm
    (note,) = [n for n in res.notes if "placeholder effort limits" in n]
    assert "l_shoulder_pitch" in note and "set dynamics.effort_limits.<joint> [Nm]" in note


def test_a_rest_posture_over_the_effort_limits_is_a_problem(tmp_path):
    """A PR2 whose motors held its arms up against a 20 Nm shoulder lift could not hold its
    rest posture (25 Nm)."""
    data = yaml.safe_load((ROBOTS_DIR / "pr2.yaml").read_text())
    data["dynamics"] = {"gravity": "motors", "effort_limits": {"r_shoulder_lift_joint": 20}}
    path = tmp_path / "pr2_motors.yaml"
    path.write_text(yaml.safe_dump(data))
    res = check_robot(path, samples=5000)
    (problem,) = [p for p in res.problems if p.startswith("rest: holding")]
    assert "126% of r_shoulder_lift_joint's effort limit 20 (gravity on the motors" in problem
    assert not res.passed


def test_a_urdf_nobody_configured():
    """The README's walkthrough: Talos from example-robot-data with a first-guess config."""
    res = check_robot(TALOS, samples=40000)
    assert res.passed, res.problems
    assert res.proposed is not None and res.proposed.size > 0.3
    assert abs(res.proposed.centre[1]) < 1e-9  # on the sagittal plane


@pytest.fixture
def plain(monkeypatch):
    monkeypatch.setattr(common, "out", Console(force_terminal=False, no_color=True, width=200))
    monkeypatch.setattr(common, "err", Console(stderr=True, force_terminal=False, no_color=True))


def _invoke(*args):
    result = CliRunner().invoke(app, ["robot", "check", *map(str, args)])
    assert "Traceback" not in result.output
    return result


@needs_icub
def test_cli_exit_codes(plain, tmp_path):
    ok = _invoke("pr2", "--samples", "20000")
    assert ok.exit_code == 0, ok.output
    assert "ok: pr2 is ready to gesture" in ok.stdout
    assert "excluded collision pairs:" in ok.stdout and "proposed" in ok.stdout
    data = yaml.safe_load((ROBOTS_DIR / "icub.yaml").read_text())
    data["gesture_space"] = {"centre": [0.5, 0.0, 0.1], "size": 0.2}  # behind iCub
    bad = tmp_path / "icub_behind.yaml"
    bad.write_text(yaml.safe_dump(data))
    res = _invoke(bad, "--samples", "20000")
    assert res.exit_code == 1, res.output
    assert "problem: gesture_space (centre [0.5, 0.0, 0.1], size 0.2 m) is not reached" in (
        res.stdout
    )
    for args, words in [
        ([tmp_path / "none.yaml"], "robot config file not found"),
        (["no_such_robot"], "unknown robot 'no_such_robot'"),
    ]:
        res = _invoke(*args)
        assert res.exit_code == 2, res.output
        line = ANSI.sub("", res.stderr).strip()
        assert is_one_line(line) and line.startswith("error: ") and words in line, line
    data["end_effectors"][0]["frame"] = "l_palm"
    wrong = tmp_path / "icub_frame.yaml"
    wrong.write_text(yaml.safe_dump(data))
    res = _invoke(wrong)
    line = ANSI.sub("", res.stderr).strip()
    assert res.exit_code == 2 and "end_effectors[0].frame: unknown frame 'l_palm'" in line


TIAGO = DATA / "robots" / "tiago.yaml"


@pytest.fixture(scope="module")
def tiago():
    return check_robot(TIAGO, samples=20000)


def test_a_rest_posture_closer_than_the_margin_is_a_problem(tiago, tmp_path):
    (rest,) = [p for p in tiago.problems if p.startswith("rest:")]
    assert "hand_safety_box and base_link are 1.9 mm apart" in rest
    assert "under collision.margin = 10 mm" in rest
    data = yaml.safe_load(TIAGO.read_text())
    data["rest"]["arm_2_joint"] = 0.0  # the arm raised: 18.6 mm from the torso
    clear = tmp_path / "tiago_clear.yaml"
    clear.write_text(yaml.safe_dump(data))
    res = check_robot(clear, samples=20000)
    assert not [p for p in res.problems if p.startswith("rest:")], res.problems


def test_links_in_contact_by_construction_are_told_to_be_declared(tmp_path):
    """Verification checks every pair that may touch: the first arm link inside TIAGo's fixed
    column (in contact in every configuration) is a rest problem until the config declares it."""
    data = yaml.safe_load(TIAGO.read_text())
    del data["collision"]
    data["rest"]["arm_2_joint"] = 0.0  # clear of the base, as above
    first = tmp_path / "tiago_first.yaml"
    first.write_text(yaml.safe_dump(data))
    (rest,) = [p for p in check_robot(first, samples=2000).problems if p.startswith("rest:")]
    assert "arm_1_link and torso_fixed_column_link are" in rest and "into each other" in rest
    assert "add [arm_1_link, torso_fixed_column_link] to collision.disabled_pairs" in rest


def test_a_one_armed_robot_gestures_on_its_arm_side(tiago):
    robot, gs = tiago.robot, tiago.proposed
    assert robot.n_effectors == 1 and gs is not None and gs.size > 0.2
    hand = robot.effector_positions(robot.rest[None])[0, 0]
    point, normal, _ = _sides(robot)
    # on the plane through the hand at rest, to the voxel grid's rounding (1/40 of the extent)
    assert abs((gs.centre - hand) @ normal) < 0.5 * 1.6 / 40
    assert gs.centre[1] < -0.2  # the right arm's side, not the sagittal plane
    # independent of the sampled grid: IK reaches points of the proposed ball
    rng = np.random.default_rng(1)
    pts = gs.centre + 0.5 * gs.size * _UNITS[rng.choice(len(_UNITS), 12, replace=False)]
    ik = solve_ik(robot, pts[:, None, :], None, max_iterations=200)
    assert ik.position_error.max() < 0.005, ik.position_error.max()
    assert tiago.configured_reached


def test_a_one_armed_robot_is_told_of_its_hand(plain, tmp_path):
    data = yaml.safe_load(TIAGO.read_text())
    data["gesture_space"] = {"centre": [0.6, -0.2, 0.9], "size": 0.3}  # above the shoulder
    high = tmp_path / "tiago_high.yaml"
    high.write_text(yaml.safe_dump(data))
    res = _invoke(high, "--samples", "20000")
    assert res.exit_code == 1
    text = " ".join(res.stdout.split())
    assert "is not reached by the hand with a 20 mm margin" in text
    assert "the largest ball the hand traces with 20 mm to spare" in text
    assert "both hands" not in text
    assert re.search(r"reach: (\S+, ){11}\S+ and \d+ more \(-v lists them\)", text), text
