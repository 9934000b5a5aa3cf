"""The verification report: its checks by name, what failed, one summary line."""

import dataclasses

import pytest

from optgesture.verify import Check, CheckName, Report


def _report(*passed_by_name):
    checks = tuple(Check(n, ok, 1.0, 2.0, f"{n} said so") for n, ok in passed_by_name)
    return Report(checks, ({"tuple": 0},), {"duration_s": 1.5})


def test_all_passed_is_verified():
    rep = _report(("finite", True), ("effort", True))
    assert rep.passed and rep.failures == [] and rep.failed() == frozenset()
    assert rep.summary() == "verified"


def test_failures_in_order_and_the_summary_names_each():
    rep = _report(("finite", True), ("velocity_limits", False), ("duration", False))
    assert not rep.passed
    assert [c.name for c in rep.failures] == [CheckName.VELOCITY_LIMITS, CheckName.DURATION]
    assert rep.failed() == {CheckName.VELOCITY_LIMITS, CheckName.DURATION}
    assert rep.summary() == ("velocity_limits: velocity_limits said so; duration: duration said so")


def test_a_check_by_name_or_none():
    rep = _report(("finite", True), ("effort", False))
    assert rep.check(CheckName.EFFORT) is rep.checks[1]
    assert rep.check(CheckName.COLLISIONS) is None


def test_no_checks_is_vacuously_verified():
    assert Report((), ()).passed and Report((), ()).metrics == {}


def test_frozen():
    rep = _report(("finite", True))
    with pytest.raises(dataclasses.FrozenInstanceError):
        rep.checks = ()
    with pytest.raises(dataclasses.FrozenInstanceError):
        rep.checks[0].passed = False
