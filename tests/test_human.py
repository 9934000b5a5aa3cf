"""The human timing profile on hand-made joint paths of a planar two-link arm.

The arm's hand is at ``(l cos q1 + l cos(q1 + q2), l sin q1 + l sin(q1 + q2), 0)``: its path and
curvature are known in closed form, so the power law, the limits and the durations are
checked against figures computed here, not by the profile.
"""

import numpy as np
import pytest

from optgesture.errors import DurationError, OptGestureError
from optgesture.timing import gain, pace
from optgesture.timing.human import HOLD, RAMP, human_timing

L = 0.5  # [m] both links
V = np.array([2.0, 2.5])  # [rad/s]
A = np.array([3.0, 4.0])  # [rad/s^2]


def hands(q: np.ndarray) -> np.ndarray:
    """(N, 1, 3) hand positions of the planar arm [m]."""
    q = np.atleast_2d(q)
    x = L * np.cos(q[:, 0]) + L * np.cos(q[:, 0] + q[:, 1])
    y = L * np.sin(q[:, 0]) + L * np.sin(q[:, 0] + q[:, 1])
    return np.stack([x, y, np.zeros_like(x)], axis=1)[:, None, :]


def ik(p: np.ndarray) -> np.ndarray:
    """Joint angles (elbow down) that put the hand at the planar points ``p`` (N, 2)."""
    r2 = np.sum(p**2, axis=1)
    q2 = np.arccos(np.clip((r2 - 2 * L**2) / (2 * L**2), -1, 1))
    q1 = np.arctan2(p[:, 1], p[:, 0]) - np.arctan2(L * np.sin(q2), L + L * np.cos(q2))
    return np.stack([q1, q2], axis=1)


def ellipse_knots(n: int = 33, a: float = 0.15, b: float = 0.08) -> np.ndarray:
    """Knots along one turn of an ellipse centred at (0.6, 0.2) [rad]."""
    t = np.linspace(0.0, 2 * np.pi, n)
    return ik(np.stack([0.6 + a * np.cos(t), 0.2 + b * np.sin(t)], axis=1))


def stroke(knots: np.ndarray, **kw):
    """The knots timed as a stroke alone (no phases)."""
    return human_timing(knots, 0, len(knots) - 1, (), V, A, hands, **kw)


def hand_kinematics(timed, lo: float, hi: float):
    """The hand's speed [m/s] and path curvature [1/m] at the output samples in (lo, hi)."""
    dt = timed.times[1] - timed.times[0]
    p = hands(timed.positions)[:, 0]
    v = np.gradient(p, dt, axis=0)
    acc = np.gradient(v, dt, axis=0)
    speed = np.linalg.norm(v, axis=1)
    kappa = np.linalg.norm(np.cross(v, acc), axis=1) / np.maximum(speed, 1e-12) ** 3
    m = (timed.times > lo) & (timed.times < hi)
    return speed[m], kappa[m]


def _power_law_fit(**kw) -> tuple[float, float]:
    timed, (start, end) = stroke(ellipse_knots(), rate=1000.0, **kw)
    # on the plateau between the ramps the gain is constant: log v = log k - 1/3 log kappa
    span = end - start
    speed, kappa = hand_kinematics(timed, start + RAMP * span, end - RAMP * span)
    assert kappa.max() / kappa.min() > 3.0  # the ellipse's bends and flanks are sampled
    x, y = np.log(kappa), np.log(speed)
    return float(np.polyfit(x, y, 1)[0]), float(np.corrcoef(x, y)[0, 1])


def test_an_ellipse_follows_the_two_thirds_power_law(monkeypatch):
    # the law alone (the joints never set the pace)
    monkeypatch.setattr(pace, "JOINT_PACE", 0.0)
    beta, r = _power_law_fit()
    assert beta == pytest.approx(-1 / 3, abs=0.02)
    assert r < -0.99
    # as timed: where the elbow would race, it sets the pace; within the band
    monkeypatch.undo()
    beta, r = _power_law_fit()
    assert -0.40 <= beta <= -0.25 and r < -0.95


