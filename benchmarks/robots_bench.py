"""Benchmark of the reference problem on every bundled robot: PR2, Baxter, iCub, Pepper, NAO.

The reference problem (``problems/pr2_ball.yaml``: both arms trace a sphere, 32 surface
samples) is scaled to each robot's gesture space: ``robot`` is set to the robot,
``object.centre`` and ``object.size`` to the robot config's ``gesture_space``; the sampling
and the weights are kept. Each problem is solved by the full pipeline (``optgesture.solve``):
once untimed (the warm-up: robot loading, collision decomposition, NLP build), then
``--repeats`` timed runs, round-robin over the robots. The table gives the medians of the
timed runs: solve time, Ipopt iterations, position and orientation error, and what the
pipeline did (verification, degradation steps, collision geometry, constrained targets).

Usage::

    PYTHONPATH=. python3 benchmarks/robots_bench.py [--repeats 3] [--robots pr2,icub]
        [--cache-dir DIR]

Pepper and NAO need the PyPI package qibullet (``pip install "optgesture[softbank]"``); without
it they are skipped, and the output says so. The exit code is 0 whatever the figures (a
benchmark, not a test). See benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import importlib.metadata
import importlib.util
import math
import os
import statistics
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from common import cache_folder, machine, print_footer, run_main  # noqa: E402 - benchmarks/common.py

import optgesture  # noqa: E402
from optgesture.errors import OptGestureError, SolveError  # noqa: E402
from optgesture.nlp.problem import solvers_built  # noqa: E402
from optgesture.robot.model import load_robot  # noqa: E402
from optgesture.spec import LoadedSpec, spec_from_dict  # noqa: E402
from optgesture.spec.load import read_yaml  # noqa: E402

SPEC = ROOT / "problems" / "pr2_ball.yaml"
ROBOTS = ("pr2", "baxter", "icub", "pepper", "nao")
#: robots whose URDF comes from the PyPI package qibullet
SOFTBANK = ("pepper", "nao")

#: the modules that look ``optimize`` up by name (every Ipopt call goes through one of them)
OPTIMIZE_CALLERS = (
    "optgesture.pipeline.retries",
    "optgesture.nlp.avoid",
    "optgesture.nlp.sequential",
)


# --------------------------------------------------------------------------------------------
# the problems


def reference_for(name: str, base: dict[str, Any]) -> tuple[dict[str, Any], Any]:
    """The reference problem's content scaled to robot ``name``'s gesture space, and its config.

    Raises:
        MissingExtraError: the robot's URDF package is not installed.

    """
    config = load_robot(name).config
    data = copy.deepcopy(base)
    data["name"] = f"{name}_ball"
    data["robot"] = name
    data["object"]["centre"] = [float(x) for x in config.gesture_space.centre]
    data["object"]["size"] = float(config.gesture_space.size)
    return data, config


def make_spec(data: dict[str, Any], name: str) -> LoadedSpec:
    return spec_from_dict(copy.deepcopy(data), f"<{name}: {SPEC.name} scaled>", SPEC.parent)


# --------------------------------------------------------------------------------------------
# measurements


@contextlib.contextmanager
def count_ipopt(tally: dict[str, float]):
    """Count every Ipopt call inside ``optgesture.solve()``: calls, iterations, solve time.

    Wraps the ``optimize`` names of :data:`OPTIMIZE_CALLERS` (module globals, restored on exit).
    Unlike ``path.stats``, which describes the problem finally solved, this includes the solves
    of the degradation steps that failed, and the solves that raised :class:`SolveError`.
    """
    import importlib

    saved = []
    for modname in OPTIMIZE_CALLERS:
        try:
            mod = importlib.import_module(modname)
        except ImportError:
            continue
        fn = getattr(mod, "optimize", None)
        if not callable(fn):
            continue
        saved.append((mod, fn))

        def wrapper(*a, _fn=fn, **k):
            try:
                path = _fn(*a, **k)
            except SolveError as exc:
                st = exc.stats.to_dict() if exc.stats else {}
                tally["calls"] += 1
                tally["iterations"] += max(int(st.get("iterations", 0)), 0)
                tally["solve_time"] += float(st.get("solve_time", 0.0))
                raise
            tally["calls"] += 1
            tally["iterations"] += path.stats.iterations
            tally["solve_time"] += path.stats.solve_time
            return path

        mod.optimize = wrapper
    try:
        yield tally
    finally:
        for mod, fn in saved:
            mod.optimize = fn


def new_tally() -> dict[str, float]:
    return {"calls": 0, "iterations": 0, "solve_time": 0.0}


def median(xs: list[float]) -> float:
    return float(statistics.median(xs)) if xs else math.nan


def degradation_label(steps: list[dict]) -> str:
    """``32 -> 16 -> 8 points``, ``size 0.3 -> 0.24 m``...; ``-`` when none was taken."""
    if not steps:
        return "-"
    parts: list[str] = []
    i = 0
    while i < len(steps):
        key = steps[i].get("key", steps[i].get("step", "?"))
        chain = [steps[i].get("from"), steps[i].get("to")]
        while i + 1 < len(steps) and steps[i + 1].get("key") == key:
            i += 1
            chain.append(steps[i].get("to"))
        i += 1
        if key == "sampling.n":
            parts.append(" -> ".join(str(x) for x in chain) + " points")
        elif key == "object.size":
            parts.append("size " + " -> ".join(f"{x:.3g}" for x in chain) + " m")
        else:
            parts.append(f"{key} " + " -> ".join(str(x) for x in chain))
    return "; ".join(parts)


@dataclass
class RobotBench:
    """The warm-up and the timed runs of one robot's problem."""

    name: str
    data: dict[str, Any]
    config: Any
    error: str | None = None
    warmup_wall: float = math.nan
    warmup_build: float = math.nan
    warmup_solvers: int = 0
    warmup_tally: dict[str, float] = field(default_factory=new_tally)
    wall: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    opt_time: list[float] = field(default_factory=list)
    iterations: list[int] = field(default_factory=list)
    n_attempts: list[int] = field(default_factory=list)
    all_calls: list[dict[str, float]] = field(default_factory=list)
    verified: list[bool] = field(default_factory=list)
    degraded: list[str] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)
    result: Any = None

    def warm_up(self) -> None:
        spec = make_spec(self.data, self.name)
        n0 = solvers_built()
        t0 = time.perf_counter()
        try:
            with count_ipopt(self.warmup_tally):
                r = optgesture.solve(spec)
        except OptGestureError as exc:
            self.error = f"warm-up: {type(exc).__name__}: {str(exc).splitlines()[0]}"
            return
        finally:
            self.warmup_wall = time.perf_counter() - t0
            self.warmup_solvers = solvers_built() - n0
        self.warmup_build = float(r.path.stats.build_time)
        self.result = r

    def run(self) -> None:
        if self.error is not None:
            return
        spec = make_spec(self.data, self.name)
        tally = new_tally()
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            with count_ipopt(tally):
                r = optgesture.solve(spec)
        except OptGestureError as exc:
            self.failures.append(f"{type(exc).__name__}: {str(exc).splitlines()[0]}")
            return
        self.wall.append(time.perf_counter() - t0)
        self.cpu.append(time.process_time() - c0)
        st = r.path.stats.to_dict()
        self.opt_time.append(float(st.get("total_solve_time", st["solve_time"])))
        self.iterations.append(int(st.get("total_iterations", st["iterations"])))
        self.n_attempts.append(len(st.get("attempts", [None])))
        self.all_calls.append(tally)
        self.verified.append(r.verified)
        self.degraded.append(degradation_label(r.degradation))
        self.result = r

    # summaries of the last result -----------------------------------------------------------

    def arm_dof(self) -> str:
        dofs = sorted({len(e.joints) for e in self.config.end_effectors})
        return "/".join(str(d) for d in dofs)

    def constrained(self) -> tuple[int, int]:
        targets = self.result.report.targets
        return sum(bool(t.get("constrained")) for t in targets), len(targets)

    def separation(self) -> float:
        """The separation the verification judged the targets against [m]."""
        r = self.result
        dmin = r.loaded.spec.optimization.min_effector_distance
        dmin = self.config.min_effector_distance if dmin is None else dmin
        attempts = r.path.stats.to_dict().get("attempts") or [{}]
        margin = attempts[-1].get("separation_margin", r.loaded.spec.optimization.separation_margin)
        return float(dmin + margin)


