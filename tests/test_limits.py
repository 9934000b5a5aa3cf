"""The samples' checks: finite, the time grid, the joint limits, positions against velocities.

Each hand-made three-sample trajectory of the PR2 (5 ms apart) breaks exactly one limit, by a
margin computed here from the robot's limits; then defects injected into a solved trajectory.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from optgesture.verify import CheckName
from optgesture.verify.limits import CONSISTENCY, MIN_RATE, finite_check, limit_checks

from .utils import failed, reverify

DT = 0.005  # [s] 200 Hz
J = 3  # l_elbow_flex_joint: finite limits [-2.3213, 0], rest -1.6


def still(robot, times=(0.0, DT, 2 * DT)):
    """The robot held at rest: every check passes."""
    T = np.asarray(times, float)
    Q = np.tile(robot.rest, (len(T), 1))
    return SimpleNamespace(times=T, positions=Q, velocities=0 * Q, accelerations=0 * Q)


def failing(robot, traj):
    checks = limit_checks(robot, traj)
    return {c.name for c in checks if not c.passed}, {c.name: c for c in checks}


def test_still_passes_every_check(pr2):
    names, checks = failing(pr2, still(pr2))
    assert names == set()
    assert list(checks) == [
        CheckName.TIME_GRID,
        CheckName.POSITION_LIMITS,
        CheckName.VELOCITY_LIMITS,
        CheckName.ACCELERATION_LIMITS,
        CheckName.CONSISTENCY,
    ]
    assert finite_check(still(pr2)).passed


def test_a_joint_past_its_upper_limit(pr2):
    t = still(pr2)
    t.positions[:, J] = pr2.upper[J] + 0.01  # held there: velocities stay consistent
    names, checks = failing(pr2, t)
    assert names == {CheckName.POSITION_LIMITS}
    assert checks[CheckName.POSITION_LIMITS].value == pytest.approx(-0.01 + 1e-9, abs=1e-12)
    assert "l_elbow_flex_joint" in checks[CheckName.POSITION_LIMITS].detail
    t.positions[:, J] = pr2.upper[J]  # on the limit is within it
    assert failing(pr2, t)[0] == set()


def test_a_continuous_joint_has_no_position_limit(pr2):
    t = still(pr2)
    t.positions[:, 4] = 100.0  # l_forearm_roll_joint, many turns
    assert failing(pr2, t)[0] == set()


def test_a_velocity_one_percent_over_its_limit(pr2):
    t = still(pr2)
    v = 1.01 * pr2.velocity_limits[J]
    t.velocities[:, J] = -v  # towards the lower limit, from rest: 2 samples stay inside
    t.positions[:, J] = pr2.rest[J] - v * t.times
    names, checks = failing(pr2, t)
    assert names == {CheckName.VELOCITY_LIMITS}
    assert checks[CheckName.VELOCITY_LIMITS].value == pytest.approx(1.01, rel=1e-12)
    assert "on l_elbow_flex_joint is 101.0% of its limit 3.3" in checks["velocity_limits"].detail


def test_an_acceleration_half_again_its_limit(pr2):
    t = still(pr2)
    t.accelerations[1, J] = 1.5 * pr2.acceleration_limits[J]
    names, checks = failing(pr2, t)
    assert names == {CheckName.ACCELERATION_LIMITS}
    assert checks[CheckName.ACCELERATION_LIMITS].value == pytest.approx(1.5, rel=1e-12)


def test_a_limit_is_met_within_its_relative_tolerance(pr2):
    t = still(pr2)
    t.accelerations[1, J] = (1 + 0.5e-6) * pr2.acceleration_limits[J]
    assert failing(pr2, t)[0] == set()
    t.accelerations[1, J] = (1 + 2e-6) * pr2.acceleration_limits[J]
    assert failing(pr2, t)[0] == {CheckName.ACCELERATION_LIMITS}


def test_positions_that_move_with_zero_velocities(pr2):
    t = still(pr2)
    allowed = CONSISTENCY * pr2.velocity_limits.max()  # [rad/s] 0.072
    t.positions[:, J] -= 2 * allowed * t.times  # twice the allowed finite-difference velocity
    names, checks = failing(pr2, t)
    assert names == {CheckName.CONSISTENCY}
    assert checks[CheckName.CONSISTENCY].value == pytest.approx(2 * allowed, rel=1e-9)
    assert checks[CheckName.CONSISTENCY].limit == pytest.approx(allowed)


def test_a_time_grid_sparser_than_100_hz(pr2):
    gap = 1.0 / MIN_RATE + 1e-4
    names, checks = failing(pr2, still(pr2, (0.0, DT, DT + gap)))
    assert names == {CheckName.TIME_GRID}
    assert checks[CheckName.TIME_GRID].value == pytest.approx(gap)
    assert failing(pr2, still(pr2, (0.0, DT, DT + 1.0 / MIN_RATE)))[0] == set()
    with np.errstate(invalid="ignore"):  # a repeated time: its finite difference is 0 / 0
        repeated = failing(pr2, still(pr2, (0.0, DT, DT)))[0]
    assert repeated == {CheckName.TIME_GRID, CheckName.CONSISTENCY}


def test_finite_needs_finite_samples_of_one_shape(pr2):
    t = still(pr2)
    t.velocities[1, 0] = np.nan
    assert not finite_check(t).passed and "NaN" in finite_check(t).detail
    short = still(pr2)
    short.accelerations = short.accelerations[:2]
    assert not finite_check(short).passed
    assert not finite_check(still(pr2, (0.0,))).passed  # one sample is no trajectory


# --- defects injected into a solved trajectory ----------------------------------------------


def test_time_compressed_breaks_velocity_and_acceleration(optimal_box):
    tm = optimal_box.timed
    rep = reverify(optimal_box, times=tm.times / 2, V=tm.velocities * 2, A=tm.accelerations * 4)
    assert {"velocity_limits", "acceleration_limits"} <= failed(rep)


def test_joint_beyond_its_limit(optimal_box):
    Q = optimal_box.timed.positions.copy()
    j = int(np.flatnonzero(np.isfinite(optimal_box.robot.upper))[0])
    Q[len(Q) // 2, j] = optimal_box.robot.upper[j] + 0.01
    assert "position_limits" in failed(reverify(optimal_box, Q=Q))


def test_velocities_inconsistent_with_positions(optimal_box):
    V = optimal_box.timed.velocities.copy()
    V[:, 0] += 0.5
    assert "consistency" in failed(reverify(optimal_box, V=V))


def test_nan_and_sparse_grid(optimal_box):
    Q = optimal_box.timed.positions.copy()
    Q[3, 2] = np.nan
    assert "finite" in failed(reverify(optimal_box, Q=Q))
    tm = optimal_box.timed
    rep = reverify(
        optimal_box,
        times=tm.times[::4],
        Q=tm.positions[::4],
        V=tm.velocities[::4],
        A=tm.accelerations[::4],
    )
    assert "time_grid" in failed(rep)  # 50 Hz is too sparse
