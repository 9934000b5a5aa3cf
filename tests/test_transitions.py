"""The preparation's and the retraction's guide, and the phases a traced ball gets from it.

The end-to-end checks read the written trajectory and put the hands where Pinocchio puts
them at every sample (not through the guide or the optimizer's cost), then measure in the
viewer's image plane against the ball's outline: a circle of the ball's radius about its
centre, orthographic.
"""

import numpy as np
import pinocchio as pin
import pytest
import shapely
import trimesh

import optgesture
from optgesture.io.trajectory import read_trajectory
from optgesture.nlp.transitions import MARGIN, grown_silhouette, guide_line, phase_guide
from optgesture.shapes.sampling import view_basis

from .utils import PROBLEMS

BASIS = view_basis(np.array([1.0, 0.0, 0.0]))  # right = -y, up = z, view = x
CENTRE = np.array([0.6, 0.0, 0.8])
R = 0.15  # [m]
FRACTIONS = np.linspace(0.0, 1.0, 101)


def _xy(points: np.ndarray) -> np.ndarray:
    return (np.atleast_2d(points) - CENTRE) @ BASIS[:2].T


def _ball_outline():
    ball = trimesh.creation.icosphere(subdivisions=4, radius=R)
    T = np.eye(4)
    T[:3, 3] = CENTRE
    return grown_silhouette(ball, T, BASIS)


def test_a_clear_straight_line_is_the_guide():
    shape, margin = _ball_outline()
    a = CENTRE + [0.0, -0.40, -0.05]
    b = CENTRE + [0.0, -0.20, -0.10]  # outside the grown outline: nothing in the way
    pts = guide_line(a, b, shape, BASIS, CENTRE, FRACTIONS, margin)
    np.testing.assert_allclose(pts, a + FRACTIONS[:, None] * (b - a), atol=1e-12)


def test_the_guide_goes_round_the_silhouette_and_arrives_from_outside():
    """From the side below to the top: the straight line crosses the disc, the guide does not."""
    shape, margin = _ball_outline()
    assert margin == pytest.approx(MARGIN * 2 * R, rel=0.02)
    a = CENTRE + [0.0, -0.39, -0.13]  # PR2's right hand at rest, beside and below the ball
    b = CENTRE + [0.0, 0.0, R]  # the top of the ball, on its outline
    straight = _xy(a + FRACTIONS[:, None] * (b - a))
    assert np.linalg.norm(straight, axis=1).min() < 0.9 * R  # the line cuts across
    pts = guide_line(a, b, shape, BASIS, CENTRE, FRACTIONS, margin)
    r = np.linalg.norm(_xy(pts), axis=1)
    leg = np.linalg.norm(pts - b, axis=1) <= margin + 1e-6  # the last leg: in, onto the top
    assert r[~leg].min() >= R + margin - 1e-3  # round the grown outline until then
    assert np.all(np.abs(_xy(pts[leg])[:, 0]) < 1e-3)  # and straight down onto the top
    np.testing.assert_allclose(pts[[0, -1]], [a, b], atol=1e-9)
    # the shortest way round: the tangent from a to the grown circle, then its arc to the top
    d, rg = np.linalg.norm(_xy(a)), R + margin
    theta = np.arccos(_xy(a)[0, 1] / d)  # between a and the top, seen from the centre
    arc = (theta - np.arccos(rg / d)) * rg
    shortest = np.sqrt(d**2 - rg**2) + arc + margin
    length = np.linalg.norm(np.diff(_xy(pts), axis=0), axis=1).sum()
    assert length == pytest.approx(shortest, rel=0.01)


def test_a_target_on_the_front_is_reached_straight():
    """A surface target well inside the silhouette cannot be reached from outside it."""
    shape, margin = _ball_outline()
    a = CENTRE + [0.0, -0.39, -0.13]
    b = CENTRE + [-R, 0.0, 0.0]  # the front of the ball, the silhouette's centre
    pts = guide_line(a, b, shape, BASIS, CENTRE, FRACTIONS, margin)
    np.testing.assert_allclose(pts, a + FRACTIONS[:, None] * (b - a), atol=1e-12)


def test_phase_guide_orders_each_phase_from_its_start():
    ball = trimesh.creation.icosphere(subdivisions=3, radius=R)
    T = np.eye(4)
    T[:3, 3] = CENTRE
    rest = np.array([CENTRE + [0, 0.39, -0.13], CENTRE + [0, -0.39, -0.13]])
    positions = np.array(
        [[CENTRE + [0, 0, -R], CENTRE + [0, 0, R]], [CENTRE + [0, 0, R], CENTRE + [0, 0, -R]]]
    )
    g = phase_guide(rest, positions, ball, T, np.array([1.0, 0.0, 0.0]), 2, 1e4)
    assert g.points.shape == (2, 4, 2, 3) and g.phase_knots == 2 and g.weight == 1e4
    for e in range(2):  # nearer the rest hand first in the preparation, last in the retraction
        prep, back = g.points[0, :, e], g.points[1, :, e]
        assert np.linalg.norm(prep[0] - rest[e]) < np.linalg.norm(prep[-1] - rest[e])
        assert np.linalg.norm(back[-1] - rest[e]) < np.linalg.norm(back[0] - rest[e])