def interleave(benches: list[RobotBench], repeats: int) -> None:
    """Warm each up, then run them round-robin ``repeats`` times (a change in load hits all)."""
    for b in benches:
        print(f"  warm-up {b.name} ...", flush=True)
        b.warm_up()
    for k in range(repeats):
        print(f"  timed round {k + 1}/{repeats} ...", flush=True)
        for b in benches:
            b.run()


# --------------------------------------------------------------------------------------------
# report


def machine_info() -> dict[str, Any]:
    return machine(("optgesture", "casadi", "pin", "coal", "toppra", "numpy", "qibullet"))


def fnum(x: float, spec: str, width: int) -> str:
    return f"{x:{width}{spec}}" if math.isfinite(x) else f"{'-':>{width}s}"


def span(xs: list[int]) -> str:
    """``55``, or ``54-56`` when the runs differed."""
    if not xs:
        return "-"
    lo, hi = min(xs), max(xs)
    return str(lo) if lo == hi else f"{lo}-{hi}"


def verified_label(xs: list[bool]) -> str:
    if not xs:
        return "-"
    if all(xs):
        return "yes"
    if not any(xs):
        return "no"
    return f"{sum(xs)}/{len(xs)}"


COLUMNS = (
    # header, unit, width, alignment
    ("robot", "", 7, "<"),
    ("DoF", "/arm", 4, ">"),
    ("size", "[m]", 5, ">"),
    ("verified", "", 8, "<"),
    ("degradation", "", 20, "<"),
    ("iter", "", 5, ">"),
    ("optim", "[ms]", 7, ">"),
    ("wall", "[ms]", 7, ">"),
    ("build", "[ms]", 6, ">"),
    ("pos max", "[mm]", 7, ">"),
    ("mean", "[mm]", 6, ">"),
    ("free", "max", 6, ">"),
    ("ori max", "[deg]", 7, ">"),
    ("mean", "[deg]", 6, ">"),
    ("geometry", "", 8, "<"),
    ("constrained", "targets", 11, ">"),
)


