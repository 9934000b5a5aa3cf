"""The hands' motion figures: SPARC, speed peaks, the power law, on profiles with known answers."""

import math

import numpy as np
import pytest

from optgesture.timing.motion import (
    MIN_LOG_SPREAD,
    combine,
    hand_kinematics,
    measure_hand,
    power_law,
)
from optgesture.timing.smoothness import sparc, speed_peaks

RATE = 200.0


def bell(t: np.ndarray, start: float, duration: float, peak: float = 1.0) -> np.ndarray:
    """A minimum-jerk speed bell (zero outside [start, start + duration])."""
    s = np.clip((t - start) / duration, 0.0, 1.0)
    return peak * 30 * s**2 * (1 - s) ** 2 / 1.875


def sparc_by_hand(v: np.ndarray, rate: float) -> float:
    """SPARC written out from its definition: a direct DFT at the padded FFT's frequencies."""
    nfft = 2 ** (int(np.ceil(np.log2(len(v)))) + 4)
    step = rate / nfft
    freqs = np.arange(0.0, 10.0 + 1e-12, step)
    n = np.arange(len(v))
    mag = np.abs(np.exp(-2j * np.pi * np.outer(freqs, n) / rate) @ v)
    mag = mag / mag[0]  # a non-negative speed peaks at 0 Hz
    last = max(i for i, m in enumerate(mag) if m >= 0.05)
    first = min(i for i, m in enumerate(mag) if m >= 0.05)
    f, m = freqs[first : last + 1], mag[first : last + 1]
    length = 0.0
    for i in range(1, len(f)):
        length += math.sqrt(((f[i] - f[i - 1]) / (f[-1] - f[0])) ** 2 + (m[i] - m[i - 1]) ** 2)
    return -length


def test_min_jerk_bell_has_one_peak_and_the_known_sparc():
    t = np.arange(0.0, 1.0 + 1e-9, 1 / RATE)
    v = bell(t, 0.0, 1.0)
    assert speed_peaks(v) == 1
    assert sparc(v, RATE) == pytest.approx(sparc_by_hand(v, RATE), abs=1e-9)
    assert -1.45 < sparc(v, RATE) < -1.40  # -1.406: the published minimum-jerk value
    # the same bell slower, faster, sampled at another rate: the same figure
    t2 = np.arange(0.0, 2.5 + 1e-9, 1 / 100)
    assert sparc(bell(t2, 0.0, 2.5), 100) == pytest.approx(sparc(v, RATE), abs=0.01)


def test_more_sub_movements_lower_sparc():
    t = np.arange(0.0, 2.0 + 1e-9, 1 / RATE)
    one = bell(t, 0.0, 2.0)
    two = bell(t, 0.0, 1.1) + bell(t, 0.9, 1.1)
    three = bell(t, 0.0, 0.8) + bell(t, 0.6, 0.8) + bell(t, 1.2, 0.8)
    assert [speed_peaks(v) for v in (one, two, three)] == [1, 2, 3]
    scores = [sparc(v, RATE) for v in (one, two, three)]
    assert scores[0] > scores[1] > scores[2]
    for v, s in zip((two, three), scores[1:], strict=True):
        assert s == pytest.approx(sparc_by_hand(v, RATE), abs=1e-9)


def test_small_ripples_are_not_peaks():
    t = np.arange(0.0, 1.0 + 1e-9, 1 / RATE)
    v = bell(t, 0.0, 1.0) + 0.02 * np.sin(2 * np.pi * 12 * t)  # 2% of the peak
    assert speed_peaks(v) == 1
    assert speed_peaks(np.zeros(10)) == 0 and math.isnan(sparc(np.zeros(10), RATE))


