"""The dimensionless squared jerk against its closed form."""

import numpy as np
import pytest

from optgesture.timing.smoothness import dimensionless_jerk


def _min_jerk(t):
    return 10 * t**3 - 15 * t**4 + 6 * t**5


def test_minimum_jerk_motion_matches_the_closed_form():
    # q''' = 60 - 360 t + 360 t^2: integral of its square is 720; peak speed 15/8
    t = np.linspace(0, 1, 20001)
    assert dimensionless_jerk(t, _min_jerk(t)[:, None]) == pytest.approx(720 / 1.875**2, rel=2e-3)


def test_invariant_to_amplitude_duration_and_joint_count():
    t = np.linspace(0, 1, 4001)
    base = dimensionless_jerk(t, _min_jerk(t)[:, None])
    q2 = np.stack([0.3 * _min_jerk(t), 0.4 * _min_jerk(t)], axis=1)  # 0.5 rad along a line
    assert dimensionless_jerk(2.5 * t, q2) == pytest.approx(base, rel=1e-6)


def test_a_jerkier_motion_scores_higher_and_a_still_one_zero():
    t = np.linspace(0, 1, 4001)
    smooth = dimensionless_jerk(t, _min_jerk(t)[:, None])
    wobbly = _min_jerk(t) + 0.01 * np.sin(2 * np.pi * 8 * t)
    assert dimensionless_jerk(t, wobbly[:, None]) > 2 * smooth
    assert dimensionless_jerk(t, np.zeros((len(t), 3))) == 0.0