def test_the_stroke_keeps_the_limits_and_reaches_them_on_dense_samples():
    timed, _ = stroke(ellipse_knots())
    t = np.linspace(0.0, timed.duration, 20001)
    v, a = timed.evaluate(t, 1), timed.evaluate(t, 2)
    share = max(np.max(np.abs(v) / V), np.max(np.abs(a) / A))
    assert share <= 1.0 + 1e-6
    assert share >= 0.999  # the shortest duration: a limit is reached
    assert timed.minimal_duration == pytest.approx(timed.duration, rel=2e-4)
    # continuous accelerations (no bang-bang): 20 kHz steps change them by < 1% of the peak
    assert np.max(np.abs(np.diff(a, axis=0))) < 0.01 * np.max(np.abs(a))
    assert np.allclose(timed.evaluate([0.0, timed.duration], 1), 0.0)
    assert np.allclose(timed.evaluate([0.0, timed.duration], 2), 0.0, atol=1e-9)


def test_a_requested_duration_is_met_exactly_and_the_knots_reached():
    X = ellipse_knots()
    shortest = stroke(X)[0].minimal_duration
    timed, (start, end) = stroke(X, duration=1.7 * shortest)
    assert end - start == pytest.approx(1.7 * shortest, abs=1e-9)
    assert timed.duration == pytest.approx(1.7 * shortest, abs=1e-9)
    assert timed.requested_duration == pytest.approx(1.7 * shortest)
    np.testing.assert_allclose(timed.evaluate(timed.knot_times), X, atol=1e-9)
    assert np.all(np.diff(timed.knot_times) > 0)


def test_a_duration_too_short_is_refused_with_the_shortest():
    X = ellipse_knots()
    shortest = stroke(X)[0].minimal_duration
    with pytest.raises(DurationError) as info:
        stroke(X, duration=0.8 * shortest)
    exc = info.value
    assert isinstance(exc, OptGestureError)
    assert exc.key == "timing.duration"
    assert exc.shortest == pytest.approx(shortest, rel=2e-4)
    assert f"{exc.shortest:.3f} s" in str(exc) and "\n" not in str(exc)


def test_the_hands_hold_at_a_corner_stop():
    # two sides of a square, the corner a stop
    side = np.linspace(0.0, 0.2, 6)
    pts = np.concatenate(
        [np.stack([0.5 + side, 0.1 + 0 * side], 1), np.stack([0.7 + 0 * side, 0.1 + side], 1)[1:]]
    )
    X = ik(pts)
    corner = 5
    timed, _ = human_timing(X, 0, len(X) - 1, (corner,), V, A, hands, rate=1000.0)
    t0 = timed.knot_times[corner]
    hold = timed.evaluate(np.linspace(t0, t0 + HOLD, 50), 0)
    np.testing.assert_allclose(hold, np.tile(X[corner], (50, 1)), atol=1e-12)
    np.testing.assert_allclose(timed.evaluate(np.linspace(t0, t0 + HOLD, 50), 1), 0.0, atol=1e-12)
    # each side at its own limits (the varying gain): each reaches one on dense samples
    for lo, hi in ((0.0, t0), (t0 + HOLD, timed.duration)):
        t = np.linspace(lo, hi, 10001)
        share = max(
            np.max(np.abs(timed.evaluate(t, 1)) / V), np.max(np.abs(timed.evaluate(t, 2)) / A)
        )
        assert 0.999 <= share <= 1.0 + 1e-6


def test_one_tempo_times_equal_sides_alike(monkeypatch):
    monkeypatch.setattr(pace, "GAIN", False)
    side = np.linspace(0.0, 0.2, 6)
    pts = np.concatenate(
        [np.stack([0.5 + side, 0.1 + 0 * side], 1), np.stack([0.7 + 0 * side, 0.1 + side], 1)[1:]]
    )
    X = ik(pts)
    timed, _ = human_timing(X, 0, len(X) - 1, (5,), V, A, hands, rate=1000.0)
    t0 = timed.knot_times[5]
    # one tempo: both sides (the same length) take the same time
    assert t0 == pytest.approx(timed.duration - (t0 + HOLD), rel=1e-3)


