"""Comfort limits: which fractions a gesture is timed within, and the peaks' shares of them."""

import numpy as np
import pytest

from optgesture.robot.config import ComfortConfig
from optgesture.spec.timing import TimingSpec
from optgesture.timing.comfort import comfort_metrics, comfort_of


def test_the_spec_overrides_the_robot_key_by_key_and_optimal_uses_the_hardware():
    robot = ComfortConfig(velocity=0.4, acceleration=0.3)
    assert comfort_of(TimingSpec(profile="human"), robot) == (0.4, 0.3)
    spec = TimingSpec(profile="human", comfort={"acceleration": 0.8})
    assert comfort_of(spec, robot) == (0.4, 0.8)
    assert comfort_of(TimingSpec(profile="optimal", comfort={"velocity": 0.2}), robot) == (1, 1)


def test_the_peaks_are_shares_of_the_comfort_limits():
    v = np.array([[0.5, -1.0], [0.1, 0.2]])
    a = np.array([[0.0, 3.0], [-1.5, 0.0]])
    m = comfort_metrics(v, a, np.array([2.0, 4.0]), np.array([3.0, 6.0]), (0.5, 0.25))
    assert m["comfort_velocity"] == 0.5 and m["comfort_acceleration"] == 0.25
    assert m["peak_velocity_comfort"] == pytest.approx(max(0.5 / 1.0, 1.0 / 2.0))
    assert m["peak_acceleration_comfort"] == pytest.approx(max(1.5 / 0.75, 3.0 / 1.5))