def ellipse(exponent: float | None, a: float = 0.2, b: float = 0.1, laps: float = 1.0):
    """An ellipse traced at speed ~ curvature^exponent (None: constant speed), 200 Hz."""
    theta = np.linspace(0.0, 2 * np.pi * laps, 20001)
    x, y = a * np.cos(theta), b * np.sin(theta)
    ds = np.hypot(a * np.sin(theta), b * np.cos(theta))  # |dp/dtheta|
    k = a * b / ds**3
    v = np.ones_like(k) if exponent is None else k**exponent
    dt = np.gradient(theta) * ds / v
    t = np.concatenate([[0.0], np.cumsum(0.5 * (dt[1:] + dt[:-1]))])
    ts = np.arange(0.0, t[-1], 1 / RATE)
    p = np.stack([np.interp(ts, t, x), np.interp(ts, t, y), np.zeros_like(ts)], axis=1)
    return ts, p


def test_ellipse_at_the_human_law_fits_minus_one_third():
    t, p = ellipse(-1.0 / 3.0)
    speed, curvature = hand_kinematics(t, p[:, None])
    law = power_law(speed[5:-5, 0], curvature[5:-5, 0])  # the differences' ends left out
    assert law.exponent == pytest.approx(-1.0 / 3.0, abs=0.02)
    assert law.r < -0.99 and not law.note


def test_ellipse_at_constant_speed_has_no_law():
    t, p = ellipse(None)
    speed, curvature = hand_kinematics(t, p[:, None])
    law = power_law(speed[5:-5, 0], curvature[5:-5, 0])
    assert law.exponent == pytest.approx(0.0, abs=0.02)


def test_circle_is_ill_posed():
    t, p = ellipse(None, a=0.15, b=0.15)
    speed, curvature = hand_kinematics(t, p[:, None])
    assert np.allclose(curvature[5:-5, 0], 1 / 0.15, rtol=1e-3)
    law = power_law(speed[:, 0], curvature[:, 0])
    assert math.isnan(law.exponent) and math.isnan(law.r)
    assert "ill-posed" in law.note and "circle" in law.note
    # a slightly squashed circle (curvature within a factor 2) is still refused; 2:1 is not
    t, p = ellipse(-1 / 3, a=0.15, b=0.15 * 2 ** (-1 / 3) * 1.05)  # kappa range 1.9x
    speed, curvature = hand_kinematics(t, p[:, None])
    spread = np.ptp(np.log(curvature[5:-5, 0]))
    assert spread < MIN_LOG_SPREAD and math.isnan(power_law(speed[:, 0], curvature[:, 0]).r)


def test_a_hand_is_measured_only_where_it_draws():
    """Drawing a bell, holding, then a second bell: two runs, each one peak; holding only: none."""
    t = np.arange(0.0, 3.0 + 1e-9, 1 / RATE)
    s = bell(t, 0.0, 1.0) + bell(t, 2.0, 1.0)  # [m/s] along a line, rest in between
    x = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) / RATE)])
    p = np.stack([x, np.zeros_like(x), np.zeros_like(x)], axis=1)
    whole = measure_hand(t, p)
    assert whole.peaks == 2
    drawn = (t <= 1.0) | (t >= 2.0)
    parts = measure_hand(t, p, drawn)
    assert parts.peaks == 2 and parts.duration == pytest.approx(2.0, abs=0.01)
    one = sparc(bell(t[t <= 1.0], 0.0, 1.0), RATE)
    assert parts.sparc == pytest.approx(one, abs=0.01) and parts.sparc > whole.sparc
    assert measure_hand(t, p, np.zeros(len(t), bool)) is None
    assert measure_hand(np.full(3, 1.0), p[:3]) is None  # a stroke of one tuple: no duration
    # a straight line has no curvature: no power law, and a reason
    assert math.isnan(parts.law.exponent) and "straight" in parts.law.note
    assert combine([parts, whole])["stroke_speed_peaks"] == 2
    assert combine([parts, whole])["stroke_sparc"] == whole.sparc
    assert math.isnan(combine([parts])["power_law_exponent"])
