"""Stage times: nested stages, the recording of a solve, and the batch row's columns."""

from __future__ import annotations

import time

import pytest
import yaml

import optgesture
from optgesture.batch import make_job, run_job
from optgesture.spec import spec_from_dict
from optgesture.stopwatch import STAGES, recording, stage, timed

from .utils import PROBLEMS


def _busy(seconds: float) -> None:
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        pass


def test_an_inner_stage_is_taken_out_of_the_outer_one():
    with recording() as times:
        with stage("avoidance"):
            _busy(0.02)
            with stage("optimize"):
                _busy(0.03)
            with stage("avoidance"):  # the same stage nested: counted once
                _busy(0.01)
    assert list(times) == list(STAGES)
    assert times["optimize"] == pytest.approx(0.03, abs=0.01)
    assert times["avoidance"] == pytest.approx(0.03, abs=0.01)
    assert times["retime"] == 0.0


def test_outside_a_recording_nothing_is_kept():
    @timed("retime")
    def work(x: int) -> int:
        return 2 * x

    assert work(4) == 8 and work.__name__ == "work"
    with recording() as times:
        assert work(1) == 2
    assert times["retime"] > 0.0
    with recording() as other:
        pass
    assert sum(other.values()) == 0.0  # a new recording starts from zero


def test_an_unknown_stage_lists_the_stages():
    with recording(), pytest.raises(KeyError, match="unknown stage 'ipopt'; stages are: prepare"):
        with stage("ipopt"):
            pass


def _ball(**sections) -> dict:
    data = yaml.safe_load((PROBLEMS / "pr2_ball.yaml").read_text())
    data.update(sections)
    return data


def test_a_solve_records_every_stage_and_they_add_up_to_its_wall_time():
    loaded = spec_from_dict(_ball(), source="ball.yaml", base_dir=PROBLEMS)
    optgesture.solve(loaded)  # robot, decompositions, toppra loaded
    t0 = time.perf_counter()
    r = optgesture.solve(loaded)
    wall = time.perf_counter() - t0
    st = r.stage_times
    assert list(st) == list(STAGES) and all(v >= 0.0 for v in st.values())
    for name in ("prepare", "optimize", "retime", "verify", "collisions", "legibility"):
        assert st[name] > 0.0, name
    assert 0.5 * wall < sum(st.values()) <= wall
    # Ipopt's own time is part of the optimize stage
    assert st["optimize"] >= r.path.stats.total_solve_time
    off = optgesture.solve(
        spec_from_dict(_ball(verify={"collisions": "off"}), source="b.yaml", base_dir=PROBLEMS)
    )
    assert off.stage_times["collisions"] == 0.0 and off.stage_times["avoidance"] == 0.0


def test_degraded_attempts_count_too():
    data = _ball(timing={"utterance": "This is a ball, round and smooth.", "keyword": "ball"})
    r = optgesture.solve(spec_from_dict(data, source="ball.yaml", base_dir=PROBLEMS))
    # over its 3.5 s budget: re-solved faster (fitting), then with fewer points (degrading)
    assert r.fit and r.degradation
    assert r.path.stats.discarded_solve_time > 0.0
    assert r.stage_times["optimize"] >= r.path.stats.discarded_solve_time + (
        r.path.stats.total_solve_time
    )


def test_the_batch_row_has_a_column_per_stage():
    job = make_job("ball", _ball(), "ball.yaml", PROBLEMS)
    out = run_job(job)
    assert out.row["status"] == "verified", out.row.get("message")
    times = [out.row[f"{name}_time_s"] for name in STAGES]
    assert all(t >= 0 for t in times) and sum(times) <= out.row["wall_time_s"]
