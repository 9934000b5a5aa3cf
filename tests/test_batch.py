"""Batches: isolated failures, resumption, atomic outputs, index, pool and Dask alike."""

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from optgesture import atomic
from optgesture.batch import DaskBackend, InProcess, LocalPool, collect, make_job, read_index
from optgesture.batch.outputs import ROW_FILE
from optgesture.batch.runner import check_writable, run_batch
from optgesture.batch.worker import Outcome, run_job
from optgesture.errors import (
    FolderLockedError,
    MissingExtraError,
    OptGestureError,
    OutputWriteError,
    SchedulerError,
)
from optgesture.io.lock import FolderLock
from optgesture.io.trajectory import read_trajectory
from optgesture.pipeline import solve
from tests.utils import PROBLEMS, ROOT, batch_job, write_yaml

BALL = PROBLEMS / "pr2_ball.yaml"


def _job(name: str, **changes):
    return batch_job(BALL, name, **changes)


@pytest.fixture(scope="module")
def jobs():
    """A problem that verifies, one whose solve fails, one whose input is invalid."""
    good = _job("good", sampling__n=16)
    failing = _job(
        "failing", sampling__n=16, optimization__max_iterations=2, degradation__enabled=False
    )
    invalid = _job("invalid", sampling__n=16, robot="no_such_robot")
    return [good, failing, invalid]


def _crash_on_invalid(job):
    if job.name == "invalid":
        raise RuntimeError("boom")
    return run_job(job)


@pytest.fixture(scope="module")
def serial(jobs, tmp_path_factory):
    folder = tmp_path_factory.mktemp("serial")
    return folder, run_batch(jobs, folder, InProcess())


def _positions(folder, name):
    return read_trajectory(folder / name / "trajectory.json")["positions"]


def test_failures_are_isolated_and_summarized(serial):
    folder, summary = serial
    status = {r["name"]: r["status"] for r in summary.rows}
    assert status == {"good": "verified", "failing": "failed", "invalid": "invalid"}
    rows = {r["name"]: r for r in summary.rows}
    assert "Maximum_Iterations_Exceeded" in rows["failing"]["message"]
    assert "no_such_robot" in rows["invalid"]["message"] and "robot" in rows["invalid"]["message"]
    assert [r["name"] for r in summary.failures] == ["failing", "invalid"]
    assert summary.counts == {"verified": 1, "failed": 1, "invalid": 1}
    assert (folder / "good" / "trajectory.json").is_file()
    assert not (folder / "failing" / "trajectory.json").exists()


def test_index_has_one_row_per_problem_in_order(serial, jobs):
    folder, summary = serial
    index = read_index(folder / "index.csv")
    assert [r["name"] for r in index] == [j.name for j in jobs]
    good = index[0]
    doc = read_trajectory(folder / "good" / "trajectory.json")
    m = doc["verification"]["metrics"]
    assert float(good["position_error_max_mm"]) == pytest.approx(m["position_error_max_mm"])
    assert float(good["duration_s"]) == pytest.approx(doc["times"][-1], abs=0.01)
    assert good["robot"] == "pr2" and int(good["n_targets"]) == 16
    assert float(good["stroke_sparc"]) == pytest.approx(m["stroke_sparc"])
    assert int(good["stroke_speed_peaks"]) == m["stroke_speed_peaks"]
    cols = list(index[0])
    motion = cols.index("stroke_sparc")
    assert cols[motion - 1] == "dimensionless_jerk" and cols[motion + 3] == "power_law_r"
    assert index[1]["position_error_max_mm"] == ""  # did not solve: empty cells


def test_batch_output_equals_a_single_solve(serial, jobs):
    folder, _ = serial
    alone = solve(jobs[0].loaded())
    np.testing.assert_array_equal(_positions(folder, "good"), alone.timed.positions)


def test_resume_skips_finished_problems(serial, jobs):
    folder, first = serial

    def never(job):
        raise AssertionError(f"{job.name} ran again")

    again = run_batch(jobs, folder, InProcess(), task=never)
    assert again.ran == [] and sorted(again.skipped) == sorted(j.name for j in jobs)
    assert [r["status"] for r in again.rows] == [r["status"] for r in first.rows]


def test_changed_spec_and_retry_failed_run_again(serial, jobs, tmp_path):
    folder, _ = serial
    ran = []

    def record(job):
        ran.append(job.name)
        return Outcome({"name": job.name, "digest": job.digest, "status": "failed", "message": "x"})

    changed = [jobs[0], _job("failing", sampling__n=16, optimization__max_iterations=3), jobs[2]]
    run_batch(changed, folder, InProcess(), task=record)
    assert ran == ["failing"]  # its spec changed: stale
    ran.clear()
    run_batch(changed, folder, InProcess(), retry_failed=True, task=record)
    assert ran == ["failing", "invalid"]


