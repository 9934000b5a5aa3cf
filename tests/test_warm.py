"""Warm starts in a batch: anchors, dependents, determinism across backends and resumption."""

import json

import numpy as np
import pytest

from optgesture.batch import DaskBackend, InProcess, LocalPool
from optgesture.batch.outputs import ROW_FILE
from optgesture.batch.runner import finished_row, plan_warm_start, run_batch
from optgesture.batch.warm import KNOTS_FILE, anchors, group_key, parse_knots, read_knots
from optgesture.errors import OptGestureError
from optgesture.io.trajectory import read_trajectory
from optgesture.pipeline import solve
from optgesture.spec.load import read_yaml
from tests.utils import PROBLEMS, batch_job

BALL = PROBLEMS / "pr2_ball.yaml"
BOX = PROBLEMS / "pr2_box_outline.yaml"


def _job(name, path=BALL, **changes):
    return batch_job(path, name, **changes)


def _ball(name, dx=0.0, **changes):
    centre = read_yaml(BALL)["object"]["centre"]
    moved = [centre[0] + dx, centre[1], centre[2]]
    return _job(name, object__centre=moved, **{"sampling__n": 16, **changes})


@pytest.fixture(scope="module")
def group():
    """Three variants of one ball: the first is the anchor of the other two."""
    return [
        _ball("a"),
        _ball("b", dx=0.02, timing__duration=9.0),
        _ball("c", dx=-0.02, optimization__weights__orientation=20.0),
    ]


def test_groups_share_robot_object_and_targets(group):
    box = _job("box", BOX)
    more = _ball("more", sampling__n=20)
    of = anchors([*group, box, more])
    assert [of[j.name].name for j in group] == ["a", "a", "a"]
    assert of["box"].name == "box" and of["more"].name == "more"
    assert group_key(group[1]) == group_key(group[2]) != group_key(more)
    traced = _ball("traced", depiction__technique="trace")
    assert group_key(traced) != group_key(group[0])  # another kind of path: no warm start


def test_planned_digests_depend_on_the_anchor(group):
    planned, anchor_names = plan_warm_start(group, "anchor")
    assert anchor_names == {"a"}
    assert planned[0] is group[0]
    assert [p.warm_from for p in planned] == [None, "a", "a"]
    assert all(p.digest != j.digest for p, j in zip(planned[1:], group[1:], strict=True))
    changed = [_ball("a", dx=0.01), *group[1:]]
    again, _ = plan_warm_start(changed, "anchor")
    assert again[1].digest != planned[1].digest  # a changed anchor makes its dependents stale
    off, none = plan_warm_start(group, "off")
    assert none == set() and [j.digest for j in off] == [j.digest for j in group]
    with pytest.raises(OptGestureError, match="valid choices are: off, anchor"):
        plan_warm_start(group, "nearest")


@pytest.fixture(scope="module")
def warm(group, tmp_path_factory):
    folder = tmp_path_factory.mktemp("warm")
    return folder, run_batch(group, folder, InProcess(), warm_start="anchor")


def test_dependents_start_from_the_anchor_solution(warm, group):
    folder, summary = warm
    rows = {r["name"]: r for r in summary.rows}
    assert [rows[n]["status"] for n in "abc"] == ["verified"] * 3
    assert rows["a"]["warm_start"] == "rest" and "warm_from" not in rows["a"]
    assert [rows[n]["warm_from"] for n in "bc"] == ["a", "a"]
    assert [rows[n]["warm_start"] for n in "bc"] == ["given", "given"]
    # the anchor's knots file holds its solution: a plain solve of its spec gives the same
    anchor = solve(group[0].loaded())
    np.testing.assert_array_equal(read_knots(folder / "a"), anchor.path.angles)
    # a dependent is the library's solve of its spec from the anchor's knots
    alone = solve(group[1].loaded(), initial=anchor.path.angles)
    got = read_trajectory(folder / "b" / "trajectory.json")
    np.testing.assert_allclose(got["positions"], alone.timed.positions, atol=1e-9)
    # and it took fewer Ipopt iterations than from rest, to the same targets (within 0.05 mm)
    cold = solve(group[1].loaded())
    assert rows["b"]["iterations"] < cold.path.stats.total_iterations
    err = "position_error_mean_mm"
    assert abs(rows["b"][err] - cold.report.metrics[err]) < 0.05


