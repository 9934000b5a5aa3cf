"""Verification catches each kind of defect injected into a valid trajectory."""

import dataclasses

import numpy as np
import pytest

import optgesture
from optgesture.spec import spec_from_dict
from optgesture.verify import Tolerances, verify

from .utils import baseline_problem


@pytest.fixture(scope="module")
def base():  # the outline baseline: pairs closer than the separation, constrained
    # the time-optimal trajectory, at the limits: its figures (effort shares, the compression
    # that breaks both limits) are TOPP-RA's
    data = baseline_problem("pr2_box_outline")
    data["timing"] = dict(data.get("timing") or {}, profile="optimal")
    r = optgesture.solve(spec_from_dict(data, source="box.yaml"))
    assert r.verified, r.report.summary()
    return r


def dmin_of(r):
    d = r.loaded.spec.optimization.min_effector_distance
    return r.robot.config.min_effector_distance if d is None else d


def run(r, times=None, Q=None, V=None, A=None, goals=None, target_times=None, **kw):
    tm = r.timed
    args = {
        "position_mm": 5.0,
        "orientation_deg": None,
        "min_effector_distance": dmin_of(r),
        "requested_duration": None,
        "separation_target": dmin_of(r) + r.path.stats.attempts[-1].separation_margin,
    }
    renamed = {"position_tol_mm": "position_mm", "orientation_tol_deg": "orientation_deg"}
    projectors = kw.pop("image_projectors", None)
    args.update({renamed.get(k, k): v for k, v in kw.items()})
    samples = dataclasses.replace(
        tm,
        times=tm.times if times is None else times,
        positions=tm.positions if Q is None else Q,
        velocities=tm.velocities if V is None else V,
        accelerations=tm.accelerations if A is None else A,
    )
    return verify(
        r.robot,
        samples,
        r.goals if goals is None else goals,
        r.target_times if target_times is None else target_times,
        Tolerances(**args),
        projectors,
    )


def failed(report):
    return {c.name for c in report.failures}


def test_base_passes(base):
    rep = run(base)
    assert rep.passed, rep.summary()
    assert rep.summary() == "verified"
    assert len(rep.targets) == base.loaded.spec.sampling.n


def test_time_compressed_breaks_velocity_and_acceleration(base):
    tm = base.timed
    rep = run(base, times=tm.times / 2, V=tm.velocities * 2, A=tm.accelerations * 4)
    assert {"velocity_limits", "acceleration_limits"} <= failed(rep)


def test_effort_on_the_dense_samples(base):
    """The PR2's counterbalanced arms pass at ~28% of the effort limits; the same trajectory
    with gravity on the motors needs 165% (54 Nm on a 30 Nm shoulder lift), three times as
    fast, the inertial torques alone (x9) are over."""
    rep = run(base)
    effort = next(c for c in rep.checks if c.name == "effort")
    assert effort.passed and 0.1 < effort.value < 0.5
    assert rep.metrics["peak_effort_ratio"] == effort.value
    assert "(gravity counterbalanced)" in effort.detail
    r = base.robot
    dyn = r.config.dynamics.model_copy(update={"gravity": "motors"})
    heavy = dataclasses.replace(r, config=r.config.model_copy(update={"dynamics": dyn}))
    rep = run(dataclasses.replace(base, robot=heavy))
    effort = next(c for c in rep.checks if c.name == "effort")
    assert failed(rep) == {"effort"} and effort.value > 1.5
    assert "shoulder_lift_joint at t = " in effort.detail
    tm = base.timed
    fast = run(base, times=tm.times / 3, V=tm.velocities * 3, A=tm.accelerations * 9)
    assert "effort" in failed(fast)


