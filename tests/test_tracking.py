"""The hands apart and at their targets: allowances, per-goal errors, the tracking checks."""

import dataclasses

import numpy as np
import pytest

from optgesture.goals.goalset import GoalSet
from optgesture.verify import CheckName, Tolerances
from optgesture.verify.tracking import allowances, distance_check, target_errors, tracking_checks

from .utils import failed, reverify, separation_of

SEP = 0.30  # [m] the separation planned


def _goals(positions):
    P = np.asarray(positions, float)
    M, n = P.shape[:2]
    rot = np.tile(np.eye(3), (M, n, 1, 1))
    return GoalSet(P, rot, np.tile([0.0, 0.0, -1.0], (M, n, 1)), np.arange(M * n).reshape(M, n))


def test_two_goals_10_mm_closer_than_the_separation_allow_10_mm():
    goals = _goals(
        [
            [[0.5, 0.145, 0.8], [0.5, -0.145, 0.8]],  # 290 mm apart: 10 mm short
            [[0.5, 0.175, 0.8], [0.5, -0.175, 0.8]],  # 350 mm: free
        ]
    )
    a = allowances(goals, SEP)
    assert a.shape == (2, 2)
    assert np.allclose(a, [[0.010, 0.010], [0.0, 0.0]], atol=1e-12)


def test_three_hands_take_the_largest_shortfall_of_their_pairs():
    # hand 0 is 20 mm short of hand 1 and 5 mm of hand 2; hands 1 and 2 are far apart
    goals = _goals([[[0.0, 0.0, 0.0], [0.28, 0.0, 0.0], [0.0, 0.295, 0.0]]])
    assert np.allclose(allowances(goals, SEP), [[0.020, 0.020, 0.005]], atol=1e-12)


def test_errors_at_goals_3_mm_above_the_hands(pr2):
    rng = np.random.default_rng(1)
    angles = np.array([pr2.clip(pr2.rest + rng.uniform(-0.2, 0.2, pr2.nv)) for _ in range(2)])
    poses = [pr2.frame_poses(a) for a in angles]
    pos = np.array([[T.translation + [0.0, 0.0, 0.003] for T in ps] for ps in poses])
    rot = np.array([[T.rotation for T in ps] for ps in poses])
    normals = -np.einsum("mnij,nj->mni", rot, pr2.approach_axes)  # the approach axes, exact
    goals = GoalSet(pos, rot, normals, np.arange(4).reshape(2, 2))
    tol = Tolerances(position_mm=5.0, orientation_deg=1.0, min_effector_distance=0.0)
    targets, allowance = target_errors(pr2, goals, np.array([0.5, 1.0]), angles, tol, None)
    assert [(t["tuple"], t["end_effector"]) for t in targets] == [
        (0, "left"),
        (0, "right"),
        (1, "left"),
        (1, "right"),
    ]
    for t in targets:
        assert t["position_error_mm"] == pytest.approx(3.0, abs=1e-9)
        assert t["orientation_error_deg"] == pytest.approx(0.0, abs=1e-5)
        assert not t["constrained"] and t["tolerance_mm"] == 5.0
    checks, figures = tracking_checks(targets, allowance, tol)
    assert [c.name for c in checks] == [CheckName.POSITION_TRACKING, CheckName.ORIENTATION_TRACKING]
    assert all(c.passed for c in checks)
    assert figures["position_error_max_free_mm"] == pytest.approx(3.0, abs=1e-9)
    tight = dataclasses.replace(tol, position_mm=2.5)
    targets, allowance = target_errors(pr2, goals, np.array([0.5, 1.0]), angles, tight, None)
    assert not tracking_checks(targets, allowance, tight)[0][0].passed


def _pair(errors, allowance_mm, tol_mm=5.0):
    targets = [
        {
            "tuple": 0,
            "end_effector": hand,
            "position_error_mm": e,
            "judged_error_mm": e,
            "orientation_error_deg": 0.0,
            "constrained": allowance_mm > 0,
            "tolerance_mm": tol_mm + allowance_mm,
        }
        for hand, e in zip(("left", "right"), errors, strict=True)
    ]
    tol = Tolerances(position_mm=tol_mm, orientation_deg=None, min_effector_distance=SEP)
    return tracking_checks(targets, np.full((1, 2), 1e-3 * allowance_mm), tol)[0][0]


