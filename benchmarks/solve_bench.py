"""Benchmark of the trajectory optimizer and the pipeline (reference: PR2 traces a ball).

Measures in one run, and prints as tables:

1. the optimizer alone (``optimize()``) on ``problems/pr2_ball.yaml``, goals built once with the
   pipeline stages, solver built before timing: (a) the default SX virtual machine, (b)
   ``jit=True`` (NLP compiled to C; the compile is the build time), (c) ``warm_start="ik"``;
   iterations, median solve, build, tracking error (max / mean / at the free targets);
2. the full pipeline ``optgesture.solve(spec)`` on the reference, and its stages timed one by one;
3. the per-waypoint IK baseline (position-only ``solve_ik`` + ``retime``) and the ratios;
4. scaling with the number of knots (K = 32, 64; same 32 targets);
5. the other bundled problems (``problems/*.yaml``) through the full pipeline;
6. the targets of the issue with PASS/MISS, and the machine.

Usage::

    PYTHONPATH=. python3 benchmarks/solve_bench.py [--repeats 7] [--json out.json]
        [--cache-dir DIR] [--jit-scaling]

The exit code is 0 whatever the figures (a benchmark, not a test). See benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.metadata
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from common import cache_folder, cpu_model, run_main  # noqa: E402 - benchmarks/common.py

from optgesture.errors import OptGestureError, SolveError  # noqa: E402
from optgesture.nlp.ik import solve_ik  # noqa: E402
from optgesture.nlp.solve import optimize  # noqa: E402
from optgesture.pipeline import prepare_scene, solve  # noqa: E402
from optgesture.spec import load_spec  # noqa: E402
from optgesture.timing.retime import retime  # noqa: E402

SPEC = ROOT / "problems" / "pr2_ball.yaml"
PROBLEMS = sorted((ROOT / "problems").glob("*.yaml"))

#: Targets of the issue.
TARGET_SOLVE_S = 0.100  # median solve of the reference problem [s]
TARGET_RATIO = 3.0  # optimizer median / baseline median [-]
#: Issue 16: the reference's full solve, drawn as its default technique, against the seed's.
TARGET_TECHNIQUE_RATIO = 1.5
TARGET_ERROR_MM = 1.0  # tracking error at every free target [mm]

SCALING_KNOTS = (32, 64)


# --------------------------------------------------------------------------------------------
# measurements


def median(xs: list[float]) -> float:
    """Median, NaN for an empty list."""
    return float(statistics.median(xs)) if xs else math.nan


def free_targets(goals, separation: float) -> np.ndarray:
    """(M, n) True where a target is *free*, as ``optgesture.verify`` judges it.

    A target is constrained when one of the other goals of its tuple is closer to it than
    ``separation`` (``min_effector_distance + separation_margin``, the distance the optimizer
    keeps the hands apart): both cannot be reached then. Every other target is free.
    """
    P = goals.positions
    M, n = P.shape[:2]
    free = np.ones((M, n), dtype=bool)
    for a in range(n):
        for b in range(a + 1, n):
            close = np.linalg.norm(P[:, a] - P[:, b], axis=1) < separation
            free[close, a] = False
            free[close, b] = False
    return free


def _hand_distance(robot, q: np.ndarray) -> float:
    """Smallest distance between two end-effectors at angles ``q`` [m] (inf for one hand)."""
    p = np.array([T.translation for T in robot.frame_poses(q)])
    d = [np.linalg.norm(p[a] - p[b]) for a in range(len(p)) for b in range(a + 1, len(p))]
    return float(min(d)) if d else math.inf


def tracking(robot, goals, angles: np.ndarray, knot_of_tuple: np.ndarray, separation: float):
    """Position error at every target (Pinocchio FK at the tuple's knot) [mm], free or not.

    Args:
        robot: the robot.
        goals: the goal set (M tuples, n effectors).
        angles: (K, nv) joint angles at the knots / waypoints.
        knot_of_tuple: (M,) knot of each tuple.
        separation: the separation the optimizer enforces [m] (see :func:`free_targets`).
    """
    M, n = goals.n_tuples, goals.n_effectors
    err = np.zeros((M, n))
    knot_d = np.full(M, np.inf)
    for m in range(M):
        q = angles[int(knot_of_tuple[m])]
        p = np.array([T.translation for T in robot.frame_poses(q)])
        err[m] = np.linalg.norm(p - goals.positions[m], axis=1)
        knot_d[m] = _hand_distance(robot, q)
    err_mm = 1e3 * err
    free = free_targets(goals, separation)
    fe = err_mm[free]
    order = np.argsort(-np.where(free, err_mm, -np.inf), axis=None)[:3]
    worst = [
        {
            "tuple": int(m),
            "effector": robot.effector_names[int(e)],
            "error_mm": float(err_mm[m, e]),
            "hand_distance_mm": float(1e3 * knot_d[m]),
        }
        for m, e in (np.unravel_index(i, err_mm.shape) for i in order)
        if free[m, e]
    ]
    return {
        "error_mm": err_mm.tolist(),
        "free": free.tolist(),
        "hand_distance_at_knot_mm": (1e3 * knot_d).tolist(),
        "max_error_mm": float(err_mm.max()),
        "mean_error_mm": float(err_mm.mean()),
        "n_targets": int(M * n),
        "n_free": int(free.sum()),
        "max_error_free_mm": float(fe.max()) if fe.size else math.nan,
        "mean_error_free_mm": float(fe.mean()) if fe.size else math.nan,
        "free_over_1mm": int((fe > TARGET_ERROR_MM).sum()),
        "worst_free": worst,
        "min_hand_distance_mm": float(1e3 * knot_d.min()) if n > 1 else math.nan,
    }


class OptimizerBench:
    """Timed ``optimize()`` runs of one settings variant.

    ``warm_up()`` solves once (building the NLP, or compiling it for jit, unless it is cached),
    ``run()`` adds one timed solve, ``result()`` summarises. The variants are run interleaved
    (round-robin) by :func:`interleave`, so that a change in the machine's load hits all alike.
    """

    def __init__(self, robot, goals, settings, separation: float) -> None:
        self.robot, self.goals, self.settings, self.sep = robot, goals, settings, separation
        self.out: dict[str, Any] = {
            "warm_start": settings.warm_start,
            "knots": settings.knots,
            "jit": settings.jit,
        }
        self.failures: list[dict] = []
        self.solve: list[float] = []
        self.ws: list[float] = []
        self.wall: list[float] = []
        self.cpu: list[float] = []
        self.iters: list[int] = []
        self.statuses: list[str] = []
        self.path = None
        self.broken = False  # the build itself failed (e.g. no C compiler): skip the runs

    def warm_up(self) -> None:
        t0 = time.perf_counter()
        try:
            self.path = optimize(self.robot, self.goals, self.settings)
            self.out["warmup_status"] = self.path.stats.status
            self.out["build_time_s"] = self.path.stats.build_time
            self.out["jit_cached"] = self.path.stats.jit_cached
        except SolveError as exc:
            self.failures.append(
                {"run": "warm-up", "status": getattr(exc.stats, "status", None), "msg": str(exc)}
            )
            if exc.stats is not None:
                self.out["build_time_s"] = exc.stats.build_time
        except OptGestureError as exc:  # building / compiling the NLP failed
            self.failures.append({"run": "build", "status": None, "msg": str(exc)})
            self.broken = True
        self.out["warmup_wall_s"] = time.perf_counter() - t0

    def run(self) -> None:
        if self.broken:
            return
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            p = optimize(self.robot, self.goals, self.settings)
        except SolveError as exc:
            self.failures.append(
                {"run": "timed", "status": getattr(exc.stats, "status", None), "msg": str(exc)}
            )
            st = exc.stats
            if st is not None:  # a failed solve still costs time: keep it in the median
                self.solve.append(st.solve_time)
                self.ws.append(st.warm_start_time)
                self.iters.append(st.iterations)
            return
        self.wall.append(time.perf_counter() - t0)
        self.cpu.append(time.process_time() - c0)
        self.solve.append(p.stats.solve_time)
        self.ws.append(p.stats.warm_start_time)
        self.iters.append(p.stats.iterations)
        self.statuses.append(p.stats.status)
        self.out["knots"] = p.stats.knots
        self.path = p

    def result(self) -> dict:
        out, solve_t, ws = self.out, self.solve, self.ws
        total = [a + b for a, b in zip(solve_t, ws, strict=True)]
        out.update(
            {
                "solve_times_s": solve_t,
                "warm_start_times_s": ws,
                "wall_times_s": self.wall,
                "median_solve_s": median(solve_t),
                "min_solve_s": min(solve_t) if solve_t else math.nan,
                "max_solve_s": max(solve_t) if solve_t else math.nan,
                "median_warm_start_s": median(ws),
                "median_total_s": median(total),
                "median_wall_s": median(self.wall),
                "cpu_times_s": self.cpu,
                "median_cpu_s": median(self.cpu),
                "iterations": sorted(set(self.iters)),
                "median_iterations": median([float(i) for i in self.iters]),
                "statuses": sorted(set(self.statuses)),
                "failures": self.failures,
                "n_failed": len(self.failures),
            }
        )
        out.setdefault("build_time_s", math.nan)
        path, robot = self.path, self.robot
        if path is not None:
            out["objective"] = path.stats.objective
            out["tracking"] = tracking(robot, self.goals, path.angles, path.knot_of_tuple, self.sep)
            try:
                out["trajectory_duration_s"] = retime(
                    path.angles, robot.velocity_limits, robot.acceleration_limits
                ).duration
            except OptGestureError as exc:
                out["trajectory_duration_s"] = math.nan
                out["retime_error"] = str(exc)
        return out


class BaselineBench:
    """Per-waypoint position-only IK (warm-started from the previous waypoint) + TOPP-RA."""

    def __init__(self, robot, goals, separation: float) -> None:
        self.robot, self.goals, self.sep = robot, goals, separation
        self.t_ik: list[float] = []
        self.t_rt: list[float] = []
        self.t_all: list[float] = []
        self.cpu: list[float] = []
        self.ik = None
        self.timed = None

    def warm_up(self) -> None:
        # imports toppra and fills its caches (~0.5 s on the first call)
        self.run()
        for xs in (self.t_ik, self.t_rt, self.t_all, self.cpu):
            xs.clear()

    def run(self) -> None:
        r = self.robot
        t0, c0 = time.perf_counter(), time.process_time()
        self.ik = solve_ik(r, self.goals.positions, None)
        t1 = time.perf_counter()
        self.timed = retime(self.ik.angles, r.velocity_limits, r.acceleration_limits)
        t2 = time.perf_counter()
        self.t_ik.append(t1 - t0)
        self.t_rt.append(t2 - t1)
        self.t_all.append(t2 - t0)
        self.cpu.append(time.process_time() - c0)

    def result(self) -> dict:
        ik, kot = self.ik, np.arange(self.goals.n_tuples)
        return {
            "ik_times_s": self.t_ik,
            "retime_times_s": self.t_rt,
            "total_times_s": self.t_all,
            "median_ik_s": median(self.t_ik),
            "median_retime_s": median(self.t_rt),
            "median_total_s": median(self.t_all),
            "cpu_times_s": self.cpu,
            "median_cpu_s": median(self.cpu),
            "ik_iterations": ik.iterations,
            "ik_max_residual_mm": float(1e3 * ik.position_error.max()),
            "trajectory_duration_s": self.timed.duration,
            "limit_scale": self.timed.limit_scale,
            "tracking": tracking(self.robot, self.goals, ik.angles, kot, self.sep),
        }


def _attempt_label(attempts: list[dict]) -> str:
    """``1``, or the number of solves and each one's separation margin [mm], with ``+mid`` for
    mid-knot separation constraints and ``lim`` for a widened joint-limit margin [rad]."""
    if len(attempts) == 1:
        return "1"
    lim0 = attempts[0].get("limit_margin")
    parts = []
    for a in attempts:
        tok = f"{1e3 * a.get('separation_margin', math.nan):.0f}"
        tok += "+mid" if a.get("midpoints") else ""
        lim = a.get("limit_margin")
        if lim is not None and lim0 is not None and abs(lim - lim0) > 1e-12:
            tok += f" lim {lim:.2f}"
        parts.append(tok)
    return f"{len(attempts)} ({', '.join(parts)} mm)"


#: The functions ``optgesture.pipeline.solve()`` calls, by the stage they are counted in.
STAGES = {
    "load_spec": "load",
    "prepare_scene": "prep",
    "optimize": "optimize",
    "retime": "retime",
    "verify": "verify",
}


@contextlib.contextmanager
def instrumented_pipeline(times: dict[str, float], calls: dict[str, int]):
    """Time the stages inside ``optgesture.solve()``, in its own sequence and retries.

    Wraps the names the pipeline's modules look their stages up by (module globals, restored
    on exit) with timers that add to ``times[stage]`` and count ``calls[name]``. Nothing is
    copied from the pipeline, so the split follows it when its retry logic changes. The
    wrappers cost about a microsecond per call. A stage that no module has is left out.
    """
    import importlib

    modules = [
        importlib.import_module(f"optgesture.pipeline.{m}")
        for m in ("solve", "scene", "once", "retries")
    ]
    saved: list[tuple[Any, str, Any]] = []
    for module in modules:
        for name, stage in STAGES.items():
            fn = getattr(module, name, None)
            if not callable(fn):
                continue
            saved.append((module, name, fn))

            def wrapper(*a, _fn=fn, _stage=stage, _name=name, **k):
                t0 = time.perf_counter()
                try:
                    return _fn(*a, **k)
                finally:
                    times[_stage] = times.get(_stage, 0.0) + time.perf_counter() - t0
                    calls[_name] = calls.get(_name, 0) + 1

            setattr(module, name, wrapper)
    try:
        yield
    finally:
        for module, name, fn in saved:
            setattr(module, name, fn)


def staged_solve(spec_path: Path) -> dict:
    """One ``optgesture.solve(spec)`` with each stage timed (see :func:`instrumented_pipeline`)."""
    times = {k: 0.0 for k in ("load", "prep", "optimize", "retime", "verify")}
    calls: dict[str, int] = {}
    t0 = time.perf_counter()
    with instrumented_pipeline(times, calls):
        r = solve(spec_path)
    times["total"] = time.perf_counter() - t0
    times["other"] = times["total"] - sum(times[k] for k in set(STAGES.values()) if k in times)
    return {
        "times": times,
        "calls": calls,
        "attempts": len(r.path.stats.attempts or [None]),
        "verified": r.verified,
    }


class PipelineBench:
    """Timed ``optgesture.solve(spec)`` runs of one problem (and, optionally, its stages)."""

    def __init__(self, spec_path: Path, stages: bool = False) -> None:
        self.spec_path, self.stages = spec_path, stages
        self.wall: list[float] = []
        self.cpu: list[float] = []
        self.ipopt: list[float] = []
        self.iters: list[int] = []
        self.attempts: list[str] = []
        self.n_attempts: list[int] = []
        self.verified: list[bool] = []
        self.stage_runs: list[dict] = []
        self.stage_times: list[dict[str, float]] = []  # Result.stage_times of each timed run
        self.failures: list[str] = []
        self.result_ = None
        self.warmup_wall = math.nan

    def _one(self) -> None:
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            r = solve(self.spec_path)
        except OptGestureError as exc:
            self.failures.append(f"{type(exc).__name__}: {exc}")
            return
        self.wall.append(time.perf_counter() - t0)
        self.cpu.append(time.process_time() - c0)
        st = r.path.stats.to_dict()
        att = st.get("attempts", [{"separation_margin": 0.0, "midpoints": False}])
        self.ipopt.append(st.get("total_solve_time", st["solve_time"]))
        self.iters.append(st.get("total_iterations", st["iterations"]))
        self.attempts.append(_attempt_label(att))
        self.n_attempts.append(len(att))
        self.verified.append(r.verified)
        self.stage_times.append(dict(r.stage_times))
        self.result_ = r

    def warm_up(self) -> None:
        t0 = time.perf_counter()
        self._one()
        if self.stages:
            try:
                staged_solve(self.spec_path)
            except OptGestureError as exc:
                self.failures.append(f"staged warm-up: {type(exc).__name__}: {exc}")
        self.warmup_wall = time.perf_counter() - t0
        for xs in (self.wall, self.cpu, self.ipopt, self.iters, self.attempts):
            xs.clear()
        self.n_attempts.clear()
        self.verified.clear()
        self.stage_times.clear()

    def run(self) -> None:
        self._one()
        if self.stages:
            try:
                self.stage_runs.append(staged_solve(self.spec_path))
            except OptGestureError as exc:
                self.failures.append(f"staged: {type(exc).__name__}: {exc}")

    def result(self) -> dict:
        r = self.result_
        out: dict[str, Any] = {
            "spec": os.path.relpath(self.spec_path, ROOT),
            "wall_times_s": self.wall,
            "median_wall_s": median(self.wall),
            "min_wall_s": min(self.wall) if self.wall else math.nan,
            "max_wall_s": max(self.wall) if self.wall else math.nan,
            "median_cpu_s": median(self.cpu),
            "median_ipopt_s": median(self.ipopt),
            "iterations": sorted(set(self.iters)),
            "attempts": sorted(set(self.attempts)),
            "n_attempts": sorted(set(self.n_attempts)),
            "verified": sorted(set(self.verified)),
            "warmup_wall_s": self.warmup_wall,
            "failures": self.failures,
            "result_stage_times_s": {
                k: median([st.get(k, 0.0) for st in self.stage_times])
                for k in sorted({k for st in self.stage_times for k in st})
            },
        }
        if r is not None:
            out.update(
                {
                    "robot": r.loaded.spec.robot,
                    "n_targets": r.goals.n_tuples * r.goals.n_effectors,
                    "knots": r.path.angles.shape[0],
                    "summary": r.report.summary(),
                    "failed_checks": [c.name for c in r.report.checks if not c.passed],
                    "verify_metrics": dict(r.report.metrics),
                    "attempt_details": r.path.stats.to_dict().get("attempts"),
                }
            )
        if self.stage_runs:
            keys = self.stage_runs[0]["times"].keys()
            out["stages"] = {k: median([s["times"][k] for s in self.stage_runs]) for k in keys}
            out["stage_calls"] = self.stage_runs[-1]["calls"]
            out["stage_attempts"] = sorted({s["attempts"] for s in self.stage_runs})
            out["stage_verified"] = sorted({s["verified"] for s in self.stage_runs})
        return out


def interleave(benches: dict[str, Any], repeats: int) -> dict[str, dict]:
    """Warm each up, then run them round-robin ``repeats`` times; return their results."""
    for b in benches.values():
        b.warm_up()
    for _ in range(repeats):
        for b in benches.values():
            b.run()
    return {k: b.result() for k, b in benches.items()}


def machine() -> dict:
    """The machine and the library versions."""
    model = cpu_model()

    def version(dist: str) -> str:
        try:
            return importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            return "?"

    import casadi
    import pinocchio

    cc = ""
    for name in (os.environ.get("CC"), "gcc", "cc", "clang"):
        if name and shutil.which(name):
            try:
                run = subprocess.run(
                    [name, "--version"], capture_output=True, text=True, timeout=10
                )
                cc = run.stdout.splitlines()[0] if run.stdout else name
            except (OSError, subprocess.SubprocessError):
                cc = name
            break
    try:
        affinity = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        affinity = None
    return {
        "cpu_model": model,
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "usable_cpus": affinity,
        "python": platform.python_version(),
        "casadi": casadi.__version__,
        "pinocchio": getattr(pinocchio, "__version__", version("pin")),
        "toppra": version("toppra"),
        "numpy": np.__version__,
        "compiler": cc or "none found",
    }


# --------------------------------------------------------------------------------------------
# report


def ms(x: float | None) -> str:
    return "    n/a" if x is None or not math.isfinite(x) else f"{1e3 * x:7.1f}"


def mm(x: float | None) -> str:
    return "   n/a" if x is None or not math.isfinite(x) else f"{x:6.3f}"


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def its(r: dict) -> str:
    i = r["iterations"]
    if not i:
        return "n/a"
    return str(i[0]) if len(i) == 1 else f"{i[0]}-{i[-1]}"


def joined(xs: list) -> str:
    return "/".join(str(x) for x in xs) if xs else "n/a"


def report(res: dict) -> list[str]:
    L: list[str] = []
    m, p = res["machine"], res["problem"]
    L.append("optgesture solve benchmark")
    L.append(
        f"machine: {m['cpu_model'] or '?'} ({m['machine']}), {m['cpu_count']} cores "
        f"({m['usable_cpus']} usable); python {m['python']}, casadi {m['casadi']}, "
        f"pinocchio {m['pinocchio']}, toppra {m['toppra']}, numpy {m['numpy']}; "
        f"C compiler: {m['compiler']}"
    )
    la, lb = res["loadavg_start"], res["loadavg_end"]
    L.append(
        f"load average (1/5/15 min): {la[0]:.2f} {la[1]:.2f} {la[2]:.2f} at the start, "
        f"{lb[0]:.2f} {lb[1]:.2f} {lb[2]:.2f} at the end"
    )
    L.append(
        f"reference: {p['spec']}: {p['n_targets']} targets = {p['n_tuples']} tuples x "
        f"{p['n_effectors']} hands, K = {p['knots']} knots, nv = {p['nv']}; separation enforced "
        f"{1e3 * p['dmin']:.0f} + {1e3 * p['separation_margin']:.0f} = "
        f"{1e3 * p['separation']:.0f} mm; {p['n_free']} of {p['n_targets']} targets free "
        f"(their tuple's goals >= {1e3 * p['separation']:.0f} mm apart)"
    )
    L.append(
        f"{res['repeats']} timed runs per figure after one warm-up each; the variants of a "
        "section run interleaved (round-robin)"
    )
    L.append("")

    # 1 ------------------------------------------------------------------------------------
    L.append("1. Optimizer alone: optimize(robot, goals, settings) on the reference")
    hdr = (
        f"{'variant':20s} {'iter':>7s} {'solve':>7s} {'min':>7s} {'max':>7s} {'warm-st':>7s} "
        f"{'build':>8s} {'err max':>7s} {'mean':>6s} {'free max':>8s} {'free':>5s} "
        f"{'T traj':>6s} {'fail':>4s}"
    )
    L.append(hdr)
    L.append(
        f"{'':20s} {'':>7s} {'[ms]':>7s} {'[ms]':>7s} {'[ms]':>7s} {'[ms]':>7s} {'[ms]':>8s} "
        f"{'[mm]':>7s} {'[mm]':>6s} {'[mm]':>8s} {'':>5s} {'[s]':>6s}"
    )
    L.append("-" * len(hdr))
    labels = {"sx": "a) SX, ws=rest", "jit": "b) jit, ws=rest", "ik": "c) SX, ws=ik"}
    opt = res["optimizer"]
    for key, label in labels.items():
        r = opt[key]
        t = r.get("tracking", {})
        build = r.get("build_time_s", math.nan)
        L.append(
            f"{label:20s} {its(r):>7s} {ms(r['median_solve_s'])} {ms(r['min_solve_s'])} "
            f"{ms(r['max_solve_s'])} {ms(r['median_warm_start_s'])} "
            f"{ms(build).strip():>8s} "
            f"{mm(t.get('max_error_mm', math.nan)):>7s} {mm(t.get('mean_error_mm', math.nan))} "
            f"{mm(t.get('max_error_free_mm', math.nan)):>8s} "
            f"{str(t.get('n_free', 0)) + '/' + str(t.get('n_targets', 0)):>5s} "
            f"{r.get('trajectory_duration_s', math.nan):6.2f} {r['n_failed']:4d}"
        )
    sx, jit, ik = opt["sx"], opt["jit"], opt["ik"]
    cached = "loaded from the cache" if jit.get("jit_cached") else "compiled in this run"
    L.append(
        f"  jit build: {ms(jit.get('build_time_s')).strip()} ms ({cached}; cache "
        f"{res['cache_dir']}); jit solve / SX solve = "
        f"{jit['median_solve_s'] / sx['median_solve_s']:.2f}, "
        f"{1e3 * jit['median_solve_s'] / max(jit['median_iterations'], 1):.2f} vs "
        f"{1e3 * sx['median_solve_s'] / max(sx['median_iterations'], 1):.2f} ms/iteration"
    )
    L.append(
        f"  ws=ik: warm start {ms(ik['median_warm_start_s']).strip()} ms + solve "
        f"{ms(ik['median_solve_s']).strip()} ms = {ms(ik['median_total_s']).strip()} ms "
        f"({ik['median_iterations']:.0f} vs {sx['median_iterations']:.0f} iterations for "
        f"ws=rest); the warm-start IK alone: {res['ik_warm_start_iterations']} DLS steps, "
        f"residual max {res['ik_warm_start_residual_mm']:.1f} mm / "
        f"{res['ik_warm_start_axis_error_max_deg']:.0f} deg"
    )
    L.append(
        "  process CPU time of whole optimize() calls: "
        + ", ".join(f"{k} {ms(opt[k]['median_cpu_s']).strip()} ms" for k in labels)
    )
    for key in labels:
        w = opt[key].get("tracking", {}).get("worst_free", [])
        if w:
            L.append(
                f"  worst free targets, {key}: "
                + ", ".join(
                    f"{x['effector']} #{x['tuple']} {x['error_mm']:.3f} mm (hands "
                    f"{x['hand_distance_mm']:.0f} mm apart)"
                    for x in w
                )
            )
    for key in labels:
        for f in opt[key]["failures"]:
            L.append(f"  FAILED {key} ({f['run']}): {f['msg']}")
    L.append("")

    # 2 ------------------------------------------------------------------------------------
    pl = res["pipeline"]
    L.append(
        "2. Full pipeline: optgesture.solve(spec) on the reference (spec settings: "
        f"{'jit' if p['settings'].get('jit') else 'SX'})"
    )
    L.append(
        f"  median {ms(pl['median_wall_s']).strip()} ms (min {ms(pl['min_wall_s']).strip()}, max "
        f"{ms(pl['max_wall_s']).strip()}; CPU {ms(pl['median_cpu_s']).strip()} ms; warm-up "
        f"{ms(pl['warmup_wall_s']).strip()} ms incl. the staged warm-up), attempts "
        f"{joined(pl['attempts'])}, Ipopt iterations {joined(pl['iterations'])}, Ipopt time "
        f"{ms(pl['median_ipopt_s']).strip()} ms, verified {joined(pl['verified'])}"
    )
    if "summary" in pl:
        vm = pl["verify_metrics"]
        L.append(
            f"  verify: {pl['summary']}; free max "
            f"{vm.get('position_error_max_free_mm', math.nan):.3f} mm, "
            f"{vm.get('constrained_targets', math.nan):.0f} constrained, hands >= "
            f"{1e3 * vm.get('min_effector_distance_m', math.nan):.1f} mm apart"
        )
    st = pl.get("stages")
    if st:
        calls = pl.get("stage_calls", {})
        missing = [n for n in STAGES if n not in calls]
        L.append(
            "  stages inside solve() (medians; optimize/retime/verify summed over attempts): "
            f"load_spec {ms(st['load']).strip()} + robot/object/samples/goals "
            f"{ms(st['prep']).strip()} + optimize {ms(st['optimize']).strip()} "
            f"({calls.get('optimize', 0)} call(s)) + retime {ms(st['retime']).strip()} + verify "
            f"{ms(st['verify']).strip()} + rest {ms(st['other']).strip()} ms = "
            f"{ms(st['total']).strip()} ms (attempts {joined(pl['stage_attempts'])}, verified "
            f"{joined(pl['stage_verified'])})"
        )
        if missing:
            L.append(f"  (not timed: optgesture.pipeline no longer calls {', '.join(missing)})")
    for f in pl["failures"]:
        L.append(f"  FAILED: {f}")

    def split(r: dict) -> str:
        st = r.get("result_stage_times_s") or {}
        return ", ".join(f"{k} {1e3 * v:.0f}" for k, v in st.items()) + " ms"

    L.append(f"  Result.stage_times (medians): {split(pl)}")
    pp = res.get("pipeline_points")
    if pp:
        L.append(f"  points: Result.stage_times (medians): {split(pp)}")
        L.append(
            f"  the same spec with the seed's point samples (depiction.technique: points): median "
            f"{ms(pp['median_wall_s']).strip()} ms, verified {joined(pp['verified'])}; the "
            f"reference takes {pl['median_wall_s'] / pp['median_wall_s']:.2f}x"
        )
    L.append("")

    # 3 ------------------------------------------------------------------------------------
    b = res["baseline"]
    t = b["tracking"]
    L.append("3. Baseline: per-waypoint position-only IK (solve_ik) + TOPP-RA (retime)")
    L.append(
        f"  median {ms(b['median_total_s']).strip()} ms = IK {ms(b['median_ik_s']).strip()} + "
        f"TOPP-RA {ms(b['median_retime_s']).strip()} ms (CPU {ms(b['median_cpu_s']).strip()} ms); "
        f"{b['ik_iterations']} DLS steps; error max {t['max_error_mm']:.3f} mm, mean "
        f"{t['mean_error_mm']:.3f}, free max {mm(t['max_error_free_mm']).strip()} mm "
        f"({t['n_free']}/{t['n_targets']} free); hands >= {t['min_hand_distance_mm']:.0f} mm "
        f"apart; T traj {b['trajectory_duration_s']:.2f} s (limit scale {b['limit_scale']:.4f})"
    )
    ra = res["ratio"]
    L.append(
        f"  ratio optimizer / baseline: a) SX solve {ra['sx']:.2f}x, b) jit solve "
        f"{ra['jit']:.2f}x, c) ws=ik warm start + solve {ra['ik']:.2f}x; full pipeline "
        f"{ra['pipeline']:.2f}x"
    )
    L.append("")

    # 4 ------------------------------------------------------------------------------------
    L.append(
        f"4. Scaling with the number of knots (same {p['n_targets']} targets, ws=rest; "
        f"K = {p['knots']}: section 1)"
    )
    hdr = (
        f"{'K':>4s} {'variant':7s} {'solve [ms]':>10s} {'min':>7s} {'max':>7s} {'iter':>7s} "
        f"{'build [ms]':>10s} {'ms/iter':>7s} {'err max [mm]':>12s} {'free max':>8s} {'fail':>4s}"
    )
    L.append(hdr)
    L.append("-" * len(hdr))
    rows = [(p["knots"], "SX", opt["sx"]), (p["knots"], "jit", opt["jit"])]
    for key, r in res["scaling"].items():
        kind, K = key.split("_")
        rows.append((int(K), kind.replace("sx", "SX"), r))
    rows.sort(key=lambda x: (x[0], x[1] != "SX"))
    for K, kind, r in rows:
        t = r.get("tracking", {})
        per = r["median_solve_s"] / r["median_iterations"] if r["median_iterations"] else math.nan
        L.append(
            f"{K:4d} {kind:7s} {ms(r['median_solve_s']):>10s} {ms(r['min_solve_s'])} "
            f"{ms(r['max_solve_s'])} {its(r):>7s} {ms(r.get('build_time_s', math.nan)):>10s} "
            f"{ms(per)} {mm(t.get('max_error_mm', math.nan)):>12s} "
            f"{mm(t.get('max_error_free_mm', math.nan)):>8s} {r['n_failed']:4d}"
        )
    if not res["jit_scaling"]:
        L.append(
            "  (jit for K = 32, 64 not measured: pass --jit-scaling; each compile takes 15-70 s)"
        )
    L.append("")

    # 5 ------------------------------------------------------------------------------------
    L.append("5. Bundled problems: optgesture.solve(spec), full pipeline (spec settings)")
    hdr = (
        f"{'problem':26s} {'robot':6s} {'tgts':>4s} {'K':>3s} {'median':>7s} {'min':>7s} "
        f"{'max':>7s} {'Ipopt':>7s} {'iter':>7s} {'attempts':18s} {'verified':8s} {'free max':>8s}"
    )
    L.append(hdr)
    L.append(
        f"{'':26s} {'':6s} {'':>4s} {'':>3s} {'[ms]':>7s} {'[ms]':>7s} {'[ms]':>7s} "
        f"{'[ms]':>7s} {'(total)':>7s} {'':18s} {'':8s} {'[mm]':>8s}"
    )
    L.append("-" * len(hdr))
    for name, r in res["problems"].items():
        vm = r.get("verify_metrics", {})
        ref = " (ref, §2)" if name == p["spec"] else ""
        L.append(
            f"{Path(name).stem + ref:26s} {str(r.get('robot', '?')):6s} "
            f"{r.get('n_targets', 0):4d} {r.get('knots', 0):3d} {ms(r['median_wall_s'])} "
            f"{ms(r['min_wall_s'])} {ms(r['max_wall_s'])} {ms(r['median_ipopt_s'])} "
            f"{joined(r['iterations']):>7s} {joined(r['attempts']):18s} "
            f"{joined(r['verified']):8s} "
            f"{mm(vm.get('position_error_max_free_mm', math.nan)):>8s}"
        )
    for name, r in res["problems"].items():
        if r.get("failed_checks"):
            L.append(
                f"  {Path(name).stem}: failed checks {', '.join(r['failed_checks'])}: "
                f"{r['summary']}"
            )
        for f in r["failures"]:
            L.append(f"  {Path(name).stem} FAILED: {f}")
    L.append("")

    # 6 ------------------------------------------------------------------------------------
    L.append("6. Targets of the issue")
    hdr = f"{'target':60s} {'measured':>24s} {'':>5s}"
    L.append(hdr)
    L.append("-" * len(hdr))
    for row in res["targets"]:
        L.append(f"{row['target']:60s} {row['measured']:>24s} {verdict(row['pass']):>5s}")
    L.append("")
    L.append(f"total benchmark time {res['bench_time_s']:.1f} s")
    return L


def targets(res: dict) -> list[dict]:
    rows = []
    base = res["baseline"]["median_total_s"]
    for key, label in (("sx", "a) SX"), ("jit", "b) jit")):
        r = res["optimizer"][key]
        sol = r["median_solve_s"]
        rows.append(
            {
                "id": f"solve_{key}",
                "target": f"{label}: median solve of the reference <= "
                f"{1e3 * TARGET_SOLVE_S:.0f} ms",
                "measured": f"{1e3 * sol:.1f} ms",
                "value": sol,
                "pass": bool(sol <= TARGET_SOLVE_S),
            }
        )
    for key, label in (("sx", "a) SX"), ("jit", "b) jit")):
        ratio = res["ratio"][key]
        rows.append(
            {
                "id": f"ratio_{key}",
                "target": f"{label}: <= {TARGET_RATIO:.0f}x the baseline ({1e3 * base:.1f} ms)",
                "measured": f"{ratio:.2f}x",
                "value": ratio,
                "pass": bool(ratio <= TARGET_RATIO),
            }
        )
    for key, label in (("sx", "a) SX"), ("jit", "b) jit")):
        r = res["optimizer"][key]
        t = r.get("tracking", {})
        free, nfree = t.get("max_error_free_mm", math.nan), t.get("n_free", 0)
        rows.append(
            {
                "id": f"error_{key}",
                "target": f"{label}: error <= {TARGET_ERROR_MM:.0f} mm at every free target",
                "measured": f"{free:.3f} mm ({nfree}/{t.get('n_targets', 0)} free)",
                "value": free,
                # vacuous if no target is free: a miss, it says nothing
                "pass": bool(nfree > 0 and free <= TARGET_ERROR_MM and r["n_failed"] == 0),
            }
        )
    pp = res.get("pipeline_points")
    if pp:
        ratio = res["pipeline"]["median_wall_s"] / pp["median_wall_s"]
        rows.append(
            {
                "id": "technique_time",
                "target": f"full solve of the reference (its default technique) <= "
                f"{TARGET_TECHNIQUE_RATIO:g}x the seed's point samples "
                f"({1e3 * pp['median_wall_s']:.0f} ms)",
                "measured": f"{ratio:.2f}x",
                "value": ratio,
                "pass": bool(ratio <= TARGET_TECHNIQUE_RATIO),
            }
        )
    return rows


def jsonable(x: Any) -> Any:
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items() if not str(k).startswith("_")}
    if isinstance(x, (list, tuple)):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (np.floating, float)):
        return None if not math.isfinite(float(x)) else float(x)
    if isinstance(x, np.integer):
        return int(x)
    return x


def run(args: argparse.Namespace, cache: Path) -> dict:
    repeats = max(5, args.repeats)
    t_bench = time.perf_counter()
    res: dict[str, Any] = {
        "repeats": repeats,
        "loadavg_start": [round(v, 2) for v in os.getloadavg()],
        "machine": machine(),
        "cache_dir": str(cache),
        "jit_scaling": bool(args.jit_scaling),
    }

    # goals built once by the scene solve() starts from
    scene = prepare_scene(load_spec(SPEC))
    loaded, robot, goals = scene.loaded, scene.robot, scene.goals
    settings = loaded.spec.optimization
    dmin = (
        robot.config.min_effector_distance
        if settings.min_effector_distance is None
        else settings.min_effector_distance
    )
    margin = float(settings.separation_margin)
    sep = dmin + margin
    K = settings.knots or goals.n_tuples
    res["problem"] = {
        "spec": str(SPEC.relative_to(ROOT)),
        "n_tuples": goals.n_tuples,
        "n_effectors": goals.n_effectors,
        "n_targets": goals.n_tuples * goals.n_effectors,
        "knots": K,
        "nv": robot.nv,
        "dmin": dmin,
        "separation_margin": margin,
        "separation": sep,
        "n_free": int(free_targets(goals, sep).sum()),
        "goal_pair_distance_mm": (
            1e3 * np.linalg.norm(goals.positions[:, 0] - goals.positions[:, 1], axis=1)
        ).tolist()
        if goals.n_effectors == 2
        else [],
        "settings": settings.model_dump(),
    }

    # 1 + 3: optimizer variants and the baseline, interleaved
    def variant(**update) -> OptimizerBench:
        return OptimizerBench(robot, goals, settings.model_copy(update=update), sep)

    benches: dict[str, Any] = {
        "sx": variant(warm_start="rest", jit=False),
        "jit": variant(warm_start="rest", jit=True),
        "ik": variant(warm_start="ik", jit=False),
        "baseline": BaselineBench(robot, goals, sep),
    }
    got = interleave(benches, repeats)
    res["baseline"] = got.pop("baseline")
    res["optimizer"] = got
    # quality of the IK warm start itself (orientation-aware IK, as optimize() calls it)
    ik_ws = solve_ik(robot, goals.positions, -goals.normals)
    res["ik_warm_start_residual_mm"] = float(1e3 * ik_ws.position_error.max())
    res["ik_warm_start_iterations"] = ik_ws.iterations
    res["ik_warm_start_axis_error_max_deg"] = float(np.degrees(ik_ws.axis_error.max()))

    # 2: the full pipeline on the reference, and its stages; against the seed's point samples
    # (the same spec with depiction.technique: points), interleaved in the same run
    seed = Path(tempfile.mkdtemp(prefix="solve_bench_")) / "pr2_ball_points.yaml"
    seed.write_text(SPEC.read_text(encoding="utf-8") + "depiction: {technique: points}\n")
    full = interleave(
        {"ref": PipelineBench(SPEC, stages=True), "points": PipelineBench(seed)}, repeats
    )
    res["pipeline"], res["pipeline_points"] = full["ref"], full["points"]

    b = res["baseline"]["median_total_s"]
    o = res["optimizer"]
    res["ratio"] = {
        "sx": o["sx"]["median_solve_s"] / b,
        "jit": o["jit"]["median_solve_s"] / b,
        "ik": o["ik"]["median_total_s"] / b,
        "ik_solve_only": o["ik"]["median_solve_s"] / b,
        "pipeline": res["pipeline"]["median_wall_s"] / b,
    }

    # 4: scaling
    scaling = {f"sx_{Kx}": variant(knots=Kx, warm_start="rest", jit=False) for Kx in SCALING_KNOTS}
    if args.jit_scaling:
        scaling.update(
            {f"jit_{Kx}": variant(knots=Kx, warm_start="rest", jit=True) for Kx in SCALING_KNOTS}
        )
    res["scaling"] = interleave(scaling, repeats)

    # 5: the bundled problems (the reference again, for comparison: its §2 figures)
    others = {
        str(f.relative_to(ROOT)): PipelineBench(f)
        for f in PROBLEMS
        if f.resolve() != SPEC.resolve()
    }
    res["problems"] = {res["pipeline"]["spec"]: res["pipeline"], **interleave(others, repeats)}

    res["targets"] = targets(res)
    res["loadavg_end"] = [round(v, 2) for v in os.getloadavg()]
    res["bench_time_s"] = time.perf_counter() - t_bench
    return res


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=7, help="timed runs per figure (>= 5)")
    ap.add_argument("--json", type=Path, help="write all figures to this JSON file")
    ap.add_argument(
        "--cache-dir",
        type=Path,
        help="folder for the compiled NLPs (OPTGESTURE_CACHE_DIR); default: a temporary folder, "
        "so that the jit compile is measured; pass one to reuse its compiled libraries",
    )
    ap.add_argument(
        "--jit-scaling",
        action="store_true",
        help="also measure jit for K = 32, 64 (a compile of 15-70 s each, unless cached)",
    )
    args = ap.parse_args(argv)
    with cache_folder(args.cache_dir, "optgesture-bench-") as (cache, temporary):
        res = run(args, cache)
    if temporary:
        res["cache_dir"] += " (temporary, removed)"
    print("\n".join(report(res)))
    if args.json:
        args.json.write_text(json.dumps(jsonable(res), indent=2) + "\n", encoding="utf-8")
        print(f"figures written to {args.json}")
    return 0


if __name__ == "__main__":
    run_main(main)
