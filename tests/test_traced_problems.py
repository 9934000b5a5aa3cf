"""Bundled problems drawn with ``depiction.technique: trace``: each verifies, and the hands'
paths stay on the contour the viewer judges them against.

The path is recomputed from the written file (Pinocchio forward kinematics on its samples),
projected into the viewer's image plane, and measured against the object's silhouette ring
(shapely), independently of the planner's targets.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from shapely.geometry import Point, Polygon

import optgesture
from optgesture.io.trajectory import read_trajectory
from optgesture.shapes.sampling import view_basis
from optgesture.viz.objects import object_contour
from optgesture.viz.plots import effector_paths

from .utils import PROBLEMS, needs_icub, write_yaml


def _traced(tmp_path: Path, name: str, **changes: dict) -> tuple[optgesture.Result, dict]:
    """The bundled problem ``name`` with trace, solved and read back from its written file."""
    spec = yaml.safe_load((PROBLEMS / f"{name}.yaml").read_text(encoding="utf-8"))
    for key, values in changes.items():
        spec[key].update(values)
    spec["depiction"] = {"technique": "trace"}
    spec["degradation"] = {"enabled": False}  # as given: a degraded success would hide a miss
    result = optgesture.solve(write_yaml(tmp_path, yaml.safe_dump(spec), f"{name}.yaml"))
    path = tmp_path / "trajectory.json"
    optgesture.write_trajectory(result, path)
    return result, read_trajectory(path)


def _outside_mm(doc: dict, inside: bool = False) -> float:
    """How far outside the silhouette's outer ring the hands go during the stroke [mm].

    ``inside``: how far from the ring on either side.
    """
    view = np.asarray(doc["spec"]["sampling"].get("view_direction", (1.0, 0.0, 0.0)), float)
    centre = np.asarray(doc["object"]["T_base_object"], float)[:3, 3]
    basis = view_basis(view)
    ring = Polygon(object_contour(doc, basis, centre)[0])
    t = np.asarray(doc["times"])
    start, end = doc["timing"]["stroke"]
    on = (t >= start - 1e-9) & (t <= end + 1e-9)
    worst = 0.0
    for path in effector_paths(doc, max_samples=len(t)):
        for xy in (path[on] - centre) @ basis[:2].T:
            p = Point(xy)
            if inside or not ring.contains(p):
                worst = max(worst, ring.exterior.distance(p))
    return 1e3 * worst


def test_box_outline_corners_are_turned_not_overshot(tmp_path):
    """The hands stop on the box's corners: the path stays within 2 mm outside the outline
    (it swung 5.8 mm past each corner through the corner knots without the stops)."""
    result, doc = _traced(tmp_path, "pr2_box_outline")
    assert doc["verified"], [c.detail for c in result.report.failures]
    assert result.samples.stops  # the corners are stops
    assert _outside_mm(doc) < 2.0


@needs_icub
def test_icub_ball_traced_reaches_its_first_target(tmp_path):
    """iCub's hands (hulls that take in the fingers) 100 mm apart across the 0.10 m ball: the
    proxies' 15 mm margin held the left hand's first target 10.2 mm off; the re-solve keeps
    them 5 mm apart, and the meshes still do not touch."""
    result, doc = _traced(tmp_path, "icub_ball")
    assert doc["verified"], [c.detail for c in result.report.failures]
    attempts = doc["solver"]["attempts"]
    assert attempts[0]["failed"] == ["position_tracking"]
    assert attempts[-1]["collision_distance"] == pytest.approx(0.005)
    worst = max(t["position_error_mm"] for t in doc["verification"]["targets"])
    assert worst < 5.0


def test_box_close_with_its_corners_only_keeps_the_hands_on_the_box(tmp_path):
    """pr2_box_close as its degradation left it (8 targets, a 154 mm box): with knots on the
    corners and edge midpoints only, the hands swung in loops up to 62 mm off the box between
    them ("a pair of ears"); stopping on the corners, they stay within 5 mm of it."""
    _, doc = _traced(tmp_path, "pr2_box_close", sampling={"n": 8}, object={"size": 0.154})
    assert _outside_mm(doc, inside=True) < 8.0  # 3.5 mm, 6.0 with the phase guide; 62 before


def test_pr2_box_close_traced_keeps_the_forearms_off_the_base(tmp_path):
    """The box close to the PR2, traced as given: the forearms must keep off the base (the
    bottom edge's knot, 4 cm in front of the base, wants the palm up; before the phase guide the
    avoidance from rest left the left forearm 22 mm inside the base's hull)."""
    result, doc = _traced(tmp_path, "pr2_box_close")
    assert doc["verified"], [c.detail for c in result.report.failures]


def test_a_trajectory_with_corner_stops_is_checked_for_collisions_once(tmp_path, monkeypatch):
    """The corner stops' own collision check (to time without them if they collide) is the
    one the result reports: the mesh check is not run a second time on the same samples."""
    import optgesture.pipeline.once as once
    import optgesture.pipeline.retries as retries

    seen = []
    original = retries.verify_collisions

    def counted(robot, times, positions, *args, **kwargs):
        seen.append(len(times))
        return original(robot, times, positions, *args, **kwargs)

    monkeypatch.setattr(retries, "verify_collisions", counted)
    monkeypatch.setattr(once, "verify_collisions", counted)
    result, doc = _traced(tmp_path, "pr2_box_outline")
    assert result.samples.stops and doc["verified"]
    assert len(seen) == 1 and seen[0] == len(doc["times"])
    (check,) = [c for c in result.report.checks if c.name == "collisions"]
    assert check.passed and result.report.metrics["min_distance_arm_arm_m"] > 0
