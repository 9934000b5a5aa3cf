"""Tests of optgesture.timing.retime and timing.optimal (TOPP-RA retiming of knot paths)."""

from __future__ import annotations

import numpy as np
import pytest

from optgesture.errors import RetimingError
from optgesture.timing import TimedPath, retime
from optgesture.timing.path import make_trajectory

TOL = 1e-6
VMAX7 = np.array([1.5, 1.5, 1.7, 1.7, 2.2, 2.3, 2.3])
AMAX7 = np.array([3.0, 3.0, 4.0, 4.0, 5.0, 6.0, 6.0])


def limits(nv: int) -> tuple[np.ndarray, np.ndarray]:
    return np.tile(VMAX7, nv // 7), np.tile(AMAX7, nv // 7)


def smooth_path(n_knots: int, nv: int, seed: int, amplitude: float = 0.4) -> np.ndarray:
    """Knots sampled on a random sum of sinusoids (smooth, a few rad long)."""
    rng = np.random.default_rng(seed)
    u = np.linspace(0.0, 1.0, n_knots)[:, None]
    q = rng.uniform(-1.0, 1.0, nv)
    for _ in range(3):
        amp, freq, phase = rng.normal(size=nv), rng.uniform(0.3, 1.5, nv), rng.uniform(0, 6, nv)
        q = q + amplitude * amp * np.sin(2 * np.pi * freq * u + phase)
    return q


def max_ratio(r: TimedPath, vmax: np.ndarray, amax: np.ndarray) -> tuple[float, float]:
    return float(np.max(np.abs(r.velocities) / vmax)), float(np.max(np.abs(r.accelerations) / amax))


CASES = [(16, 7, 0), (16, 7, 1), (16, 14, 2), (24, 14, 3), (8, 7, 4), (40, 7, 5)]


@pytest.fixture(scope="module", params=CASES, ids=lambda c: f"K{c[0]}-nv{c[1]}-seed{c[2]}")
def case(request: pytest.FixtureRequest) -> tuple[np.ndarray, np.ndarray, np.ndarray, TimedPath]:
    n_knots, nv, seed = request.param
    q = smooth_path(n_knots, nv, seed)
    vmax, amax = limits(nv)
    return q, vmax, amax, retime(q, vmax, amax)


def test_limits_hold_on_dense_grid(case) -> None:
    _, vmax, amax, r = case
    rv, ra = max_ratio(r, vmax, amax)
    assert rv <= 1 + TOL and ra <= 1 + TOL
    assert 0.9 < r.limit_scale <= 1.0


def test_minimal_duration_saturates_a_limit(case) -> None:
    _, vmax, amax, r = case
    assert max(max_ratio(r, vmax, amax)) >= 0.98
    assert r.duration == r.minimal_duration and r.duration_feasible
    assert r.requested_duration is None


def test_passes_knots_at_knot_times(case) -> None:
    q, _, _, r = case
    assert r.knot_times.shape == (q.shape[0],)
    assert r.knot_times[0] == 0.0 and r.knot_times[-1] == pytest.approx(r.duration, abs=1e-9)
    assert np.all(np.diff(r.knot_times) > 0)
    np.testing.assert_allclose(r.evaluate(r.knot_times), q, atol=1e-6, rtol=0)


def test_starts_and_ends_at_rest(case) -> None:
    _, _, _, r = case
    assert np.all(np.abs(r.velocities[[0, -1]]) < 1e-6)
    assert np.all(np.abs(r.evaluate(np.array([0.0, r.duration]), 1)) < 1e-6)


def test_dense_grid(case) -> None:
    q, _, _, r = case
    assert r.times[0] == 0.0 and r.times[-1] == r.duration
    steps = np.diff(r.times)
    assert np.all(steps <= 1 / 200.0 + 1e-12) and np.ptp(steps) < 1e-12
    assert r.positions.shape == r.velocities.shape == r.accelerations.shape
    assert r.positions.shape == (r.times.size, q.shape[1])
    np.testing.assert_allclose(r.positions[[0, -1]], q[[0, -1]], atol=1e-9)
    with pytest.raises(ValueError):
        r.positions[0, 0] = 1.0  # read-only


def test_samples_are_consistent(case) -> None:
    _, vmax, amax, r = case
    dt = r.times[1] - r.times[0]
    # central differences of positions give velocities (error ~ jerk * dt^2)
    dq = (r.positions[2:] - r.positions[:-2]) / (2 * dt)
    np.testing.assert_allclose(dq, r.velocities[1:-1], atol=2e-3 * vmax.max(), rtol=0)
    # integrating accelerations (piecewise continuous) gives velocities back
    dv = np.cumsum(0.5 * (r.accelerations[1:] + r.accelerations[:-1]) * dt, axis=0)
    np.testing.assert_allclose(dv, r.velocities[1:], atol=2e-2 * vmax.max(), rtol=0)
    np.testing.assert_array_equal(r.evaluate(r.times, 2), r.accelerations)


def test_vectorized_trajectory_matches_toppra(case) -> None:
    from toppra.parametrizer import ParametrizeConstAccel

    _, _, _, r = case
    traj = r.trajectory
    reference = ParametrizeConstAccel(traj._path, traj._ss, traj._velocities)
    mine = make_trajectory(traj._path, traj._ss, traj._velocities)
    t = np.random.default_rng(0).uniform(0, r.duration, 300)
    for order in (0, 1, 2):
        np.testing.assert_allclose(mine(t, order), reference(t, order), rtol=0, atol=1e-12)


def test_requested_longer_duration_is_exact() -> None:
    q = smooth_path(16, 14, 7)
    vmax, amax = limits(14)
    fastest = retime(q, vmax, amax)
    for factor in (1.0, 1.0 + 1e-7, 1.37, 3.0):
        wanted = fastest.minimal_duration * factor
        r = retime(q, vmax, amax, duration=wanted)
        assert r.duration_feasible and r.requested_duration == wanted
        assert abs(r.duration - wanted) <= 1e-9 and r.times[-1] == r.duration
        assert abs(r.trajectory.duration - wanted) <= 1e-9
        assert r.minimal_duration == fastest.minimal_duration
        rv, ra = max_ratio(r, vmax, amax)
        assert rv <= 1 + TOL and ra <= 1 + TOL
        np.testing.assert_allclose(r.evaluate(r.knot_times), q, atol=1e-6, rtol=0)
        np.testing.assert_allclose(r.knot_times, fastest.knot_times * factor, rtol=1e-9)
    slow = retime(q, vmax, amax, duration=3 * fastest.minimal_duration)
    assert np.max(np.abs(slow.velocities)) == pytest.approx(
        np.max(np.abs(fastest.evaluate(slow.times / 3, 1))) / 3, rel=1e-9
    )


def test_requested_too_short_duration_returns_minimal() -> None:
    q = smooth_path(16, 7, 8)
    vmax, amax = limits(7)
    fastest = retime(q, vmax, amax)
    r = retime(q, vmax, amax, duration=0.5 * fastest.minimal_duration)
    assert not r.duration_feasible
    assert r.duration == r.minimal_duration == fastest.minimal_duration
    assert r.requested_duration == 0.5 * fastest.minimal_duration
    np.testing.assert_array_equal(r.positions, fastest.positions)
    # within the 1e-6 relative tolerance: feasible, time-optimal trajectory
    near = retime(q, vmax, amax, duration=fastest.minimal_duration * (1 - 5e-7))
    assert near.duration_feasible and near.duration == fastest.minimal_duration


def test_deterministic() -> None:
    q = smooth_path(16, 14, 9)
    vmax, amax = limits(14)
    a, b = retime(q, vmax, amax, duration=9.0), retime(q, vmax, amax, duration=9.0)
    for name in ("times", "positions", "velocities", "accelerations", "knot_times"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert (a.duration, a.minimal_duration, a.limit_scale) == (
        b.duration,
        b.minimal_duration,
        b.limit_scale,
    )


def test_two_knots() -> None:
    vmax, amax = limits(7)
    q = np.stack([np.zeros(7), np.linspace(0.2, 1.0, 7)])
    r = retime(q, vmax, amax)
    assert max(max_ratio(r, vmax, amax)) >= 0.98 and max(max_ratio(r, vmax, amax)) <= 1 + TOL
    np.testing.assert_allclose(r.evaluate(r.knot_times), q, atol=1e-9)
    np.testing.assert_allclose(r.knot_times, [0.0, r.duration])
    # a short rest-to-rest move of joint 6 only (acceleration bound: T >= 2 sqrt(d / a))
    q = np.zeros((2, 7))
    q[1, 6] = 0.01
    r = retime(q, vmax, amax)
    assert 2 * np.sqrt(0.01 / amax[6]) <= r.duration <= 1.6 * 2 * np.sqrt(0.01 / amax[6])
    assert np.max(np.abs(r.velocities[:, :6])) == 0.0


def test_repeated_knots() -> None:
    vmax, amax = limits(7)
    q = smooth_path(10, 7, 10)
    rep = np.repeat(q, [1, 2, 1, 1, 3, 1, 1, 1, 1, 2], axis=0)
    r, ref = retime(rep, vmax, amax), retime(q, vmax, amax)
    assert r.knot_times.shape == (rep.shape[0],)
    np.testing.assert_allclose(r.evaluate(r.knot_times), rep, atol=1e-6, rtol=0)
    assert r.knot_times[1] == r.knot_times[2] and r.knot_times[-1] == r.knot_times[-2]
    np.testing.assert_allclose(np.unique(r.knot_times), ref.knot_times, rtol=1e-12)
    assert r.duration == pytest.approx(ref.duration, rel=1e-12)


def test_all_knots_identical_is_stationary() -> None:
    vmax, amax = limits(7)
    q = np.tile(np.linspace(-1, 1, 7), (4, 1))
    r = retime(q, vmax, amax)
    assert r.duration == r.minimal_duration == 0.0 and r.times.shape == (1,)
    np.testing.assert_array_equal(r.positions, q[:1])
    r = retime(q, vmax, amax, duration=2.0, rate=10.0)
    assert r.duration == 2.0 and r.times.size == 21 and r.duration_feasible
    assert np.all(r.velocities == 0.0) and np.all(r.accelerations == 0.0)
    np.testing.assert_allclose(r.evaluate(r.knot_times), q)


def test_knot_params() -> None:
    vmax, amax = limits(7)
    q = smooth_path(12, 7, 11)
    params = np.linspace(0.0, 1.0, 12) ** 1.3
    r = retime(q, vmax, amax, knot_params=params)
    shifted = retime(q, vmax, amax, knot_params=5.0 * params + 2.0)
    np.testing.assert_allclose(shifted.positions, r.positions, atol=1e-12)
    np.testing.assert_allclose(r.evaluate(r.knot_times), q, atol=1e-6, rtol=0)
    assert max(max_ratio(r, vmax, amax)) <= 1 + TOL


@pytest.mark.parametrize("scale", [1e-5, 1e-2, 30.0])
def test_scale_robustness(scale: float) -> None:
    vmax, amax = limits(7)
    q = smooth_path(12, 7, 12) * scale
    r = retime(q, vmax, amax, rate=max(200.0, 100.0 / retime(q, vmax, amax).duration))
    rv, ra = max_ratio(r, vmax, amax)
    assert rv <= 1 + TOL and ra <= 1 + TOL and max(rv, ra) >= 0.9
    np.testing.assert_allclose(r.evaluate(r.knot_times), q, atol=1e-6 * max(1, scale))


def test_rate() -> None:
    vmax, amax = limits(7)
    q = smooth_path(8, 7, 13)
    r = retime(q, vmax, amax, duration=2.0 * retime(q, vmax, amax).duration, rate=7.0)
    assert r.times[-1] == r.duration
    assert r.times.size == int(np.ceil(r.duration * 7.0)) + 1


Q = smooth_path(6, 7, 14)
V, A = limits(7)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"knots": np.where(np.eye(6, 7) > 0, np.nan, Q)}, "non-finite"),
        ({"knots": Q[:1]}, "K >= 2"),
        ({"knots": Q[0]}, "shape"),
        ({"knots": "abc"}, "numeric"),
        ({"velocity_limits": V[:6]}, "velocity_limits must have shape"),
        ({"acceleration_limits": np.append(A, 1.0)}, "acceleration_limits must have shape"),
        ({"velocity_limits": np.where(np.arange(7) == 2, 0.0, V)}, "> 0"),
        ({"acceleration_limits": -A}, "> 0"),
        ({"velocity_limits": np.full(7, np.inf)}, "finite"),
        ({"duration": 0.0}, "duration"),
        ({"duration": -1.0}, "duration"),
        ({"duration": float("nan")}, "duration"),
        ({"duration": 1e5}, "1e\\+05 s at 200 Hz would be 20000001 samples, more than 1000000"),
        ({"duration": 2e4, "rate": 100.0}, "2000001 samples"),
        ({"rate": 0.0}, "rate"),
        ({"rate": float("inf")}, "rate"),
        ({"knot_params": np.linspace(0, 1, 5)}, "knot_params must have shape"),
        ({"knot_params": np.linspace(1, 0, 6)}, "non-decreasing"),
        ({"knot_params": np.array([0, 0.2, 0.2, 0.5, 0.8, 1])}, "distinct knots"),
        ({"knot_params": np.array([0, 0.2, np.nan, 0.5, 0.8, 1])}, "non-finite"),
    ],
)
def test_errors(kwargs: dict, match: str) -> None:
    args = {"knots": Q, "velocity_limits": V, "acceleration_limits": A} | kwargs
    with pytest.raises(RetimingError, match=match) as info:
        retime(**args)
    assert "\n" not in str(info.value)
    with pytest.raises(RetimingError):
        retime(Q, V, A).evaluate(0.0, order=3)


