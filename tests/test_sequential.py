"""The seed's sequential planner: same output and verification as the joint planner."""

import numpy as np
import pytest

import optgesture
from optgesture.collision import check_trajectory
from optgesture.pipeline.document import to_dict
from optgesture.spec import spec_from_dict

from .utils import baseline_problem


def solve(name: str, planner: str):
    data = baseline_problem(name)  # its constrained targets: what the planners differ on
    data.setdefault("optimization", {})["planner"] = planner
    data["degradation"] = {"enabled": False}  # the planner itself is under test
    return optgesture.solve(spec_from_dict(data, source=f"{name}.yaml"))


@pytest.fixture(scope="module")
def both():
    return solve("pr2_box_outline", "joint"), solve("pr2_box_outline", "sequential")


def test_sequential_verifies_and_avoids_the_first_arm(both):
    _, seq = both
    assert seq.verified, seq.report.summary()
    assert to_dict(seq)["solver"]["planner"] == "sequential"
    assert [a.effector for a in seq.path.stats.sequential] == ["left", "right"]
    mesh = check_trajectory(seq.robot, seq.timed.times, seq.timed.positions, level="mesh")
    assert mesh.passed


def test_first_arm_is_planned_alone(both):
    """The first arm ignores the second: every one of its targets, constrained or not, is
    reached; the second arm gives way at the constrained tuples."""
    _, seq = both
    left = [t for t in seq.report.targets if t["end_effector"] == "left"]
    right = [t for t in seq.report.targets if t["end_effector"] == "right"]
    assert max(t["position_error_mm"] for t in left) <= 1.0
    assert max(t["position_error_mm"] for t in right if t["constrained"]) > 1.0


def test_same_output_format(both):
    joint, seq = both
    a, b = to_dict(joint), to_dict(seq)
    assert a.keys() == b.keys()
    assert a["joint_names"] == b["joint_names"]
    assert np.asarray(b["positions"]).shape[1] == len(b["joint_names"])


def test_joint_tracks_at_least_as_well(both):
    joint, seq = both
    err = lambda r: sum(t["position_error_mm"] for t in r.report.targets)  # noqa: E731
    assert err(joint) <= err(seq) + 1e-6


def test_first_arm_is_kept_off_the_body():
    """Planned alone, the PR2's left elbow dips to 0.8 mm of the base's convex parts on the
    ball; the trust-region re-solves lift it (a plain linearized constraint, asking 1.1 rad of
    the elbow at 9 mm per rad, made the NLP infeasible)."""
    seq = solve("pr2_ball", "sequential")
    assert seq.verified, seq.report.summary()
    assert seq.path.stats.avoidance.failure == ""
    mesh = check_trajectory(seq.robot, seq.timed.times, seq.timed.positions, level="mesh")
    assert mesh.passed and mesh.minima["arm-body"].distance > 0


def test_a_failed_re_solve_is_reported_not_hidden():
    """On the torus the first arm leaves the second no room: the re-solve is infeasible, the
    last solution is kept, and verification fails it on the meshes."""
    seq = solve("pr2_torus", "sequential")
    assert "Infeasible" in seq.path.stats.avoidance.failure
    assert not seq.verified
    assert "collisions" in [c.name for c in seq.report.failures]