def test_unexpected_error_is_a_row_not_a_crash(jobs, tmp_path, monkeypatch):
    summary = run_batch(jobs[2:], tmp_path, InProcess(), task=_crash_on_invalid)
    assert summary.rows[0]["status"] == "error"
    assert summary.rows[0]["message"] == "RuntimeError: boom"

    def bug(loaded, initial=None):
        raise ZeroDivisionError("a bug in one problem")

    monkeypatch.setattr("optgesture.pipeline.solve", bug)
    outcome = run_job(jobs[0])
    assert outcome.row["status"] == "error" and outcome.files == {}
    assert outcome.row["message"] == "ZeroDivisionError: a bug in one problem"
    assert "Traceback" in outcome.row["traceback"]


def test_local_pool_gives_the_same_outputs(serial, jobs, tmp_path):
    folder, first = serial
    with LocalPool(2) as pool:
        summary = run_batch(jobs, tmp_path, pool)
    assert [r["status"] for r in summary.rows] == [r["status"] for r in first.rows]
    np.testing.assert_array_equal(_positions(tmp_path, "good"), _positions(folder, "good"))


def _die_on_good(job):
    if job.name == "good":
        os._exit(3)  # a crash in native code, as far as the pool can tell
    return Outcome({"name": job.name, "digest": job.digest, "status": "verified", "message": ""})


def test_local_pool_survives_a_dying_worker(jobs, tmp_path):
    with LocalPool(2) as pool:
        summary = run_batch(jobs, tmp_path, pool, task=_die_on_good)
    rows = {r["name"]: r for r in summary.rows}
    assert rows["good"]["status"] == "error"
    assert "worker process died" in rows["good"]["message"]
    assert len(summary.rows) == 3
    # the jobs in flight with it were run again alone, and finished
    assert rows["failing"]["status"] == rows["invalid"]["status"] == "verified"


def test_dask_local_cluster_gives_the_same_outputs_and_resumes(serial, jobs, tmp_path):
    folder, first = serial
    with DaskBackend(None, 2) as backend:
        assert backend.workers == 2
        summary = run_batch(jobs, tmp_path, backend)
        assert [r["status"] for r in summary.rows] == [r["status"] for r in first.rows]
        np.testing.assert_array_equal(_positions(tmp_path, "good"), _positions(folder, "good"))
        again = run_batch(jobs, tmp_path, backend)
        # the workers run without Dask's MALLOC_TRIM_THRESHOLD_ (it slowed problems by 25%)
        # and without the statistical profiler
        env = backend._client.run(os.environ.get, "MALLOC_TRIM_THRESHOLD_")
        assert list(env.values()) == [None, None]
        profiling = backend._client.run(_profiling)
        assert list(profiling.values()) == [False, False]
    assert again.ran == [] and len(again.skipped) == 3


def _profiling():
    import dask

    return dask.config.get("distributed.worker.profile.enabled")


def test_unreachable_scheduler_is_one_line():
    with pytest.raises(
        SchedulerError, match="cannot reach the Dask scheduler at tcp://127.0.0.1:9"
    ):
        DaskBackend("tcp://127.0.0.1:9", timeout=1)