def test_joint_beyond_its_limit(base):
    Q = base.timed.positions.copy()
    j = int(np.flatnonzero(np.isfinite(base.robot.upper))[0])
    Q[len(Q) // 2, j] = base.robot.upper[j] + 0.01
    assert "position_limits" in failed(run(base, Q=Q))


def test_velocities_inconsistent_with_positions(base):
    V = base.timed.velocities.copy()
    V[:, 0] += 0.5
    assert "consistency" in failed(run(base, V=V))


def test_targets_moved(base):
    g = base.goals
    moved = dataclasses.replace(g, positions=g.positions + np.array([0.0, 0.0, 0.02]))
    rep = run(base, goals=moved)
    assert "position_tracking" in failed(rep)
    assert rep.metrics["position_error_max_mm"] >= 19.0


def test_wrong_target_times(base):
    rep = run(base, target_times=base.target_times[::-1])
    assert "position_tracking" in failed(rep)


def test_hands_too_close(base):
    rep = run(base, min_effector_distance=0.5, separation_target=0.5)
    assert "effector_distance" in failed(rep)


def test_duration_mismatch(base):
    rep = run(base, requested_duration=base.timed.duration + 0.5)
    assert failed(rep) == {"duration"}
    assert run(base, requested_duration=base.timed.duration).passed


def test_orientation_threshold(base):
    worst = run(base).metrics["orientation_error_max_deg"]
    assert run(base, orientation_tol_deg=worst + 0.1).passed
    assert "orientation_tracking" in failed(run(base, orientation_tol_deg=worst - 0.1))


def test_nan_and_sparse_grid(base):
    Q = base.timed.positions.copy()
    Q[3, 2] = np.nan
    assert "finite" in failed(run(base, Q=Q))
    tm = base.timed
    rep = run(
        base,
        times=tm.times[::4],
        Q=tm.positions[::4],
        V=tm.velocities[::4],
        A=tm.accelerations[::4],
    )
    assert "time_grid" in failed(rep)  # 50 Hz is too sparse


def test_separation_allowance_only_for_close_pairs(base):
    rep = run(base)
    g = base.goals
    gap = np.linalg.norm(g.positions[:, 0] - g.positions[:, 1], axis=1)
    sep = dmin_of(base) + base.path.stats.attempts[-1].separation_margin
    for t in rep.targets:
        close = gap[t["tuple"]] < sep
        assert t["constrained"] == close
        expected = 5.0 + (1e3 * (sep - gap[t["tuple"]]) if close else 0.0)
        assert t["tolerance_mm"] == pytest.approx(expected)


def test_constrained_pair_shares_one_shortfall(base):
    """Each hand of a constrained tuple missing by almost the full shortfall (together twice
    what the separation explains) fails, though each error alone is within its tolerance."""
    g = base.goals
    gap = np.linalg.norm(g.positions[:, 0] - g.positions[:, 1], axis=1)
    sep = dmin_of(base) + base.path.stats.attempts[-1].separation_margin
    m = int(np.argmin(gap))
    assert gap[m] < sep
    pos = g.positions.copy()
    short = sep - gap[m]
    # both goals shifted the same way (the gap, so the allowance, is unchanged): each hand now
    # misses by 0.95 of the full shortfall, together by 1.9 of it
    pos[m] += np.array([0.0, 0.0, 0.95 * short])
    rep = run(base, goals=dataclasses.replace(g, positions=pos))
    errs = [t for t in rep.targets if t["tuple"] == m]
    assert all(t["position_error_mm"] <= t["tolerance_mm"] for t in errs)
    assert "position_tracking" in failed(rep)


def test_check_names_are_one_enum_written_as_plain_strings(base):
    import json

    from optgesture.verify import Check, CheckName

    rep = run(base)
    assert all(type(c.name) is CheckName for c in rep.checks)
    names = [c.name for c in rep.checks]
    assert [n.value for n in names] == json.loads(json.dumps(names))
    assert Check("effort", True, 0.0, 1.0, "").name is CheckName.EFFORT  # a spelling coerces
    with pytest.raises(ValueError, match="effrot"):
        Check("effrot", True, 0.0, 1.0, "")
    assert rep.check(CheckName.EFFORT) is not None and rep.failed() == frozenset()
    late = run(base, requested_duration=base.timed.duration + 0.5)
    assert late.failed() == {CheckName.DURATION}