def tight_knots() -> np.ndarray:
    """A shallow arc whose middle passes 0.1 m from the shoulder, where it swings fast [rad]."""
    x = np.linspace(-0.5, 0.5, 21)
    return ik(np.stack([x, 0.1 + 0.3 * x**2], axis=1))


def test_a_varying_gain_is_faster_than_one_tempo_at_a_tight_spot(monkeypatch):
    X = tight_knots()
    monkeypatch.setattr(pace, "GAIN", False)
    tempo = stroke(X)[0].duration
    monkeypatch.undo()
    timed, _ = stroke(X)
    # the shoulder's swing by the base no longer sets the pace of the whole arc (6.21 s -> 4.86)
    assert timed.duration < 0.85 * tempo
    t = np.linspace(0.0, timed.duration, 20001)
    v, a = timed.evaluate(t, 1), timed.evaluate(t, 2)
    share = max(np.max(np.abs(v) / V), np.max(np.abs(a) / A))
    assert 0.999 <= share <= 1.0 + 1e-6
    # continuous accelerations (a smooth gain, no bang-bang): steps of 20 kHz < 1% of the peak
    assert np.max(np.abs(np.diff(a, axis=0))) < 0.01 * np.max(np.abs(a))
    np.testing.assert_allclose(timed.evaluate(timed.knot_times), X, atol=1e-9)


def test_the_gain_stays_one_tempo_where_varying_it_would_roughen_the_speed(monkeypatch):
    X = tight_knots()
    monkeypatch.setattr(pace, "GAIN", False)
    tempo = stroke(X)[0].duration
    monkeypatch.undo()
    monkeypatch.setattr(gain, "MIN_SPARC", 0.0)  # no speed profile is that smooth
    assert stroke(X)[0].duration == pytest.approx(tempo, rel=1e-9)


def test_a_minimum_jerk_phase_has_a_symmetric_bell():
    # a straight joint path from rest to the stroke, and a still retraction
    X = np.array([[0.2, 1.0], [0.8, 0.4], [0.8, 0.4]])
    timed, (start, _) = human_timing(X, 1, 2, (), V, A, hands, rate=1000.0)
    t = np.linspace(0.0, start, 4001)
    speed = np.linalg.norm(timed.evaluate(t, 1), axis=1)
    mean = np.linalg.norm(X[1] - X[0]) / start
    assert speed.max() == pytest.approx(1.875 * mean, rel=1e-3)
    assert t[np.argmax(speed)] == pytest.approx(start / 2, abs=start / 2000)
    np.testing.assert_allclose(speed, speed[::-1], atol=1e-6 * speed.max())
    # the shortest within the limits: the acceleration limit binds, closed form for min jerk
    dq = np.abs(X[1] - X[0])
    shortest = max(np.max(1.875 * dq / V), np.sqrt(np.max(10 / np.sqrt(3) * dq / A)))
    assert start == pytest.approx(shortest, rel=2e-4)


def test_two_hands_pace_by_the_hand_that_draws():
    # the second "hand" is the elbow: when only the hand draws, its speed follows the power law
    def two(q):
        q = np.atleast_2d(q)
        elbow = np.stack([L * np.cos(q[:, 0]), L * np.sin(q[:, 0]), 0 * q[:, 0]], 1)
        return np.concatenate([hands(q), elbow[:, None]], axis=1)

    X = ellipse_knots()
    drawing = np.tile([True, False], (len(X), 1))
    alone, _ = stroke(X)
    paced, _ = human_timing(X, 0, len(X) - 1, (), V, A, two, drawing)
    np.testing.assert_allclose(paced.positions, alone.positions, atol=1e-12)
    both, _ = human_timing(X, 0, len(X) - 1, (), V, A, two)
    assert not np.allclose(both.knot_times, alone.knot_times, atol=1e-4)