def row(cells: list[str]) -> str:
    return " ".join(f"{c:{a}{w}s}" for (_, _, w, a), c in zip(COLUMNS, cells, strict=True)).rstrip()


def table(benches: list[RobotBench]) -> list[str]:
    hdr = row([c[0] for c in COLUMNS])
    lines = [hdr, row([c[1] for c in COLUMNS]), "-" * len(hdr)]
    for b in benches:
        if b.error is not None or b.result is None or not b.wall:
            why = b.error or "; ".join(b.failures[:1]) or "no result"
            lines.append(f"{b.name:7s} not measured: {why}")
            continue
        m = b.result.report.metrics
        n_con, n_all = b.constrained()
        degr = sorted(set(b.degraded))
        lines.append(
            row(
                [
                    b.name,
                    b.arm_dof(),
                    f"{b.data['object']['size']:.3g}",
                    verified_label(b.verified),
                    " | ".join(degr),
                    span(b.iterations),
                    fnum(1e3 * median(b.opt_time), ".0f", 7),
                    fnum(1e3 * median(b.wall), ".0f", 7),
                    fnum(1e3 * b.warmup_build, ".0f", 6),
                    fnum(m.get("position_error_max_mm", math.nan), ".2f", 7),
                    fnum(m.get("position_error_mean_mm", math.nan), ".2f", 6),
                    fnum(m.get("position_error_max_free_mm", math.nan), ".2f", 6)
                    if n_con < n_all
                    else f"{'-':>6s}",  # verify reports 0 when no target is free
                    fnum(m.get("orientation_error_max_deg", math.nan), ".1f", 7),
                    fnum(m.get("orientation_error_mean_deg", math.nan), ".1f", 6),
                    str(m.get("collision_geometry", "-")),
                    f"{n_con}/{n_all} {100 * n_con / max(n_all, 1):3.0f}%",
                ]
            )
        )
    return lines


def details(benches: list[RobotBench]) -> list[str]:
    """Per robot: the warm-up, every Ipopt call, the separation, the degradation's reasons."""
    hdr = (
        f"{'robot':7s} {'warm-up':>8s} {'solvers':>7s} {'Ipopt calls':>11s} {'iter':>5s} "
        f"{'Ipopt':>7s} {'attempts':>8s} {'cpu':>7s} {'d_sep':>6s} {'targets':>7s}"
    )
    units = (
        f"{'':7s} {'[s]':>8s} {'built':>7s} {'(all)':>11s} {'(all)':>5s} {'[ms]':>7s} "
        f"{'(last)':>8s} {'[ms]':>7s} {'[mm]':>6s} {'':>7s}"
    )
    lines = [hdr, units, "-" * len(hdr)]
    notes = []
    for b in benches:
        if b.error is not None or b.result is None or not b.wall:
            continue
        calls = [int(t["calls"]) for t in b.all_calls]
        its = [int(t["iterations"]) for t in b.all_calls]
        ipopt = median([t["solve_time"] for t in b.all_calls])
        r = b.result
        lines.append(
            f"{b.name:7s} {b.warmup_wall:8.2f} {b.warmup_solvers:7d} {span(calls):>11s} "
            f"{span(its):>5s} {fnum(1e3 * ipopt, '.0f', 7)} {span(b.n_attempts):>8s} "
            f"{fnum(1e3 * median(b.cpu), '.0f', 7)} {1e3 * b.separation():6.0f} "
            f"{r.goals.n_tuples * r.goals.n_effectors:7d}"
        )
        for s in r.degradation:
            notes.append(
                f"  {b.name}: {s.get('step')} {s.get('key')} {s.get('from')} -> {s.get('to')} "
                f"({s.get('failure')}): {s.get('why')}"
            )
        for f in b.failures:
            notes.append(f"  {b.name}: a timed run failed: {f}")
    if notes:
        lines += ["degradation steps and failures (last timed run):"] + notes
    return lines


