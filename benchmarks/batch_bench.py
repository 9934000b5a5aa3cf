"""Batch throughput on reference-class problems: solver reuse, local pool against Dask.

Reference-class problems are N variants of ``problems/pr2_ball.yaml`` that share one NLP
structure: the ball's centre moved by up to a few cm, ``timing.duration`` among a few values
(long enough that no problem degrades, which would re-solve with other structures) and
``optimization.weights.orientation`` varied. They are built as batch jobs
(``optgesture.batch.make_job``) and run through ``optgesture.batch``, measured in one run:

1. serially in this process (``run_job``), after one untimed warm-up problem (robot model,
   collision decomposition, toppra loaded): (a) with solver reuse (the in-process cache of
   built Ipopt solvers, ``optgesture.nlp.problem._cached``, kept); (b) without reuse (the
   cache cleared before each problem, so each one builds its solver); (c) with reuse and
   ``optimization.jit: true`` (the NLP compiled to C; the compile is done by an untimed
   warm-up). The optimization stage alone is figured from the rows' ``solve_time_s`` and
   ``build_time_s``;
2. in parallel on the same jobs: ``LocalPool(workers)`` against ``DaskBackend(None, workers)``
   (a Dask LocalCluster): wall time from the backend's creation to the last outcome (worker
   start-up included), and the steady-state throughput, ``(N - workers) / (t_N - t_workers)``
   with ``t_i`` the arrival of the i-th outcome (each worker's first, cold problem left
   out). The pool's start-up is estimated as ``wall - N / steady``; the Dask client is kept,
   and the job list is run through it a second time (warm workers; the same specs under new
   names) as a check of that estimate;
2b. warm starts (``optgesture batch --warm-start anchor``; the reference class is one group,
   whose anchor is the first job): serially, with and without jit, and on a fresh
   ``LocalPool(workers)`` (the anchor alone, then the others: their steady throughput);
2c. where the time goes: the median per problem of each pipeline stage (the rows'
   ``<stage>_time_s``, :mod:`optgesture.stopwatch`), Ipopt's own share, and the throughput
   left if all but Ipopt and the collision check took no time;
3. the targets of the issue (>= 20 problems/s per core with solver reuse; Dask LocalCluster
   within 15% of the local pool), and the machine.

Usage::

    python benchmarks/batch_bench.py [--problems 16] [--workers 2] [--seed 0]
        [--cache-dir DIR] [--no-jit] [--no-dask]

``OPTGESTURE_CACHE_DIR`` is set to a new temporary folder (removed at the end) unless
``--cache-dir`` is given, so the jit warm-up compiles the NLP and the warm-up problem samples
the collision pairs (both untimed); the worker processes inherit it. A default run takes about
2-2.5 minutes on a 2-core machine. The exit code is 0 whatever the figures.
"""

from __future__ import annotations

import argparse
import copy
import dataclasses
import os
import statistics
import sys
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from common import cache_folder, machine, print_footer, run_main  # noqa: E402 - benchmarks/common.py

from optgesture.batch import DaskBackend, Job, LocalPool, make_job, run_job  # noqa: E402
from optgesture.batch.backend import Backend  # noqa: E402
from optgesture.batch.warm import KNOTS_FILE, depend, parse_knots  # noqa: E402
from optgesture.errors import MissingExtraError, SchedulerError  # noqa: E402
from optgesture.nlp import problem  # noqa: E402
from optgesture.spec.load import read_yaml  # noqa: E402
from optgesture.stopwatch import STAGES  # noqa: E402

SPEC = ROOT / "problems" / "pr2_ball.yaml"

#: Targets of the issue.
TARGET_PER_CORE = 20.0  # reference-class problems per second per core, with solver reuse
TARGET_DASK = 0.15  # Dask LocalCluster at most this much slower than the local pool

#: The variants. Durations below ~7 s are infeasible for some variants, which degrade (the
#: pipeline re-solves with other settings, hence other NLP structures): not reference-class.
DURATIONS = (8.0, 9.0, 10.0)  # [s] timing.duration
ORIENTATION_WEIGHTS = (5.0, 10.0, 20.0)  # optimization.weights.orientation
SHIFT = 0.03  # [m] largest move of the ball's centre along each axis