def test_a_constrained_pair_shares_its_shortfall():
    # 10 mm short, 5 mm each: each hand may miss by 15 mm, both together by 20 mm
    assert _pair((12.0, 7.0), 10.0).passed
    shared = _pair((12.0, 12.0), 10.0)  # each within 15, together 24 > 20
    assert not shared.passed and "2 over tolerance (left #0, right #0)" in shared.detail
    assert not _pair((16.0, 0.0), 10.0).passed  # one hand alone over its own
    assert not _pair((6.0, 0.0), 0.0).passed  # free: 5 mm


def test_distance_check_on_the_dense_samples(pr2):
    Q = np.tile(pr2.rest, (3, 1))
    left, right = (T.translation for T in pr2.frame_poses(pr2.rest))
    d = float(np.linalg.norm(left - right))
    T = np.array([0.0, 0.1, 0.2])
    for need, passes in ((d, True), (d + 0.9e-3, True), (d + 1.1e-3, False)):
        check, dmin = distance_check(pr2, T, Q, Tolerances(5.0, None, need))
        assert dmin == pytest.approx(d, abs=1e-12) and check.passed is passes


# --- defects injected into a solved trajectory ----------------------------------------------


def test_targets_moved(optimal_box):
    g = optimal_box.goals
    moved = dataclasses.replace(g, positions=g.positions + np.array([0.0, 0.0, 0.02]))
    rep = reverify(optimal_box, goals=moved)
    assert "position_tracking" in failed(rep)
    assert rep.metrics["position_error_max_mm"] >= 19.0


def test_hands_too_close(optimal_box):
    rep = reverify(optimal_box, min_effector_distance=0.5, separation_target=0.5)
    assert "effector_distance" in failed(rep)


def test_orientation_threshold(optimal_box):
    worst = reverify(optimal_box).metrics["orientation_error_max_deg"]
    assert reverify(optimal_box, orientation_tol_deg=worst + 0.1).passed
    assert "orientation_tracking" in failed(reverify(optimal_box, orientation_tol_deg=worst - 0.1))


def test_separation_allowance_only_for_close_pairs(optimal_box):
    base = optimal_box
    rep = reverify(base)
    g = base.goals
    gap = np.linalg.norm(g.positions[:, 0] - g.positions[:, 1], axis=1)
    sep = separation_of(base) + base.path.stats.attempts[-1].separation_margin
    for t in rep.targets:
        close = gap[t["tuple"]] < sep
        assert t["constrained"] == close
        expected = 5.0 + (1e3 * (sep - gap[t["tuple"]]) if close else 0.0)
        assert t["tolerance_mm"] == pytest.approx(expected)


def test_constrained_pair_shares_one_shortfall(optimal_box):
    """Each hand of a constrained tuple missing by almost the full shortfall (together twice
    what the separation explains) fails, though each error alone is within its tolerance."""
    base = optimal_box
    g = base.goals
    gap = np.linalg.norm(g.positions[:, 0] - g.positions[:, 1], axis=1)
    sep = separation_of(base) + base.path.stats.attempts[-1].separation_margin
    m = int(np.argmin(gap))
    assert gap[m] < sep
    pos = g.positions.copy()
    short = sep - gap[m]
    # both goals shifted the same way (the gap, so the allowance, is unchanged): each hand now
    # misses by 0.95 of the full shortfall, together by 1.9 of it
    pos[m] += np.array([0.0, 0.0, 0.95 * short])
    rep = reverify(base, goals=dataclasses.replace(g, positions=pos))
    errs = [t for t in rep.targets if t["tuple"] == m]
    assert all(t["position_error_mm"] <= t["tolerance_mm"] for t in errs)
    assert "position_tracking" in failed(rep)
