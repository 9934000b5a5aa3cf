"""Inverse kinematics of the goal positions: each tuple's angles, within the joint limits."""

import numpy as np
import pytest

from optgesture.nlp.ik import solve_ik

from .utils import reachable_goals


def test_ik_reaches_positions(pr2):
    goals = reachable_goals(pr2, 5, seed=7, spread=0.3)
    ik = solve_ik(pr2, goals.positions, None)
    assert ik.position_error.max() < 1e-5
    for m in range(5):
        for e, T in enumerate(pr2.frame_poses(ik.angles[m])):
            assert np.linalg.norm(T.translation - goals.positions[m, e]) < 1e-5
    assert np.all(ik.angles >= pr2.lower) and np.all(ik.angles <= pr2.upper)


def test_ik_reaches_approach_directions_too(pr2):
    goals = reachable_goals(pr2, 3, seed=8, spread=0.2)
    ik = solve_ik(pr2, goals.positions, -goals.normals, max_iterations=200)
    for m in range(3):
        for e, T in enumerate(pr2.frame_poses(ik.angles[m])):
            axis = T.rotation @ pr2.approach_axes[e]
            angle = np.arccos(np.clip(axis @ -goals.normals[m, e], -1.0, 1.0))
            assert angle == pytest.approx(ik.axis_error[m, e], abs=1e-6)
            assert angle < 1e-2 and np.linalg.norm(T.translation - goals.positions[m, e]) < 1e-3


def test_a_goal_out_of_reach_reports_its_residual(pr2):
    far = np.array([[[2.5, 0.5, 0.8], [2.5, -0.5, 0.8]]])  # 2.5 m ahead of the base
    ik = solve_ik(pr2, far, None)
    hands = [T.translation for T in pr2.frame_poses(ik.angles[0])]
    for e in range(2):
        assert ik.position_error[0, e] == pytest.approx(np.linalg.norm(hands[e] - far[0, e]))
        assert ik.position_error[0, e] > 1.0  # [m]
    assert np.all(ik.angles >= pr2.lower) and np.all(ik.angles <= pr2.upper)
