"""What a solve produced: verified means its report passed; when each tuple is reached."""

import dataclasses

import numpy as np
import pytest

from optgesture.verify import Check


def test_verified_is_the_reports_verdict(box):
    assert box.verified is box.report.passed is True
    empty = dataclasses.replace(box, report=dataclasses.replace(box.report, checks=()))
    assert empty.verified  # no check, nothing failed
    bad = Check("duration", False, 1.0, 2.0, "late")
    late = dataclasses.replace(box, report=dataclasses.replace(box.report, checks=(bad,)))
    assert not late.verified


def test_target_times_are_the_tuples_knots_times(box):
    t = box.target_times
    assert t.shape == (box.goals.n_tuples,) and np.all(np.diff(t) > 0)
    assert np.array_equal(t, box.timed.knot_times[box.path.knot_of_tuple])
    # the times verification judged each target at
    by_tuple = {g["tuple"]: g["time"] for g in box.report.targets}
    assert [by_tuple[m] for m in range(len(t))] == pytest.approx(t.tolist(), abs=0)


def test_target_times_with_knots_before_the_first_tuple(box):
    kt = box.timed.knot_times
    later = dataclasses.replace(box, path=dataclasses.replace(box.path, knot_of_tuple=[2, 5, 9]))
    assert later.target_times.tolist() == [kt[2], kt[5], kt[9]]


def test_a_shipped_problem_needs_no_degradation_or_fitting(box):
    assert box.degradation == [] and box.fit == ()
    assert {"prepare", "optimize", "retime", "verify"} <= set(box.stage_times)


def test_frozen(box):
    with pytest.raises(dataclasses.FrozenInstanceError):
        box.report = None
