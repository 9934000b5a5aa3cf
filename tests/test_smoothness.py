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


class _MinJerk:
    """A TimedPath stand-in: the minimum-jerk motion over 10 s, evaluated exactly."""

    duration = 10.0

    def evaluate(self, times, order=0):
        u = np.asarray(times) / self.duration
        return _min_jerk(u)[:, None]


def test_trajectory_jerk_samples_the_continuous_trajectory():
    from optgesture.timing.smoothness import trajectory_jerk

    assert trajectory_jerk(_MinJerk()) == pytest.approx(720 / 1.875**2, rel=1e-2)


def test_trajectory_jerk_does_not_grow_with_the_output_rate():
    """TOPP-RA's accelerations jump at its grid points: on the trajectory's own samples the
    measure grows with their rate; sampled at one rate, it does not."""
    from optgesture.timing import retime
    from optgesture.timing.smoothness import trajectory_jerk

    rng = np.random.default_rng(3)
    q = np.cumsum(rng.uniform(-0.3, 0.3, (12, 7)), axis=0)
    vmax, amax = np.full(7, 1.5), np.full(7, 3.0)
    timed = {rate: retime(q, vmax, amax, rate=rate) for rate in (100.0, 200.0, 400.0)}
    own = {r: dimensionless_jerk(t.times, t.positions) for r, t in timed.items()}
    fixed = {r: trajectory_jerk(t) for r, t in timed.items()}
    assert own[400.0] > 1.3 * own[100.0]  # the artefact
    assert max(fixed.values()) < (1 + 5e-3) * min(fixed.values())