# --------------------------------------------------------------------------------------------
# main


def run(args: argparse.Namespace, cache: str) -> None:
    t_bench = time.perf_counter()
    m = machine_info()
    base = read_yaml(SPEC)  # as load_spec() reads it
    ref = make_spec(base, "reference").spec
    names = [n.strip() for n in args.robots.split(",") if n.strip()]
    repeats = max(1, args.repeats)
    print("optgesture robots benchmark: the reference problem on every bundled robot")
    print(
        f"{SPEC.relative_to(ROOT)} ({ref.object.primitive}, {ref.sampling.n} "
        f"{ref.sampling.mode} samples, weights position {ref.optimization.weights.position:g}, "
        f"orientation {ref.optimization.weights.orientation:g}) with robot, object.centre and "
        "object.size set to each robot's gesture_space"
    )
    print(
        f"1 untimed warm-up + {repeats} timed runs per robot (round-robin), medians; load "
        f"average {os.getloadavg()[0]:.2f}; OPTGESTURE_CACHE_DIR={cache}"
    )
    benches: list[RobotBench] = []
    skipped: list[str] = []
    has_qibullet = importlib.util.find_spec("qibullet") is not None
    for name in names:
        if name in SOFTBANK and not has_qibullet:
            skipped.append(
                f"{name}: skipped, the PyPI package qibullet is not installed (its URDF comes "
                'from it: pip install "optgesture[softbank]")'
            )
            continue
        try:
            data, config = reference_for(name, base)
        except OptGestureError as exc:  # MissingExtraError, or RobotConfigError wrapping it
            skipped.append(f"{name}: skipped, the robot did not load: {exc}")
            continue
        benches.append(RobotBench(name, data, config))
    interleave(benches, repeats)
    print()

    print(f"The reference problem per robot (medians of {repeats} timed runs)")
    print("\n".join(table(benches)))
    for line in skipped:
        print(line)
    print()
    print("\n".join(details(benches)))
    print()

    print("Columns")
    print(
        "  DoF: joints per arm; size: object.size (sphere diameter) from gesture_space; "
        "verified: result.verified; degradation: the steps solve() took (result.degradation)"
    )
    print(
        "  iter, optim: Ipopt iterations and time summed over the attempts of the problem "
        "finally solved (path.stats total_iterations, total_solve_time); wall: the whole "
        "optgesture.solve() call"
    )
    print(
        "  build: NLP + Ipopt solver build of the warm-up solve (path.stats build_time, for the "
        "last NLP it used); warm-up: its wall time (robot loading, collision decomposition "
        "unless cached, every NLP build); solvers built: NLPs the warm-up built"
    )
    print(
        "  Ipopt calls / iter / Ipopt (all): every Ipopt call of a timed solve, the failed "
        "degradation steps' and the collision-avoidance re-solves' included"
    )
    print(
        "  pos, ori: verification metrics over all targets (pos: Pinocchio FK at the target "
        "times; ori: approach axis against the inward normal; judged only if "
        "verify.orientation_deg is set, it is not here); free max: largest error at the free "
        "targets; geometry: what the collision check used (mesh, or the config's capsule "
        "proxies when the meshes are not installed)"
    )
    print(
        "  constrained: targets of a tuple whose goals are closer together than d_sep = "
        "min_effector_distance + separation_margin (result.report.targets[i]['constrained'])"
    )
    print(
        "Note: the max/mean errors include the constrained targets, most of them on the small "
        "robots: verify.py widens such a target's tolerance by the shortfall (d_sep - gap) and "
        "requires only the two hands' errors together to stay within 2 x tolerance + "
        "shortfall; the tracking check holds the free targets alone to verify.position_mm."
    )
    print_footer(t_bench, m)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="timed runs per robot (default 3)")
    ap.add_argument(
        "--robots",
        default=",".join(ROBOTS),
        help=f"comma-separated robot names (default {','.join(ROBOTS)})",
    )
    ap.add_argument(
        "--cache-dir",
        type=Path,
        help="OPTGESTURE_CACHE_DIR (collision decompositions, compiled NLPs); default: a new "
        "temporary folder, so that the warm-up decomposes the collision meshes",
    )
    args = ap.parse_args(argv)
    with cache_folder(args.cache_dir, "optgesture-robots-bench-") as (cache, temporary):
        run(args, f"{cache} (temporary, removed)" if temporary else str(cache))
    return 0


if __name__ == "__main__":
    run_main(main)