def test_pchip_stays_between_neighbouring_knots():
    rng = np.random.default_rng(11)
    knots = np.cumsum(rng.normal(0.0, 0.4, (12, 7)), axis=0)
    v, a = np.full(7, 2.0), np.full(7, 4.0)
    for kind, contained in (("pchip", True), ("cubic", False)):
        tp = retime(knots, v, a, interpolation=kind)
        seg = np.searchsorted(tp.knot_times, tp.times, side="right") - 1
        seg = np.clip(seg, 0, len(knots) - 2)
        lo = np.minimum(knots[seg], knots[seg + 1]) - 1e-9
        hi = np.maximum(knots[seg], knots[seg + 1]) + 1e-9
        inside = np.all((tp.positions >= lo) & (tp.positions <= hi))
        assert inside == contained
        assert np.allclose(tp.evaluate(tp.knot_times), knots, atol=1e-6)


def test_unknown_interpolation():
    with pytest.raises(RetimingError, match="unknown interpolation 'linear'; valid ones are"):
        retime(
            np.zeros((3, 2)) + [[0, 0], [1, 1], [2, 0]],
            np.ones(2),
            np.ones(2),
            interpolation="linear",
        )


def test_toppra_velocities_are_remembered_per_path_and_limits(monkeypatch):
    import importlib

    module = importlib.import_module("optgesture.timing.optimal")
    rng = np.random.default_rng(7)
    q = np.cumsum(rng.uniform(-0.2, 0.2, (10, 7)), axis=0)
    calls = []
    real = module.toppra_velocities
    monkeypatch.setattr(module, "toppra_velocities", lambda *a: calls.append(1) or real(*a))
    memo: dict = {}
    first = retime(q, VMAX7, AMAX7, duration=6.0, memo=memo)
    n = len(calls)  # one TOPP-RA run per limit scale tried
    again = retime(q, VMAX7, AMAX7, duration=7.0, memo=memo)  # the same optimum, rescaled
    assert n >= 1 and len(calls) == n
    other = retime(q, VMAX7 * 0.9, AMAX7, memo=memo)  # other limits: TOPP-RA again
    assert len(calls) > n
    n = len(calls)
    retime(q + 1e-9, VMAX7, AMAX7, memo=memo)  # another path: again
    assert len(calls) > n
    n = len(calls)
    fresh = retime(q, VMAX7, AMAX7, duration=7.0)  # no memo: computed anew, the same result
    assert len(calls) > n
    np.testing.assert_array_equal(again.positions, fresh.positions)
    np.testing.assert_array_equal(again.knot_times, fresh.knot_times)
    assert first.minimal_duration == again.minimal_duration > other.minimal_duration * 0.8


