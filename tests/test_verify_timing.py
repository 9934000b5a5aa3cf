"""The timing checks of a schedule: the stroke's requested duration, its budget, the keyword."""

from types import SimpleNamespace

import numpy as np
import pytest

from optgesture.spec.timing import TimingSpec
from optgesture.timing.phases import SYNC_TOLERANCE, Schedule
from optgesture.timing.speech import Speech, Word
from optgesture.verify import CheckName, stroke_interval, timing_checks

TIMED = SimpleNamespace(minimal_duration=1.2, knot_times=np.array([0.0, 0.8, 1.5, 2.6, 3.4]))
SPEECH = Speech((Word("a", 0.0, 0.2), Word("round", 0.3, 0.7)), keyword=1, estimated=True)


def _checks(spec, plan, first_target=0.8):
    return {c.name: c for c in timing_checks(spec, plan, np.array([first_target, 2.6]), TIMED)}


def test_the_stroke_is_its_first_and_last_tuples_times():
    assert stroke_interval(TIMED, np.array([1, 2, 3])) == (0.8, 2.6)


def test_no_duration_no_budget_no_speech_no_checks():
    assert _checks(TimingSpec(), Schedule({}, (0.8, 2.6))) == {}


def test_the_requested_stroke_duration():
    s = TimingSpec(duration=1.8)
    (check,) = _checks(s, Schedule({}, (0.8, 2.6))).values()
    assert check.name is CheckName.STROKE_DURATION and check.passed
    assert (check.value, check.limit) == pytest.approx((1.8, 1.8))
    assert "shortest feasible 1.200 s" in check.detail
    late = _checks(s, Schedule({}, (0.8, 2.7)))[CheckName.STROKE_DURATION]
    assert not late.passed
    assert not _checks(TimingSpec(duration=1.8, phases=False), Schedule({}, (0.8, 2.6)))


def test_the_budget():
    fits = _checks(TimingSpec(), Schedule({}, (0.8, 2.6), budget=1.8))[CheckName.STROKE_BUDGET]
    assert fits.passed and "within its budget of 1.800 s" in fits.detail
    over = _checks(TimingSpec(), Schedule({}, (0.8, 2.6), budget=1.7))[CheckName.STROKE_BUDGET]
    assert not over.passed and "exceeds" in over.detail


def test_the_keyword_sync_within_20_ms():
    # the utterance starts at 0.45 s: 'round' at 0.75 s; the first target at 0.8 s is 50 ms late
    plan = Schedule({}, (0.8, 2.6), speech=SPEECH, speech_start=0.45)
    late = _checks(TimingSpec(), plan)[CheckName.KEYWORD_SYNC]
    assert not late.passed and late.value == pytest.approx(0.05)
    assert late.limit == SYNC_TOLERANCE == 0.02
    assert "'round' starts at 0.750 s (50.0 ms apart" in late.detail
    on_time = _checks(TimingSpec(), plan, first_target=0.765)[CheckName.KEYWORD_SYNC]
    assert on_time.passed and on_time.value == pytest.approx(0.015)
    assert not _checks(TimingSpec(), Schedule({}, (0.8, 2.6), speech=SPEECH))  # no start