def _hand_paths(result, doc) -> np.ndarray:
    """(n, S, 3) the hands at every sample, base frame, by Pinocchio on the full model."""
    robot = result.robot
    full = robot.full_model
    data = full.createData()
    base = full.getFrameId(robot.config.base_frame)
    frames = [full.getFrameId(ee["frame"]) for ee in doc["end_effectors"]]
    q = pin.neutral(full)
    for jn, val in robot.config.locked.items():
        q[full.joints[full.getJointId(jn)].idx_q] = val
    joints = [full.joints[full.getJointId(jn)] for jn in doc["joint_names"]]
    out = np.empty((len(frames), len(doc["times"]), 3))
    for s, angles in enumerate(np.asarray(doc["positions"], float)):
        for jm, a in zip(joints, angles, strict=True):
            if jm.nq == 2:
                q[jm.idx_q : jm.idx_q + 2] = np.cos(a), np.sin(a)
            else:
                q[jm.idx_q] = a
        pin.framesForwardKinematics(full, data, q)
        T_wb = data.oMf[base]
        for e, f in enumerate(frames):
            out[e, s] = T_wb.actInv(data.oMf[f]).translation
    return out


@pytest.fixture(scope="module")
def traced_ball(tmp_path_factory):
    """pr2_ball_trace, solved and read back, with its phases cut out of every hand's path."""
    result = optgesture.solve(PROBLEMS / "pr2_ball_trace.yaml")
    path = tmp_path_factory.mktemp("ball") / "trajectory.json"
    optgesture.write_trajectory(result, path)
    doc = read_trajectory(path)
    assert doc["verified"]
    t = np.asarray(doc["times"])
    start, end = doc["timing"]["stroke"]
    paths = _hand_paths(result, doc)
    centre = np.asarray(doc["object"]["T_base_object"], float)[:3, 3]
    basis = view_basis(np.asarray(doc["spec"]["sampling"].get("view_direction", (1, 0, 0))))
    phases = {
        "preparation": [p[t <= start + 1e-9] for p in paths],
        "retraction": [p[t >= end - 1e-9] for p in paths],
    }
    stroke = [p[(t >= start) & (t <= end)] for p in paths]
    return phases, stroke, centre, basis, doc["object"]["size"] / 2


def _length(p: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


@pytest.mark.parametrize("phase", ["preparation", "retraction"])
def test_traced_ball_phases_run_close_to_the_straight_line(traced_ball, phase):
    """Each phase at most 1.16x the straight line between its ends (before: 1.21x).

    The bound: the hand that starts (or ends) at the ball's top must go round the ball, and the
    shortest way round the outline grown by 10% (as the guide does) is 1.04x the straight line
    from PR2's rest hand. The spline through knots that close in on the stroke's end
    (``CLOSING``) swings wider than that: 0.12 more leaves it room (1.14x measured). The other
    hand's way is clear (1.02x before, 1.03x after).
    """
    phases, _, _, _, _ = traced_ball
    for p in phases[phase]:
        ratio = _length(p) / np.linalg.norm(p[-1] - p[0])
        assert ratio <= 1.16


@pytest.mark.parametrize("phase", ["preparation", "retraction"])
def test_traced_ball_phases_keep_off_the_ball_as_seen(traced_ball, phase):
    """No sample of a phase lies inside the ball's outline (shrunk by 2% of its radius) as the
    viewer sees it, and at most 3% of a phase's image-plane length runs over the disc at all
    (the arrival on the outline at the stroke's start). Before: 1 cm inside (0.140 m from the
    centre), 8-12% of their length over the disc.
    """
    phases, _, centre, basis, radius = traced_ball
    disc = shapely.Point(0.0, 0.0).buffer(radius, 256)
    for p in phases[phase]:
        xy = (p - centre) @ basis[:2].T
        assert np.linalg.norm(xy, axis=1).min() >= 0.98 * radius
        line = shapely.LineString(xy)
        assert line.intersection(disc).length <= 0.03 * line.length


def test_a_guide_for_other_phase_knots_is_refused():
    from optgesture.goals.goalset import GoalSet
    from optgesture.nlp.solve import Features, optimize
    from optgesture.robot.model import load_robot
    from optgesture.spec.optimization import OptimizationSpec

    robot = load_robot("pr2")
    M = 2
    pos = np.tile(CENTRE, (M, 2, 1))
    goals = GoalSet(pos, np.tile(np.eye(3), (M, 2, 1, 1)), np.zeros((M, 2, 3)), np.zeros((M, 2)))
    guide = phase_guide(
        robot.effector_positions(robot.rest[None])[0],
        pos,
        None,
        np.eye(4),
        np.array([1.0, 0.0, 0.0]),
        3,
        1e4,
    )
    with pytest.raises(ValueError, match="phase_knots = 2"):
        optimize(robot, goals, OptimizationSpec(phase_knots=2), Features(phases=True, guide=guide))
