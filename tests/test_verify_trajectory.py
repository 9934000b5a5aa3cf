"""verify(): every check in order on a valid trajectory, the dense torques, the duration."""

import dataclasses

import pytest

from optgesture.verify import CheckName
from optgesture.verify.trajectory import duration_check

from .utils import failed, reverify


def test_base_passes(optimal_box):
    rep = reverify(optimal_box)
    assert rep.passed, rep.summary()
    assert rep.summary() == "verified"
    assert len(rep.targets) == optimal_box.loaded.spec.sampling.n


def test_checks_run_in_the_enums_order(optimal_box):
    rep = reverify(optimal_box, requested_duration=optimal_box.timed.duration)
    order = list(CheckName)
    ran = [c.name for c in rep.checks]
    assert ran == sorted(ran, key=order.index)
    assert ran[0] is CheckName.FINITE and ran[-1] is CheckName.DURATION
    assert rep.metrics["peak_velocity_ratio"] == rep.check(CheckName.VELOCITY_LIMITS).value


def test_effort_on_the_dense_samples(optimal_box):
    """The PR2's counterbalanced arms pass at ~28% of the effort limits; the same trajectory
    with gravity on the motors needs 165% (54 Nm on a 30 Nm shoulder lift), three times as
    fast, the inertial torques alone (x9) are over."""
    base = optimal_box
    rep = reverify(base)
    effort = next(c for c in rep.checks if c.name == "effort")
    assert effort.passed and 0.1 < effort.value < 0.5
    assert rep.metrics["peak_effort_ratio"] == effort.value
    assert "(gravity counterbalanced)" in effort.detail
    r = base.robot
    dyn = r.config.dynamics.model_copy(update={"gravity": "motors"})
    heavy = dataclasses.replace(r, config=r.config.model_copy(update={"dynamics": dyn}))
    rep = reverify(dataclasses.replace(base, robot=heavy))
    effort = next(c for c in rep.checks if c.name == "effort")
    assert failed(rep) == {"effort"} and effort.value > 1.5
    assert "shoulder_lift_joint at t = " in effort.detail
    tm = base.timed
    fast = reverify(base, times=tm.times / 3, V=tm.velocities * 3, A=tm.accelerations * 9)
    assert "effort" in failed(fast)


def test_wrong_target_times(optimal_box):
    rep = reverify(optimal_box, target_times=optimal_box.target_times[::-1])
    assert "position_tracking" in failed(rep)


def test_duration_mismatch(optimal_box):
    rep = reverify(optimal_box, requested_duration=optimal_box.timed.duration + 0.5)
    assert failed(rep) == {"duration"}
    assert reverify(optimal_box, requested_duration=optimal_box.timed.duration).passed


def test_duration_check_within_one_microsecond():
    assert duration_check(2.0000005, 2.0).passed
    assert not duration_check(2.000002, 2.0).passed
    short = duration_check(1.5, 2.0)  # shorter than asked: no "too short" note
    assert not short.passed and short.value == 1.5 and short.limit == 2.0
    assert "too short" not in short.detail
    long = duration_check(2.5, 2.0)
    assert "the shortest feasible trajectory lasts 2.5000 s" in long.detail


@pytest.mark.parametrize("bad", [float("nan"), float("inf")])
def test_samples_not_finite_get_the_finite_check_alone(optimal_box, bad):
    Q = optimal_box.timed.positions.copy()
    Q[3, 2] = bad
    rep = reverify(optimal_box, Q=Q)
    assert [c.name for c in rep.checks] == [CheckName.FINITE] and not rep.passed
