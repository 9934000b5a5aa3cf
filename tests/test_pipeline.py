"""The composed pipeline end to end: durations, a rotated mesh."""

import pytest
import yaml

import optgesture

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