# --------------------------------------------------------------------------------------------
# the problems


def variant(base: dict, name: str, centre, duration: float, w_ori: float, jit: bool) -> Job:
    """One reference-class job: the base spec with the centre, duration and weight set."""
    data = copy.deepcopy(base)
    data["name"] = name
    data["object"]["centre"] = [round(float(c), 4) for c in centre]
    data.setdefault("timing", {})["duration"] = float(duration)
    opt = data.setdefault("optimization", {})
    opt.setdefault("weights", {})["orientation"] = float(w_ori)
    opt["jit"] = bool(jit)
    return make_job(name, data, f"{SPEC} [{name}]", SPEC.parent)


def make_jobs(n: int, seed: int, jit: bool = False) -> list[Job]:
    """``n`` reference-class jobs, the same for a seed (``jit`` only sets optimization.jit)."""
    base = read_yaml(SPEC)
    c0 = np.asarray(base["object"]["centre"], float)
    rng = np.random.default_rng(seed)
    shifts = rng.uniform(-SHIFT, SHIFT, size=(n, 3))
    durations = rng.choice(DURATIONS, size=n)
    weights = rng.choice(ORIENTATION_WEIGHTS, size=n)
    suffix = "-jit" if jit else ""
    jobs = [
        variant(base, f"ref{i:03d}{suffix}", c0 + shifts[i], durations[i], weights[i], jit)
        for i in range(n)
    ]
    for job in jobs:
        job.loaded()  # validate up front
    return jobs


def warm_up_job(jit: bool = False) -> Job:
    """The reference itself with the first duration: same structure, not one of the timed."""
    base = read_yaml(SPEC)
    name = "warm-up-jit" if jit else "warm-up"
    return variant(base, name, base["object"]["centre"], DURATIONS[0], ORIENTATION_WEIGHTS[1], jit)


# --------------------------------------------------------------------------------------------
# measurements


@dataclass
class Run:
    """One configuration's run over the jobs."""

    label: str
    cores: int
    wall: float = float("nan")  # [s]
    rows: list[dict[str, Any]] = field(default_factory=list)
    builds: int | None = None  # solvers built in this process during the run
    note: str = ""
    error: str = ""

    @property
    def n(self) -> int:
        return len(self.rows)

    @property
    def rate(self) -> float:
        return self.n / self.wall if self.wall > 0 else float("nan")

    @property
    def per_core(self) -> float:
        return self.rate / self.cores

    @property
    def statuses(self) -> Counter:
        return Counter(r.get("status", "missing") for r in self.rows)

    def column(self, key: str) -> list[float]:
        return [float(r[key]) for r in self.rows if r.get(key) is not None]


def misses() -> int:
    return problem._cached.cache_info().misses


def serial(label: str, jobs: list[Job], reuse: bool) -> Run:
    """The jobs one after the other in this process; ``reuse=False`` clears the solver cache
    before each problem (``cache_clear`` also resets the cache's counters: counted per job)."""
    run = Run(label, cores=1, builds=0)
    t0 = time.perf_counter()
    for job in jobs:
        if not reuse:
            problem._cached.cache_clear()
        m0 = misses()
        run.rows.append(run_job(job).row)
        run.builds += misses() - m0
    run.wall = time.perf_counter() - t0
    return run


def warm_jobs(jobs: list[Job], knots: np.ndarray) -> list[Job]:
    """The jobs after the first, warm-started from its knots (``optgesture batch
    --warm-start anchor``: the reference class is one group, whose anchor is the first)."""
    anchor = jobs[0]
    return [dataclasses.replace(depend(j, anchor), initial=knots) for j in jobs[1:]]


def serial_warm(label: str, jobs: list[Job]) -> Run:
    """The first job (the anchor) from rest, then the others from its knots, in this process."""
    run = Run(label, cores=1, builds=0)
    t0 = time.perf_counter()
    m0 = misses()
    first = run_job(jobs[0])
    run.rows.append(first.row)
    knots = parse_knots(first.files.get(KNOTS_FILE, ""))
    for job in warm_jobs(jobs, knots) if knots is not None else jobs[1:]:
        run.rows.append(run_job(job).row)
    run.builds = misses() - m0
    run.wall = time.perf_counter() - t0
    return run


