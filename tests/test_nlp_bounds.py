"""The bounds of one solve: the knots' joint bounds, the steps', the collision slots'."""

import numpy as np
import pytest

from optgesture.nlp.bounds import collision_slots, joint_bounds, step_bounds
from optgesture.spec.optimization import OptimizationSpec


def test_joint_bounds_keep_a_margin_inside_the_limits(pr2):
    lbx, ubx = joint_bounds(pr2, OptimizationSpec(limit_margin=0.05), 3, 0, None)
    assert lbx.shape == ubx.shape == (3 * pr2.nv,)
    lo, hi = lbx.reshape(3, pr2.nv), ubx.reshape(3, pr2.nv)
    finite = np.isfinite(pr2.lower)
    assert np.allclose(lo[:, finite], pr2.lower[finite] + 0.05)
    assert np.allclose(hi[:, finite], pr2.upper[finite] - 0.05)
    assert np.all(np.isinf(lo[:, ~finite]))  # continuous joints stay free


def test_the_margin_is_at_most_a_quarter_of_a_joints_range(pr2):
    lbx, ubx = joint_bounds(pr2, OptimizationSpec(limit_margin=0.5), 1, 0, None)
    j = 1  # l_shoulder_lift_joint [-0.5236, 1.3963]: a quarter of its range is 0.48 rad
    quarter = 0.25 * (1.3963 + 0.5236)
    assert lbx[j] == pytest.approx(-0.5236 + quarter) and ubx[j] == pytest.approx(1.3963 - quarter)
    assert lbx[0] == pytest.approx(pr2.lower[0] + 0.5)  # the pan's range is 3 rad: 0.5


def test_phases_hold_the_first_and_last_knots_at_rest(pr2):
    fixed = np.full((4, pr2.nv), np.nan)
    fixed[1, 0] = 0.4
    lbx, ubx = joint_bounds(pr2, OptimizationSpec(), 4, 1, fixed)
    lo, hi = lbx.reshape(4, pr2.nv), ubx.reshape(4, pr2.nv)
    assert np.array_equal(lo[0], pr2.rest) and np.array_equal(hi[-1], pr2.rest)
    assert lo[1, 0] == hi[1, 0] == 0.4
    assert np.all(lo[2] < hi[2])  # the free knots are free
    lbx, ubx = joint_bounds(pr2, OptimizationSpec(), 4, 0, fixed)  # no phases: only `fixed`
    assert lbx[pr2.nv] == ubx[pr2.nv] == 0.4 and lbx[0] < ubx[0]


def test_step_bounds(pr2):
    limit = np.linspace(0.1, 0.2, pr2.nv)
    assert step_bounds(None, 5, 0, pr2.nv).shape == (pr2.nv, 0)
    rows = step_bounds(limit, 5, 0, pr2.nv)
    assert rows.shape == (pr2.nv, 4) and np.all(rows == limit[:, None])
    with_phases = step_bounds(limit, 6, 1, pr2.nv)  # segments 0 and 4: the phases'
    assert np.all(np.isinf(with_phases[:, [0, 4]]))
    assert np.all(with_phases[:, 1:4] == limit[:, None])


def test_collision_slots_take_the_rows_of_least_slack():
    nv, K, S = 2, 3, 2
    X0 = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    a, b = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    rows = [
        (0, a, b, -3.0),  # segment 0: slack 0 + 0 + 3 = 3
        (0, a, b, -1.0),  # slack 1
        (0, 2 * a, b, -0.5),  # slack 0.5: the least
        (1, a, b, 0.5),  # segment 1: 1 + 1 - 0.5 = 1.5
    ]
    P, lb = collision_slots(rows, S, K, nv, X0)
    assert P.shape == (2 * nv, S * (K - 1)) and lb.shape == (S, K - 1)
    assert lb[:, 0].tolist() == [-0.5, -1.0]  # the two tightest of segment 0, tightest first
    assert np.array_equal(P[:, 0], [2.0, 0.0, 0.0, 1.0]) and np.array_equal(P[:, 1], [*a, *b])
    assert lb[0, 1] == 0.5 and lb[1, 1] == -np.inf  # an unused slot: no bound, zero row
    assert not P[:, 3].any()