@pytest.mark.parametrize("backend", ["pool", "dask"])
def test_pool_and_dask_give_the_same_trajectories(warm, group, tmp_path, backend):
    folder, _ = warm
    make = (lambda: LocalPool(2)) if backend == "pool" else (lambda: DaskBackend(None, 2))
    with make() as parallel:
        summary = run_batch(group, tmp_path, parallel, warm_start="anchor")
    assert summary.counts == {"verified": 3}
    for name in "abc":
        a = read_trajectory(folder / name / "trajectory.json")["positions"]
        b = read_trajectory(tmp_path / name / "trajectory.json")["positions"]
        np.testing.assert_array_equal(a, b)


def test_resume_reads_the_anchor_knots(warm, group, tmp_path):
    folder, _ = warm
    for name in "abc":
        (tmp_path / name).mkdir()
        for f in (folder / name).iterdir():
            (tmp_path / name / f.name).write_bytes(f.read_bytes())
    before = read_trajectory(tmp_path / "c" / "trajectory.json")["positions"]
    (tmp_path / "c" / ROW_FILE).unlink()  # c did not finish
    summary = run_batch(group, tmp_path, InProcess(), warm_start="anchor")
    assert summary.ran == ["c"] and sorted(summary.skipped) == ["a", "b"]
    after = read_trajectory(tmp_path / "c" / "trajectory.json")["positions"]
    np.testing.assert_array_equal(after, before)  # the same anchor knots, read from disk
    # an anchor without its knots runs again (its dependents need them)
    (tmp_path / "a" / KNOTS_FILE).unlink()
    assert finished_row(tmp_path, group[0]) is not None  # finished, as a problem alone
    assert finished_row(tmp_path, group[0], anchor=True) is None  # what --dry-run says too
    summary = run_batch(group, tmp_path, InProcess(), warm_start="anchor")
    assert summary.ran == ["a"]
    # without warm starts the dependents' digests differ: they run again, from rest
    summary = run_batch(group, tmp_path, InProcess(), warm_start="off")
    assert sorted(summary.ran) == ["b", "c"]
    row = json.loads((tmp_path / "b" / ROW_FILE).read_text())
    assert row["warm_start"] == "rest" and "warm_from" not in row


def test_knots_files_are_checked():
    assert parse_knots('{"angles": [[0.0, 1.0], [2.0, 3.0]]}').shape == (2, 2)
    for bad in ("", "[]", '{"angles": [1, 2]}', '{"angles": [[NaN]]}', '{"x": 1}'):
        assert parse_knots(bad) is None


def test_initial_of_another_shape_is_not_used(group):
    result = solve(group[0].loaded(), initial=np.zeros((3, 2)))
    assert result.verified and result.path.stats.attempts[0].warm_start == "rest"


def test_sequential_planner_ignores_the_initial_guess(group):
    loaded = _ball("seq", optimization__planner="sequential").loaded()
    cold = solve(loaded)
    given = solve(loaded, initial=cold.path.angles + 0.05)
    np.testing.assert_array_equal(cold.timed.positions, given.timed.positions)
    assert given.path.stats.attempts[0].warm_start == "rest"  # it started from rest


def test_a_failed_anchor_leaves_its_group_cold(group, tmp_path):
    bad = _ball("a", optimization__max_iterations=2, degradation__enabled=False)
    run_batch([group[0]], tmp_path, InProcess())  # an earlier run of another spec named a
    assert read_knots(tmp_path / "a") is not None
    summary = run_batch([bad, group[1]], tmp_path, InProcess(), warm_start="anchor")
    rows = {r["name"]: r for r in summary.rows}
    assert rows["a"]["status"] == "failed" and not (tmp_path / "a" / KNOTS_FILE).exists()
    assert rows["b"]["status"] == "verified"
    assert rows["b"]["warm_from"] == "a" and rows["b"]["warm_start"] == "rest"
    cold = solve(group[1].loaded())
    got = read_trajectory(tmp_path / "b" / "trajectory.json")["positions"]
    np.testing.assert_array_equal(got, cold.timed.positions)  # as if alone
