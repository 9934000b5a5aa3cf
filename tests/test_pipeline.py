"""The composed pipeline: durations, mirror pairs, retries, validation without solving."""

import numpy as np
import pytest
import yaml

import optgesture
from optgesture import pipeline
from optgesture.pipeline.document import to_dict
from optgesture.spec import load_spec

from .utils import PROBLEMS


def spec_with(tmp_path, base: str, **updates):
    data = yaml.safe_load((PROBLEMS / f"{base}.yaml").read_text())
    for dotted, value in updates.items():
        node = data
        *head, last = dotted.split(".")
        for k in head:
            node = node.setdefault(k, {})
        node[last] = value
    p = tmp_path / f"{base}.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.fixture(scope="module")
def box():
    return optgesture.solve(PROBLEMS / "pr2_box_outline.yaml")


def test_requested_duration_is_met_exactly(tmp_path, box):
    longer = round(box.timed.minimal_duration + 1.5, 3)
    r = optgesture.solve(spec_with(tmp_path, "pr2_box_outline", **{"timing.duration": longer}))
    assert r.verified, r.report.summary()
    assert r.timed.duration == pytest.approx(longer, abs=1e-9)
    assert r.timed.times[-1] == pytest.approx(longer, abs=1e-9)
    assert r.timed.duration_feasible


def test_infeasible_duration_reports_the_shortest(tmp_path):
    # TOPP-RA's behaviour: the time-optimal trajectory, not verified (the human profile
    # refuses the duration: tests/test_bad_input.py)
    r = optgesture.solve(
        spec_with(
            tmp_path, "pr2_box_outline", **{"timing.duration": 0.2, "timing.profile": "optimal"}
        )
    )
    assert not r.verified
    assert not r.timed.duration_feasible
    assert r.timed.duration == pytest.approx(r.timed.minimal_duration)
    check = next(c for c in r.report.checks if c.name == "duration")
    assert not check.passed and "shortest feasible" in check.detail


def test_symmetric_object_gives_exact_mirror_pairs(tmp_path):
    loaded = load_spec(spec_with(tmp_path, "pr2_ball", **{"depiction.technique": "points"}))
    robot = pipeline.resolve_robot(loaded)
    obj = pipeline.place_object(loaded, robot)
    samples = pipeline.sample_object(loaded, obj, robot)
    goals = pipeline.make_goals(loaded, robot, obj, samples)
    left, right = goals.positions[:, 0], goals.positions[:, 1]
    assert np.allclose(left * [1, -1, 1], right, atol=1e-9)
    assert np.all(left[:, 1] > 0)


def test_mirror_off_and_off_centre_objects_are_not_mirrored(tmp_path):
    for upd in ({"sampling.mirror": "off"}, {"object.centre": [0.6, 0.08, 0.79]}):
        loaded = load_spec(
            spec_with(tmp_path, "pr2_ball", **upd, **{"depiction.technique": "points"})
        )
        robot = pipeline.resolve_robot(loaded)
        obj = pipeline.place_object(loaded, robot)
        samples = pipeline.sample_object(loaded, obj, robot)
        pts = samples.points @ obj.T_base_object[:3, :3].T + obj.T_base_object[:3, 3]
        mirrored = pts * [1, -1, 1]
        d = np.linalg.norm(pts[:, None] - mirrored[None], axis=2).min(axis=1)
        assert d.max() > 1e-3  # not a mirror-symmetric point set


def test_rotated_mesh_object(tmp_path):
    r = optgesture.solve(
        spec_with(
            tmp_path,
            "pr2_ball",
            object={
                "mesh": str(PROBLEMS.parent / "tests/data/objects/domino.obj"),
                "size": 0.3,
                "centre": [0.6, 0.0, 0.85],
                "rotation_deg": [90, 0, 0],  # yawed 90 deg, the shoulders touch (issue 4)
            },
            **{"sampling.n": 16},
        )
    )
    assert r.verified, r.report.summary()
    assert r.obj.source.endswith("domino.obj")
    extents = r.obj.mesh.extents
    assert max(extents) == pytest.approx(0.3)


def test_separation_attempts_are_recorded(box):
    attempts = box.path.stats.attempts
    assert 1 <= len(attempts) <= 3
    assert box.path.stats.total_iterations == sum(a.iterations for a in attempts)
    assert to_dict(box)["solver"]["total_iterations"] == box.path.stats.total_iterations
    # the last attempt is the one that produced the trajectory
    assert attempts[-1].iterations == box.path.stats.iterations


def test_solve_takes_a_mapping_too():
    data = {"robot": "pr2", "object": {"primitive": "sphere", "size": 0.3}, "sampling": {"n": 8}}
    r = optgesture.solve(data)
    assert r.loaded.source == "<spec>" and r.verified, r.report.summary()
    from optgesture.spec import spec_from_dict

    same = optgesture.solve(spec_from_dict(data))
    assert np.array_equal(r.timed.positions, same.timed.positions)
    with pytest.raises(optgesture.SpecError, match=r"^<spec>: object.size: "):
        optgesture.solve({**data, "object": {"primitive": "sphere", "size": -1}})
    with pytest.raises(TypeError, match="a spec file's path or a mapping, not int"):
        optgesture.solve(42)