@dataclass
class Pass:
    """One pass of the job list through a backend."""

    start: float  # [s] perf_counter when run() was called
    arrivals: list[float]  # [s] perf_counter at each outcome
    end: float  # [s] when the generator was exhausted (LocalPool: its pool shut down)
    rows: list[dict[str, Any]]
    bytes: int  # size of the outcomes' files' text (sent back by the workers)
    knots: list[str] = field(default_factory=list)  # each outcome's knots file


def steady(arrivals: list[float], workers: int) -> float:
    """Problems per second once every worker has finished its first (cold) problem."""
    n = len(arrivals)
    if n <= workers:
        return float("nan")
    return (n - workers) / (arrivals[-1] - arrivals[workers - 1])


def parallel(
    make: Callable[[], Backend], passes: list
) -> tuple[float, float, list[Pass], float, int]:
    """Create a backend, run each job list through it in turn, close it.

    A pass may be a function of the passes run so far that returns the job list (the
    warm-started jobs need the anchor's outcome).

    Returns:
        The time of creation and when it returned, the passes, the time of the close, and the
        backend's number of workers.

    """
    t0 = time.perf_counter()
    backend = make()
    t_created = time.perf_counter()
    out: list[Pass] = []
    try:
        for item in passes:
            jobs = item(out) if callable(item) else item
            start = time.perf_counter()
            arrivals, rows, size, knots = [], [], 0, []
            for _job, outcome in backend.run(jobs):
                arrivals.append(time.perf_counter())
                rows.append(outcome.row)
                knots.append(outcome.files.get(KNOTS_FILE, ""))
                size += sum(len(t) for t in outcome.files.values())
            out.append(Pass(start, arrivals, time.perf_counter(), rows, size, knots))
    finally:
        backend.close()
    return t0, t_created, out, time.perf_counter(), backend.workers


@dataclass
class ParallelResult:
    """The figures of one backend."""

    cold: Run  # backend creation to the last outcome of the first pass
    steady: Run  # the first pass, each worker's first problem left out
    created_s: float = float("nan")  # [s] backend constructor
    first_s: float = float("nan")  # [s] creation to the first outcome
    startup_s: float = float("nan")  # [s] wall - N / steady
    close_s: float = float("nan")  # [s] last outcome to the backend closed
    mean_kib: float = float("nan")  # files' text per outcome [KiB]
    warm: Run | None = None  # a second pass through the same backend
    stale: list[str] = field(default_factory=list)


