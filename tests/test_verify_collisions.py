"""The collision check of the samples (Coal): arms against arms and the body, on both levels."""

import numpy as np
import pytest

from optgesture.verify import CheckName, verify_collisions

T = np.linspace(0.0, 0.04, 9)  # [s] 200 Hz


def crossed(robot):
    """Both arms straight out, each swung 0.7 rad across the body: the upper arms overlap."""
    a = robot.rest.copy()
    for side in "lr":
        j = robot.joint_names.index
        a[j(f"{side}_shoulder_pan_joint")] = -0.7 if side == "l" else 0.7
        a[j(f"{side}_shoulder_lift_joint")] = 0.0
        a[j(f"{side}_elbow_flex_joint")] = 0.0
    return a


@pytest.mark.parametrize("level", ["hull", "mesh"])
def test_the_rest_posture_is_clear(pr2, level):
    check, metrics = verify_collisions(pr2, T, np.tile(pr2.rest, (len(T), 1)), level)
    assert check.name is CheckName.COLLISIONS and check.passed and check.limit == 0.0
    groups = ("arm_arm", "arm_body")
    assert check.value == min(metrics[f"min_distance_{g}_m"] for g in groups) > 0
    assert metrics["collision_geometry"] == "mesh"  # the PR2's meshes are installed
    assert ("hull_penetrations" in metrics) is (level == "mesh")
    assert f"closest {1e3 * check.value:.1f} mm" in check.detail


@pytest.mark.parametrize("level", ["hull", "mesh"])
def test_arms_crossed_half_way_penetrate_then(pr2, level):
    Q = np.tile(pr2.rest, (len(T), 1))
    Q[4] = crossed(pr2)  # at 20 ms only
    check, metrics = verify_collisions(pr2, T, Q, level)
    assert not check.passed and check.value < -0.1  # [m] over 10 cm deep
    assert "(arm-arm)" in check.detail
    assert metrics["min_time_arm_arm_s"] == pytest.approx(0.02)
    assert metrics["min_distance_arm_arm_m"] == pytest.approx(check.value)