def test_dask_missing_names_the_install_command(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    with pytest.raises(MissingExtraError, match=r'pip install "optgesture\[batch\]"'):
        DaskBackend(None, 1)


def test_unwritable_output_folder(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(OptGestureError, match="output folder is not writable"):
        check_writable(blocker / "out")
    with pytest.raises(OptGestureError, match="output folder is not writable"):
        check_writable(blocker)


def test_killed_batch_loses_nothing_and_resumes(tmp_path):
    sweep = write_yaml(
        tmp_path,
        f"""
        sweep:
          base: {BALL}
          name: k
          grid:
            sampling.n: [8, 12, 16, 20]
        """,
    )
    out = tmp_path / "out"
    env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR",)}
    env["PYTHONPATH"] = str(ROOT)
    cmd = [sys.executable, "-m", "optgesture", "batch", str(sweep), "-o", str(out), "-j", "1"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not list(out.glob(f"*/{ROW_FILE}")):
        time.sleep(0.05)
    time.sleep(0.3)  # somewhere inside the next problem
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    finished = sorted(p.parent.name for p in out.glob(f"*/{ROW_FILE}"))
    assert 1 <= len(finished) < 4
    for name in finished:  # every finished problem is whole
        row = json.loads((out / name / ROW_FILE).read_text())
        read_trajectory(out / name / row["trajectory"])
    before = {n: (out / n / ROW_FILE).read_text() for n in finished}
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"{len(finished)} problems finished earlier: skipped" in done.stderr
    assert not list(out.rglob("*.tmp"))  # nothing half-written is left
    for n, text in before.items():
        assert (out / n / ROW_FILE).read_text() == text  # not solved again
    index = read_index(out / "index.csv")
    assert [r["name"] for r in index] == [f"k.n-{n}" for n in (8, 12, 16, 20)]
    assert {r["status"] for r in index} == {"verified"}


def test_collect_and_run_a_sweep_in_process(tmp_path):
    sweep = write_yaml(
        tmp_path,
        f"""
        sweep:
          base: {BALL}
          name: s
          grid:
            timing.duration: [4.0, 6.0]
            sampling.n: [12]
        """,
    )
    summary = run_batch(collect([str(sweep)]), tmp_path / "out", InProcess())
    assert [r["name"] for r in summary.rows] == ["s.duration-4.n-12", "s.duration-6.n-12"]
    strokes = [
        read_trajectory(tmp_path / "out" / r["name"] / "trajectory.json") for r in summary.rows
    ]
    got = [d["timing"]["phases"]["stroke"] for d in strokes]
    assert got == pytest.approx([4.0, 6.0], abs=0.02)


def test_same_structure_reuses_the_solver_and_changes_nothing(tmp_path):
    # two problems that differ only in parameters of the NLP (a weight, the centre)
    a = _job("reuse_a", sampling__n=12)
    b = _job("reuse_b", sampling__n=12, optimization__weights={"orientation": 20.0})
    b.data["object"]["centre"] = [0.62, 0.01, 0.78]
    b = make_job("reuse_b", b.data, b.source, PROBLEMS)
    summary = run_batch([a, b], tmp_path, InProcess())
    first, second = summary.rows
    assert second["solver_reused"] is True and second["build_time_s"] == 0.0
    alone = solve(b.loaded())  # the same result as a solve of its own
    np.testing.assert_array_equal(_positions(tmp_path, "reuse_b"), alone.timed.positions)


def _pool_workers(parent: int) -> list[int]:
    """Pids of the process pool workers (multiprocessing spawn children) of ``parent``."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
            cmdline = (stat.parent / "cmdline").read_bytes()
        except OSError:
            continue
        if int(fields[1]) == parent and b"spawn_main" in cmdline:
            out.append(int(stat.parent.name))
    return out


def _gone(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return True
    return state in ("Z", "X")  # a zombie has exited (nobody reaped it yet)


def _wait_gone(pids: list[int], seconds: float) -> list[int]:
    deadline = time.time() + seconds
    while time.time() < deadline and not all(_gone(p) for p in pids):
        time.sleep(0.1)
    return [p for p in pids if not _gone(p)]


#: pool tasks that say they started (a file named by their pid), then wait for an hour
_WAITS = {
    "sleep": "time.sleep(3600)",
    "hold the GIL": "sum(range(10 ** 13))",  # a native loop: no other thread of it runs
}


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
@pytest.mark.parametrize("wait", list(_WAITS))
def test_pool_workers_end_with_a_killed_batch_process(tmp_path, wait):
    """SIGKILL leaves no cleanup to run: the workers end with their parent, within 1 s.

    The bound is a correctness bound, not a benchmark (measured: under 0.05 s; the README says
    half a second). A worker in a native call that holds the GIL (as a solver may) ends too:
    a thread that polls for the parent could not run there, and the worker lived on.
    """
    task = f"import os, time; open('{tmp_path}/' + str(os.getpid()), 'w'); {_WAITS[wait]}"
    script = (
        "import os, signal, time\n"
        "from optgesture.batch.backends import LocalPool\n"
        "pool = LocalPool(2)._new_pool()\n"
        f"futures = [pool.submit(exec, {task!r}) for _ in range(2)]\n"
        f"while len(os.listdir({str(tmp_path)!r})) < 2:  # both workers run their task\n"
        "    time.sleep(0.01)\n"
        "print(' '.join(map(str, pool._processes)), flush=True)\n"
        "os.kill(os.getpid(), signal.SIGKILL)\n"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=60
    )
    assert done.returncode == -signal.SIGKILL, done.stderr
    workers = [int(p) for p in done.stdout.split()]
    assert sorted(workers) == sorted(int(p.name) for p in tmp_path.iterdir())
    left = _wait_gone(workers, 1.0)
    for pid in left:  # leave no spinning process behind when the test fails
        os.kill(pid, signal.SIGKILL)
    assert left == []


def test_a_worker_whose_parent_died_during_its_start_exits_at_once():
    """Killed before the worker asked for the kernel's signal: the initializer sees it."""
    script = "from optgesture.lifeline import exit_with_parent\nexit_with_parent(1)\nprint('on')"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert (done.returncode, done.stdout) == (1, "")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_sigterm_stops_a_pool_batch_like_ctrl_c_and_it_resumes(tmp_path):
    sweep = write_yaml(
        tmp_path,
        f"""
        sweep:
          base: {BALL}
          name: t
          grid:
            sampling.n: [8, 12, 16, 20, 24, 28]
        """,
    )
    out = tmp_path / "out"
    env = {k: v for k, v in os.environ.items() if k not in ("FORCE_COLOR",)}
    env["PYTHONPATH"] = str(ROOT)
    cmd = [sys.executable, "-m", "optgesture", "batch", str(sweep), "-o", str(out), "-j", "2"]
    proc = subprocess.Popen(
        cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    deadline = time.time() + 120
    while time.time() < deadline and not list(out.glob(f"*/{ROW_FILE}")):
        time.sleep(0.05)
    workers = _pool_workers(proc.pid)
    assert len(workers) == 2
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 128 + signal.SIGTERM
    assert "interrupted (SIGTERM): finished problems are kept" in err
    assert "Traceback" not in err
    assert _wait_gone(workers, 10.0) == []  # stopped, not left to finish their problems
    finished = sorted(p.parent.name for p in out.glob(f"*/{ROW_FILE}"))
    assert 1 <= len(finished) < 6
    assert not list(out.rglob("*.tmp"))
    again = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert f"{len(finished)} problems finished earlier: skipped" in again.stderr
    assert {r["status"] for r in read_index(out / "index.csv")} == {"verified"}


def test_an_interrupted_pool_does_not_wait_for_its_running_problems():
    """Ctrl-C while the batch writes an outcome: leaving the backend's block ends the workers
    at once, not after the problems they are solving (here: 60 s of sleep)."""
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt), LocalPool(2) as pool:
        runs = pool.run([0.0, 60.0, 60.0], time.sleep)
        next(runs)  # the quick one
        workers = list(pool._pool._processes.values())
        raise KeyboardInterrupt
    assert time.perf_counter() - t0 < 30
    deadline = time.time() + 10
    while any(w.is_alive() for w in workers) and time.time() < deadline:
        time.sleep(0.1)
    assert not any(w.is_alive() for w in workers)
    assert pool._pool is None


# --- full disks: a problem that cannot be written is a row; nothing can be written: a stop ---


def _quick(job):
    """A task that solves nothing: a verified row and two files (the runner's part only)."""
    row = {"name": job.name, "digest": job.digest, "source": job.source}
    row.update(status="verified", message="", trajectory="trajectory.json")
    return Outcome(
        row, {"trajectory.json": f'{{"name": "{job.name}"}}\n' * 500, "knots.json": "[]"}
    )


def _disk_full_for(monkeypatch, fails):
    """Renames into the paths ``fails`` picks fail with ENOSPC (their temp files are written)."""
    real = os.replace

    def replace(src, dst, *args, **kwargs):
        if fails(Path(dst)):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(dst))
        return real(src, dst, *args, **kwargs)

    monkeypatch.setattr(atomic.os, "replace", replace)


def _names(n):
    return [_job(f"p{i}") for i in range(n)]


def test_a_problem_that_cannot_be_written_is_a_row_and_the_batch_goes_on(tmp_path, monkeypatch):
    jobs = _names(6)
    # p1: nothing fits; p3: its trajectory fits, its knots do not
    _disk_full_for(
        monkeypatch,
        lambda p: p.parent.name == "p1" or (p.parent.name == "p3" and p.name == "knots.json"),
    )
    summary = run_batch(jobs, tmp_path, InProcess(), task=_quick)
    status = {r["name"]: r["status"] for r in summary.rows}
    assert status == {f"p{i}": "write_failed" if i in (1, 3) else "verified" for i in range(6)}
    for name in ("p1", "p3"):
        row = next(r for r in summary.rows if r["name"] == name)
        assert row["message"] == "verified, but its files cannot be written: " + (
            "no space left on device"
        )
        assert list((tmp_path / name).iterdir()) == []  # no temp file, no half of its files
    assert [r["status"] for r in read_index(tmp_path / "index.csv")] == [
        status[f"p{i}"] for i in range(6)
    ]
    monkeypatch.undo()
    again = run_batch(jobs, tmp_path, InProcess(), task=_quick)
    assert again.ran == ["p1", "p3"]  # exactly the unwritten ones
    assert {r["status"] for r in again.rows} == {"verified"}
    assert not list(tmp_path.rglob("*.tmp"))


def test_a_full_disk_stops_the_batch_and_a_rerun_redoes_the_rest(tmp_path, monkeypatch):
    jobs = _names(8)
    full = {f"p{i}" for i in range(2, 8)} | {tmp_path.name}  # from p2 on, the index too
    _disk_full_for(
        monkeypatch, lambda p: p.parent.name in full and p.name != ".optgesture-write-test"
    )
    with pytest.raises(OutputWriteError) as stop:
        run_batch(jobs, tmp_path, InProcess(), task=_quick)
    assert str(stop.value) == (
        f"{tmp_path}: no space left on device; 2 of 8 problems written, "
        "run the batch again to resume"
    )
    assert not (tmp_path / "index.csv").exists() and not list(tmp_path.rglob("*.tmp"))
    monkeypatch.undo()
    again = run_batch(jobs, tmp_path, InProcess(), task=_quick)
    assert again.skipped == ["p0", "p1"]
    assert again.ran == [f"p{i}" for i in range(2, 8)]


def test_an_index_that_cannot_be_written_stops_the_batch(tmp_path, monkeypatch):
    _disk_full_for(monkeypatch, lambda p: p.name == "index.csv")
    with pytest.raises(
        OutputWriteError,
        match=r"cannot write index.csv: no space left on device; 3 of 3 problems written",
    ):
        run_batch(_names(3), tmp_path, InProcess(), task=_quick)


def test_a_problem_whose_file_is_cut_short_is_not_finished(tmp_path):
    jobs = _names(2)
    run_batch(jobs, tmp_path, InProcess(), task=_quick)
    traj = tmp_path / "p0" / "trajectory.json"
    traj.write_bytes(traj.read_bytes()[:100])  # a copy cut short, say
    again = run_batch(jobs, tmp_path, InProcess(), task=_quick)
    assert again.ran == ["p0"] and again.skipped == ["p1"]
    assert len(traj.read_bytes()) == len(_quick(jobs[0]).files["trajectory.json"])


# --- one batch at a time into a folder ------------------------------------------------------


def test_a_locked_folder_refuses_a_batch_until_its_holder_dies(tmp_path):
    holder = subprocess.Popen(
        [sys.executable, "-c", LOCKER, str(tmp_path)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline() == "locked\n"
        with pytest.raises(FolderLockedError) as refused:
            run_batch(_names(1), tmp_path, InProcess(), task=_quick)
        assert refused.value.holder == holder.pid
        assert f"another optgesture batch (pid {holder.pid}) is writing into this" in str(
            refused.value
        )
        assert not (tmp_path / "p0").exists()
    finally:
        holder.kill()  # SIGKILL: no cleanup runs, the kernel releases the lock
        holder.wait()
    assert run_batch(_names(1), tmp_path, InProcess(), task=_quick).ran == ["p0"]


LOCKER = (
    "import sys, time\n"
    "from pathlib import Path\n"
    "from optgesture.io.lock import FolderLock\n"
    "FolderLock(Path(sys.argv[1])).acquire()\n"
    "print('locked', flush=True)\n"
    "time.sleep(120)\n"
)


def test_the_folder_lock_counts_its_holders_in_one_process(tmp_path):
    outer = FolderLock(tmp_path).acquire()
    with FolderLock(tmp_path):  # run_batch inside the CLI's lock
        pass
    probe = [sys.executable, "-c", LOCKER.replace("time.sleep(120)", ""), str(tmp_path)]
    assert subprocess.run(probe, capture_output=True).returncode == 1  # still held here
    outer.release()
    assert subprocess.run(probe, capture_output=True, text=True).stdout == "locked\n"


def test_importing_the_batch_package_loads_no_solver_library():
    """Its jobs check their files through the pipeline's stages only when they collect
    (Pinocchio, Coal and trimesh took `import optgesture.batch` from 0.30 to 1.1 s)."""
    import subprocess
    import sys

    code = "import sys, optgesture.batch; print(' '.join(sorted(sys.modules)))"
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = {m.split(".")[0] for m in run.stdout.split()}
    assert not loaded & {"pinocchio", "coal", "trimesh", "casadi"}, sorted(loaded)