def measure_backend(
    label: str, make: Callable[[], Backend], jobs: list[Job], workers: int, passes: int
) -> ParallelResult:
    # the 2nd pass runs the same specs under other names: DaskBackend keys a task by name and
    # digest, and a key the cluster still holds returns its old result without running
    lists = [jobs] + [
        [dataclasses.replace(j, name=f"{j.name}.{k + 1}") for j in jobs] for k in range(1, passes)
    ]
    try:
        t0, t_created, got, t_closed, w = parallel(make, lists)
    except (MissingExtraError, SchedulerError, OSError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        bad = Run(label, cores=workers, error=first)
        return ParallelResult(bad, Run(f"{label}, steady", cores=workers, error=first))
    p = got[0]
    n = len(p.rows)
    cold = Run(f"{label}, cold", cores=w, wall=p.arrivals[-1] - t0, rows=p.rows)
    cold.note = "creation -> last outcome"
    rate = steady(p.arrivals, w)
    st = Run(f"{label}, steady", cores=w, wall=n / rate if rate > 0 else float("nan"))
    st.rows = p.rows
    st.note = f"({n} - {w}) / (t_{n} - t_{w})"
    res = ParallelResult(cold, st)
    res.created_s = t_created - t0
    res.first_s = p.arrivals[0] - t0
    res.startup_s = cold.wall - st.wall
    res.close_s = (p.end - p.arrivals[-1]) + (t_closed - got[-1].end)
    res.mean_kib = p.bytes / max(n, 1) / 1024
    if len(got) > 1:
        q = got[1]
        res.warm = Run(f"{label}, 2nd pass", cores=w, wall=q.arrivals[-1] - q.start, rows=q.rows)
        res.warm.note = "same client, warm workers"
        first = {r["name"]: r.get("wall_time_s") for r in p.rows}
        # a worker times each problem: the same figure twice is a result not computed again
        res.stale = sorted(
            r["name"] for r in q.rows if first.get(r["name"].rsplit(".", 1)[0]) == r["wall_time_s"]
        )
    return res


def measure_warm(label: str, make: Callable[[], Backend], jobs: list[Job], workers: int) -> Run:
    """Steady throughput of a backend on the warm-started jobs (the anchor runs first, alone).

    The rate is that of the dependents once every worker finished its first of them (as
    :func:`steady`); the anchor's own problem is not counted.
    """

    def dependents(done: list[Pass]) -> list[Job]:
        knots = parse_knots(done[0].knots[0]) if done[0].knots else None
        return warm_jobs(jobs, knots) if knots is not None else jobs[1:]

    try:
        _, _, got, _, w = parallel(make, [[jobs[0]], dependents])
    except (MissingExtraError, SchedulerError, OSError) as exc:
        return Run(label, cores=workers, error=str(exc).splitlines()[0])
    p = got[1]
    rate = steady(p.arrivals, w)
    run = Run(label, cores=w, wall=len(p.rows) / rate if rate > 0 else float("nan"))
    run.rows = p.rows
    run.note = f"dependents only, ({len(p.rows)} - {w}) / (t_{len(p.rows)} - t_{w})"
    return run


# --------------------------------------------------------------------------------------------
# report


def machine_info() -> dict[str, Any]:
    return machine(("optgesture", "casadi", "dask", "distributed"))


def fmt(x: float, spec: str = ".2f", width: int = 8) -> str:
    return f"{x:{width}{spec}}" if np.isfinite(x) else f"{'-':>{width}s}"


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def table(runs: list[Run], base: Run) -> list[str]:
    hdr = (
        f"{'configuration':34s} {'problems':>8s} {'wall':>8s} {'probl/s':>8s} {'cores':>5s} "
        f"{'per core':>8s} {'ratio':>7s} {'verified':>8s} {'builds':>6s}  note"
    )
    units = f"{'':34s} {'':>8s} {'[s]':>8s} {'[1/s]':>8s} {'':>5s} {'[1/s]':>8s} {'':>7s}"
    lines = [hdr, units, "-" * len(hdr)]
    for r in runs:
        if r.error:
            lines.append(f"{r.label:34s} not run: {r.error}")
            continue
        ratio = r.rate / base.rate if base.rate > 0 else float("nan")
        builds = "-" if r.builds is None else str(r.builds)
        lines.append(
            f"{r.label:34s} {r.n:8d} {fmt(r.wall)} {fmt(r.rate, '.3f')} {r.cores:5d} "
            f"{fmt(r.per_core, '.3f')} {fmt(ratio, '.2f', 6)}x "
            f"{r.statuses.get('verified', 0):4d}/{r.n:<3d} {builds:>6s}  {r.note}"
        )
    return lines


def not_verified(runs: list[Run]) -> list[str]:
    lines = []
    for r in runs:
        for row in r.rows:
            if row.get("status") != "verified":
                lines.append(
                    f"  {r.label}: {row['name']} {row.get('status')}: {row.get('message', '')}"
                )
            elif row.get("degraded"):
                lines.append(
                    f"  {r.label}: {row['name']} verified after {row['degraded']} "
                    "degradation steps (not reference-class)"
                )
    return lines


def stage_table(runs: list[Run]) -> list[str]:
    """Median time per problem of each pipeline stage (the rows' ``<stage>_time_s``), and the
    per-core throughput that the target's 1 / TARGET_PER_CORE s per problem leaves."""
    budget = 1e3 / TARGET_PER_CORE
    lines = [
        "Where the time goes, serial (median per problem of the rows' <stage>_time_s [ms]; "
        f"the target allows {budget:.0f} ms a problem)"
    ]
    hdr = f"{'stage':12s}" + "".join(f" {r.label[8:][:24]:>26s}" for r in runs)
    lines += [hdr, "-" * len(hdr)]
    for name in (*STAGES, "ipopt", "other", "total"):
        cells = []
        for r in runs:
            if name == "ipopt":  # Ipopt's own time, part of "optimize"
                vals = r.column("solve_time_s")
            elif name == "total":
                vals = r.column("wall_time_s")
            elif name == "other":  # outside the stages: the trajectory file's text, the row
                vals = [
                    float(x["wall_time_s"]) - sum(float(x[f"{s}_time_s"]) for s in STAGES)
                    for x in r.rows
                    if x.get("prepare_time_s") is not None
                ]
            else:
                vals = r.column(f"{name}_time_s")
            cells.append(f" {fmt(1e3 * statistics.median(vals), '.1f', 26) if vals else '-':>26s}")
        lines.append(f"{name:12s}" + "".join(cells))
    last = runs[-1]
    ipopt = statistics.median(last.column("solve_time_s") or [float("nan")])
    coll = statistics.median(last.column("collisions_time_s") or [float("nan")])
    lines.append(
        f"  {last.label}: Ipopt alone {1e3 * ipopt:.0f} ms and the collision check "
        f"{1e3 * coll:.0f} ms a problem (medians): {1 / (ipopt + coll):.1f} problems/s per core "
        "if everything else took no time"
    )
    return lines


# --------------------------------------------------------------------------------------------
# main


def run(args: argparse.Namespace) -> None:
    t_bench = time.perf_counter()
    n, w = max(2, args.problems), max(1, args.workers)
    m = machine_info()
    print("optgesture batch benchmark: throughput on reference-class problems")
    print(
        f"{n} variants of {SPEC.relative_to(ROOT)} (seed {args.seed}): centre within "
        f"+-{1e3 * SHIFT:.0f} mm, timing.duration in {DURATIONS} s, weights.orientation in "
        f"{ORIENTATION_WEIGHTS}"
    )
    print(
        f"load average {os.getloadavg()[0]:.2f}; {w} workers; "
        f"OPTGESTURE_CACHE_DIR={os.environ['OPTGESTURE_CACHE_DIR']}"
    )
    if w > m["usable"]:
        print(f"warning: {w} workers on {m['usable']} usable CPUs: the workers share cores")
    jobs = make_jobs(n, args.seed)
    print()

    # 1. serial, in this process ------------------------------------------------------------
    t = time.perf_counter()
    warm = run_job(warm_up_job()).row
    t_warm = time.perf_counter() - t
    print(
        f"warm-up problem (untimed): {t_warm:.2f} s, {warm.get('status')}, solver build "
        f"{warm.get('build_time_s', float('nan')):.2f} s"
    )
    reuse = serial("serial, solver reuse (baseline)", jobs, reuse=True)
    reuse.note = "run_job in this process"
    fresh = serial("serial, no reuse", jobs, reuse=False)
    fresh.note = "_cached.cache_clear() before each"
    runs = [reuse, fresh]
    jit = None
    if not args.no_jit:
        t = time.perf_counter()
        wj = run_job(warm_up_job(jit=True)).row
        t_jit = time.perf_counter() - t
        libs = len(list(Path(os.environ["OPTGESTURE_CACHE_DIR"]).glob("og_*.so")))
        print(
            f"jit warm-up problem (untimed): {t_jit:.2f} s, {wj.get('status')}, build "
            f"{wj.get('build_time_s', float('nan')):.2f} s (C compile, or load if cached); "
            f"{libs} compiled NLP(s) in the cache folder"
        )
        jit = serial("serial, solver reuse, jit", make_jobs(n, args.seed, jit=True), reuse=True)
        jit.note = "optimization.jit: true"
        runs.append(jit)
    warm_runs = [serial_warm("serial, reuse, warm start", jobs)]
    warm_runs[0].note = "--warm-start anchor (the first job)"
    if not args.no_jit:
        warm_runs.append(
            serial_warm("serial, reuse, warm start, jit", make_jobs(n, args.seed, True))
        )
        warm_runs[-1].note = "both"
    runs += warm_runs
    best_jobs = make_jobs(n, args.seed, jit=not args.no_jit)

    # 2. parallel ---------------------------------------------------------------------------
    print(f"parallel: {w} workers, {n} problems ...", flush=True)
    pool = measure_backend(f"LocalPool({w})", lambda: LocalPool(w), jobs, w, passes=1)
    runs += [pool.cold, pool.steady]
    best = measure_warm(
        f"LocalPool({w}), warm start{', jit' if not args.no_jit else ''}",
        lambda: LocalPool(w),
        best_jobs,
        w,
    )
    runs.append(best)
    dask = None
    if not args.no_dask:
        dask = measure_backend(
            f"Dask LocalCluster({w})", lambda: DaskBackend(None, w), jobs, w, passes=2
        )
        runs += [dask.cold, dask.steady] + ([dask.warm] if dask.warm else [])
    print()

    # the table ------------------------------------------------------------------------------
    print("Throughput (ratio: problems/s against the baseline, serial with solver reuse)")
    print("\n".join(table(runs, reuse)))
    counted = [r for r in runs if not r.error and "steady" not in r.label]  # steady: cold's
    bad = not_verified(counted)
    total = sum(r.n for r in counted)
    n_ver = sum(r.statuses.get("verified", 0) for r in counted)
    print(f"statuses: {n_ver} of {total} problem runs verified" + (":" if bad else ""))
    if bad:
        print("\n".join(bad))
    print()

    # optimization stage alone ----------------------------------------------------------------
    print("Optimization stage alone, serial (from the rows' solve_time_s and build_time_s)")
    hdr = f"{'configuration':34s} {'solves':>6s} {'time':>8s} {'solves/s':>9s} {'ratio':>7s}"
    print(hdr)
    print(f"{'':34s} {'':>6s} {'[s]':>8s} {'[1/s]':>9s}")
    print("-" * len(hdr))
    stage = [
        ("with reuse (sum of solve)", sum(reuse.column("solve_time_s"))),
        (
            "without reuse (solve + build)",
            sum(fresh.column("solve_time_s")) + sum(fresh.column("build_time_s")),
        ),
    ]
    if jit is not None:
        stage.append(("jit, with reuse (sum of solve)", sum(jit.column("solve_time_s"))))
    for r in warm_runs:
        stage.append((f"{r.label[8:]} (sum of solve)", sum(r.column("solve_time_s"))))
    s0 = n / stage[0][1]
    for label, secs in stage:
        print(f"{label:34s} {n:6d} {fmt(secs)} {fmt(n / secs, '.2f', 9)} {fmt(n / secs / s0)}x")
    share = stage[0][1] / reuse.wall
    print(
        f"  the solves are {100 * share:.0f}% of the serial wall time with reuse; the rest is "
        "the pipeline around them (goals, retiming, verification with collision checks on "
        "meshes, legibility, the trajectory file's text)"
    )
    err = "position_error_mean_mm"
    for r in [reuse, *warm_runs]:
        its = r.column("iterations")
        errs = r.column(err)
        print(
            f"  {r.label}: Ipopt iterations median {statistics.median(its or [float('nan')]):.1f}"
            f" (total {sum(its):.0f}); mean position error, averaged: "
            f"{statistics.mean(errs or [float('nan')]):.4f} mm"
        )
    med_build = statistics.median(fresh.column("build_time_s") or [float("nan")])
    print(
        f"  without reuse: {fresh.builds} solvers built for {fresh.n} problems, median build "
        f"{med_build:.3f} s; with reuse: {reuse.builds} built in the timed run"
    )
    if fresh.builds is not None and fresh.builds > fresh.n:
        print(
            "  note: more than one build per problem; build_time_s holds only the last "
            "solver's build, so the 'without reuse' stage time is understated"
        )
    print()

    # where the time goes ----------------------------------------------------------------------
    print("\n".join(stage_table([reuse, *warm_runs])))
    print()

    # parallel details -------------------------------------------------------------------------
    print("Parallel start-up and overheads")
    for label, res in (("LocalPool", pool), ("Dask LocalCluster", dask)):
        if res is None or res.cold.error:
            continue
        print(
            f"  {label:18s} constructor {res.created_s:6.2f} s, creation -> first outcome "
            f"{res.first_s:6.2f} s, start-up (wall - N/steady) {res.startup_s:6.2f} s, "
            f"close {res.close_s:5.2f} s, {res.mean_kib:.0f} KiB of files per outcome"
        )
    print(
        "  the LocalPool is measured on one pass (a batch starts its pool once); the Dask "
        "client is kept for a 2nd pass (the same specs, renamed; the check below flags any "
        "outcome returned without being computed again)"
    )
    if dask is not None and dask.stale:
        print(
            f"  WARNING: {len(dask.stale)} outcomes of the Dask 2nd pass repeat the 1st pass' "
            "wall_time_s (results returned without being computed again?): "
            + ", ".join(dask.stale[:5])
        )
    print()

    # targets ----------------------------------------------------------------------------------
    print("Targets of the issue")
    hdr = f"{'target':62s} {'measured':>22s} {'':>5s}"
    print(hdr)
    print("-" * len(hdr))
    per = reuse.per_core
    label = f"serial with solver reuse: >= {TARGET_PER_CORE:.0f} problems/s per core"
    print(f"{label:62s} {per:18.3f} /s  {verdict(per >= TARGET_PER_CORE)}")
    for r in [*warm_runs, best]:
        if not r.error:
            print(
                f"{f'  ({r.label}, per core)':62s} {r.per_core:18.3f} /s  "
                f"{verdict(r.per_core >= TARGET_PER_CORE)}"
            )
    if not pool.steady.error:
        pp = pool.steady.per_core
        print(
            f"{'  (local pool, steady state, per core)':62s} {pp:18.3f} /s  "
            f"{verdict(pp >= TARGET_PER_CORE)}"
        )
    fastest = max(stage[1:], key=lambda x: n / x[1])
    for label, secs in (stage[0], fastest):
        rate = n / secs
        print(
            f"{f'  (optimization stage alone: {label})':62s} {rate:18.2f} /s  "
            f"{verdict(rate >= TARGET_PER_CORE)}"
        )
    if dask is not None and not dask.cold.error and not pool.cold.error:
        floor = 1 - TARGET_DASK
        for kind, a, b in (
            ("steady state", dask.steady, pool.steady),
            ("cold, start-up included", dask.cold, pool.cold),
        ):
            ratio = a.rate / b.rate
            print(
                f"{f'Dask / pool throughput >= {floor:.2f} ({kind})':62s} {ratio:21.3f}x  "
                f"{verdict(ratio >= floor)}"
            )
        if dask.warm is not None:
            ratio = dask.warm.rate / pool.steady.rate
            print(
                f"{'  (Dask 2nd pass, warm workers / pool steady state)':62s} {ratio:21.3f}x  "
                f"{verdict(ratio >= floor)}"
            )
    print_footer(t_bench, m)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--problems", type=int, default=16, help="reference-class problems (>= 2)")
    ap.add_argument("--workers", type=int, default=2, help="workers of the pool and the cluster")
    ap.add_argument("--seed", type=int, default=0, help="seed of the variants")
    ap.add_argument(
        "--cache-dir",
        type=Path,
        help="OPTGESTURE_CACHE_DIR (compiled NLPs, collision sampling); default: a temporary "
        "folder, so that the jit warm-up compiles",
    )
    ap.add_argument("--no-jit", action="store_true", help="leave out the jit run (~20 s compile)")
    ap.add_argument("--no-dask", action="store_true", help="leave out the Dask LocalCluster")
    args = ap.parse_args(argv)
    with cache_folder(args.cache_dir, "optgesture-batch-bench-"):  # the workers inherit it
        run(args)
    return 0


if __name__ == "__main__":
    run_main(main)
