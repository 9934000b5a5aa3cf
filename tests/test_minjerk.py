"""Rest-to-rest envelopes: their derivatives, ends and inverse against finite differences."""

import numpy as np
import pytest

from optgesture.timing.minjerk import envelope, inverse, minimum_jerk, plateau


@pytest.mark.parametrize("ramp", [None, 0.2, 0.5])
def test_derivatives_match_finite_differences_and_the_ends_are_at_rest(ramp):
    tau = np.linspace(0.0, 1.0, 20001)
    h = tau[1] - tau[0]
    nu, d1, d2 = (envelope(tau, ramp, k) for k in range(3))
    np.testing.assert_allclose(np.gradient(nu, h)[1:-1], d1[1:-1], atol=1e-6)
    np.testing.assert_allclose(np.gradient(d1, h)[1:-1], d2[1:-1], atol=1e-4)
    assert (nu[0], nu[-1]) == (0.0, pytest.approx(1.0, abs=1e-15))
    assert np.allclose([d1[0], d1[-1], d2[0], d2[-1]], 0.0)
    assert np.all(np.diff(nu) >= 0.0)


def test_minimum_jerk_is_a_bell_peaking_at_1875_times_the_mean():
    tau = np.linspace(0.0, 1.0, 10001)
    rate = minimum_jerk(tau, 1)
    assert rate.max() == pytest.approx(1.875)
    assert tau[np.argmax(rate)] == pytest.approx(0.5)
    np.testing.assert_allclose(rate, rate[::-1], atol=1e-12)


def test_plateau_holds_its_rate_between_the_ramps():
    tau = np.linspace(0.3, 0.7, 101)
    np.testing.assert_allclose(plateau(tau, 0.3, 1), 1 / 0.7)
    np.testing.assert_allclose(plateau(tau, 0.3, 2), 0.0)
    with pytest.raises(ValueError):
        plateau(tau, 0.6)


@pytest.mark.parametrize("ramp", [None, 0.3])
def test_inverse_round_trips(ramp):
    tau = np.linspace(0.0, 1.0, 257)
    np.testing.assert_allclose(inverse(envelope(tau, ramp), ramp), tau, atol=1e-9)