# A Pepper retraction (two free knots, then rest) on which toppra's seidel solver fails at the
# grid point 1.6e-5 from the end ("controllable set at step 66 / 68 can't be computed").
PEPPER_RETRACTION = np.array(
    [
        [0.30932819066991046, 0.2696216017642337, -0.6267479277189817, -1.315194623178686,
         -0.15707813051396996, 0.5469294819167642, -0.05872664007493089, 0.9853267686589797,
         1.3006325299045574, 0.07689923008363501],
        [0.5254859896648555, 0.18553288268988424, -0.9010280933410519, -1.1232668795533143,
         -0.0792362290747209, 0.6354553754073341, -0.0767239502829035, 1.0725019079503457,
         1.1181468272434703, 0.034321190802979566],
        [0.8, 0.15, -1.2, -0.9, 0.0, 0.8, -0.15, 1.2, 0.9, 0.0],
    ]
)  # fmt: skip
PEPPER_VMAX = np.array([3.66999, 4.61378, 3.66999, 4.61378, 8.69175] * 2)
PEPPER_AMAX = np.full(10, 4.0)


def test_a_path_toppra_fails_on_is_timed_on_the_near_uniform_grid(caplog):
    import logging

    with caplog.at_level(logging.INFO, logger="optgesture.timing.optimal"):
        r = retime(PEPPER_RETRACTION, PEPPER_VMAX, PEPPER_AMAX)
    vr, ar = max_ratio(r, PEPPER_VMAX, PEPPER_AMAX)
    assert vr <= 1 + TOL and ar <= 1 + TOL and max(vr, ar) > 0.99  # time-optimal: one saturates
    np.testing.assert_allclose(r.positions[[0, -1]], PEPPER_RETRACTION[[0, -1]], atol=1e-9)
    np.testing.assert_allclose(r.velocities[[0, -1]], 0.0, atol=1e-9)
    fell_back = "near-uniform" in caplog.text
    # toppra 0.6 fails on the refined grid here; should a later one not, nothing is retried
    assert fell_back == (not _refined_grid_works(PEPPER_RETRACTION))


