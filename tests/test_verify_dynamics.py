"""The effort check: the peak share of its limit a joint's torque reaches, named and timed."""

import dataclasses
import re

import numpy as np
import pytest
import yaml

from optgesture.robot.config import ROBOTS_DIR
from optgesture.robot.dynamics import joint_torques
from optgesture.robot.model import load_robot
from optgesture.verify.dynamics import effort_check


def test_effort_check_names_the_joint_and_the_time():
    r = load_robot("pr2")
    motors = r.config.model_copy(
        update={"dynamics": r.config.dynamics.model_copy(update={"gravity": "motors"})}
    )
    heavy = dataclasses.replace(r, config=motors)
    T = np.linspace(0.0, 1.0, 11)
    Q = np.tile(np.zeros(r.nv), (11, 1))  # arms held out horizontally
    Z = np.zeros_like(Q)
    check = effort_check(heavy, T, Q, Z, Z)
    tau = joint_torques(heavy, Q, Z, Z)
    assert not check.passed
    assert check.value == pytest.approx(np.max(np.abs(tau) / r.effort_limits))
    assert check.value > 1.4
    assert re.search(r"on [lr]_shoulder_lift_joint at t = 0\.000 s is 1\d\d\.\d% of", check.detail)
    assert "gravity on the motors" in check.detail
    light = effort_check(r, T, Q, Z, Z)  # counterbalanced: nothing to hold
    assert light.passed and light.value == pytest.approx(0.0, abs=1e-12)


def test_joint_without_effort_limit_is_unchecked(tmp_path):
    src = load_robot("baxter").urdf_path
    text = src.read_text()
    # left_w2's <limit effort="15" ...>: 0, as URDFs without effort limits have
    head, tail = text.split('<joint name="left_w2"', 1)
    tail = re.sub(r'effort="[0-9.]+"', 'effort="0"', tail, count=1)
    (tmp_path / "baxter.urdf").write_text(head + '<joint name="left_w2"' + tail)
    cfg = yaml.safe_load((ROBOTS_DIR / "baxter.yaml").read_text())
    cfg["urdf"] = "baxter.urdf"
    (tmp_path / "robot.yaml").write_text(yaml.safe_dump(cfg))
    r = load_robot(tmp_path / "robot.yaml")
    i = r.joint_names.index("left_w2")
    assert np.isinf(r.effort_limits[i]) and np.isfinite(np.delete(r.effort_limits, i)).all()
    Q = np.tile(r.rest, (3, 1))
    Z = np.zeros_like(Q)
    check = effort_check(r, np.arange(3.0), Q, Z, Z)
    assert check.detail.endswith("; unchecked (no effort limit): left_w2")
    none = dataclasses.replace(r, effort_limits=np.full(r.nv, np.inf))
    check = effort_check(none, np.arange(3.0), Q, Z, Z)
    assert check.passed and check.detail.startswith("no joint has an effort limit")
    assert check.detail.endswith("unchecked (no effort limit): " + ", ".join(r.joint_names))