def test_the_timing_is_deterministic():
    X = ellipse_knots()
    a, _ = stroke(X)
    b, _ = stroke(X.copy())
    assert np.array_equal(a.positions, b.positions)
    assert np.array_equal(a.knot_times, b.knot_times)


def test_a_solved_gesture_keeps_its_comfort_limits_and_verifies():
    from optgesture.pipeline import solve

    spec = {
        "robot": "pr2",
        "object": {"primitive": "sphere", "size": 0.3, "centre": [0.6, 0.0, 0.79]},
        "sampling": {"n": 8},
        "timing": {"profile": "human", "comfort": {"velocity": 0.6, "acceleration": 0.4}},
    }
    result = solve(spec)
    assert result.verified, result.report.summary()
    m = result.report.metrics
    assert (m["comfort_velocity"], m["comfort_acceleration"]) == (0.6, 0.4)
    v, a = result.robot.velocity_limits, result.robot.acceleration_limits
    tm = result.timed
    assert m["peak_velocity_comfort"] == pytest.approx(np.max(np.abs(tm.velocities) / (0.6 * v)))
    assert np.max(np.abs(tm.accelerations) / (0.4 * a)) <= 1.0 + 1e-6
    assert max(m["peak_velocity_comfort"], m["peak_acceleration_comfort"]) >= 0.99


def test_a_stroke_that_turns_back_stops_at_its_turn():
    # out and back along a line (a hammer's swing): one piece would round the turn slowly
    x = np.concatenate([np.linspace(0.5, 0.7, 5), np.linspace(0.7, 0.5, 5)[1:]])
    X = ik(np.stack([x, 0.1 + 0 * x], axis=1))
    timed, _ = stroke(X)
    turn = timed.knot_times[4]
    np.testing.assert_allclose(timed.evaluate(turn, 1), 0.0, atol=1e-9)
    np.testing.assert_allclose(timed.evaluate(turn, 0), X[4], atol=1e-12)
    # out and back take the same time (one tempo, the same path), no hold at the turn
    out, back = stroke(X[:5])[0].duration, stroke(X[4:])[0].duration
    assert timed.duration == pytest.approx(out + back, rel=1e-3)


def test_a_near_still_clock_neither_overflows_nor_leaves_a_span_empty():
    """A hand all but still over half a piece (the say ball at 0.6x its size, comfort 0.8) made
    the smooth maxima overflow (``x ** 8`` of 1e40) and the quintic's uniform knots cover a
    stretch of clock with no sample (a NaN fit, a traceback from the pipeline)."""
    from optgesture.timing.clock import clocked, dense_parameters
    from optgesture.timing.path import joint_spline

    rate = np.array([1.0, 1e-60, 1e-290, 1.0])
    w = np.array([1e-250, 1.0, 2.0, 1e-250])
    out = gain._bounded(w, rate)
    assert np.isfinite(out).all() and (out >= w * (1 - 1e-12)).all()
    slow = w / rate  # the same smooth maximum in logs
    lb = np.log(slow.max() / gain.RANGE)
    logs = np.logaddexp(gain.SOFT * np.log(slow), gain.SOFT * lb) / gain.SOFT
    assert np.log(out / rate) == pytest.approx(logs, rel=1e-12, abs=1e-12)

    knots = np.linspace(0.0, 1.0, 6)
    X = np.column_stack([np.sin(3 * knots), knots**2])
    spline = joint_spline(knots, X, "cubic")
    grid = dense_parameters(knots)
    still = np.where(grid < 0.5, 1e-9, 1.0)  # the clock barely runs over the first half
    path = clocked(spline, grid, still, None, knots)
    q = path.state(np.linspace(0.0, 1.0, 101), 1.0)[0]
    assert np.isfinite(q).all()
    assert path.path(path.knot_clock) == pytest.approx(X, abs=1e-7)