def _refined_grid_works(q: np.ndarray) -> bool:
    """Whether TOPP-RA times ``q`` on the refined grid (the fallback made impossible)."""
    import importlib

    module = importlib.import_module("optgesture.timing.optimal")
    real = module.build_path
    module.build_path = lambda *a: real(*a[:5], True)
    try:
        retime(q, PEPPER_VMAX, PEPPER_AMAX)
    except RetimingError:
        return False
    finally:
        module.build_path = real
    return True


def test_fallback_grid_only_after_a_failure(monkeypatch):
    import importlib

    module = importlib.import_module("optgesture.timing.optimal")
    real = module.toppra_velocities
    grids = []

    def refuse_refined(path, vlim, alim):
        grids.append(len(path.gridpoints))
        if 1.0 - path.gridpoints[-2] < 1e-3 * (1.0 - path.gridpoints[-3]) * 10:
            raise RetimingError("TOPP-RA failed: refused in the test")
        return real(path, vlim, alim)

    q = smooth_path(12, 7, 3)
    plain = retime(q, VMAX7, AMAX7, duration=8.0)
    monkeypatch.setattr(module, "toppra_velocities", refuse_refined)
    again = retime(q, VMAX7, AMAX7, duration=8.0)
    assert len(grids) >= 2 and grids[1] < grids[0]  # the refined grid, then the plain one
    vr, ar = max_ratio(again, VMAX7, AMAX7)
    assert vr <= 1 + TOL and ar <= 1 + TOL
    assert again.duration == pytest.approx(8.0, abs=1e-9)
    # the refined ends time the start and stop more finely: the optimum is no longer there
    assert plain.minimal_duration <= again.minimal_duration * (1 + 1e-3)
    np.testing.assert_allclose(again.evaluate(again.knot_times), q, atol=1e-6)
