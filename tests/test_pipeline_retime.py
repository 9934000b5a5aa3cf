"""The joint path timed by the spec's profile: human within the comfort limits, or TOPP-RA's."""

import dataclasses

import numpy as np
import pytest

from optgesture.errors import DurationError
from optgesture.pipeline.retime import timed_path
from optgesture.timing.comfort import comfort_of


def _retimed(r, **timing):
    spec = r.loaded.spec
    changed = spec.model_copy(update={"timing": spec.timing.model_copy(update=timing)})
    loaded = dataclasses.replace(r.loaded, spec=changed)
    drawing = r.samples.drawn(r.goals.indices)
    return timed_path(loaded, r.robot, r.path, r.samples.stops, drawing)


def _peak(timed, limits):
    return float(np.max(np.abs(timed) / limits))


def test_the_solves_own_timing_again(box, optimal_box):
    for r in (box, optimal_box):
        again = _retimed(r)
        assert np.array_equal(again.times, r.timed.times)
        assert np.array_equal(again.positions, r.timed.positions)


def test_human_within_the_comfort_limits_optimal_at_the_limits(box):
    rv, ra = box.robot.velocity_limits, box.robot.acceleration_limits
    human = _retimed(box, profile="human")
    cv, ca = comfort_of(box.loaded.spec.timing, box.robot.config.comfort)  # 0.5, 0.5
    assert (cv, ca) < (1.0, 1.0)
    assert _peak(human.velocities, rv) <= cv + 1e-6
    assert _peak(human.accelerations, ra) <= ca + 1e-6
    slow = box.loaded.spec.timing.comfort.model_copy(update={"velocity": 0.05})
    crawl = _retimed(box, profile="human", comfort=slow)  # the velocity bounds it now
    assert _peak(crawl.velocities, rv) == pytest.approx(0.05, rel=1e-3)
    assert crawl.duration > human.duration
    optimal = _retimed(box, profile="optimal")
    peaks = _peak(optimal.velocities, rv), _peak(optimal.accelerations, ra)
    assert max(peaks) == pytest.approx(1.0, abs=1e-3)  # one of them at its limit
    assert optimal.duration < human.duration


def test_a_duration_the_human_profile_cannot_meet_names_the_spec(box):
    with pytest.raises(DurationError) as info:
        _retimed(box, profile="human", duration=0.1)
    assert info.value.source == box.loaded.source and info.value.key == "timing.duration"
    assert info.value.shortest > 0.1
