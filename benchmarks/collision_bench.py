"""Collision avoidance: the joint planner with and without collision constraints, side by side.

For the reference problem and the crossing problems (problems where ignoring collisions makes
the arms interpenetrate or sink into the body), in one run: the optimizer's solve time (the
first solve plus the collision re-solves; median of --repeats), Ipopt iterations, the minimum
arm-arm and arm-body distances on the original meshes, tracking error at the free targets,
the duration, and whether the gesture verified; then the time of the collision check of a 3 s
trajectory at 100 Hz over all pairs, on hulls and on meshes. Issue 4's targets: constraints
add <= 2x to the reference solve time; the check of a 3 s trajectory at 100 Hz <= 100 ms.

    python benchmarks/collision_bench.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import yaml

import optgesture
from optgesture.collision import check_trajectory
from optgesture.collision.check import subsample
from optgesture.spec import spec_from_dict

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ["pr2_ball", "pr2_box_outline", "pr2_small_ball", "pr2_torus", "pr2_box_close"]


def solve(name: str, avoid: bool, planner: str = "joint"):
    data = yaml.safe_load((ROOT / "problems" / f"{name}.yaml").read_text())
    data.setdefault("optimization", {}).update(avoid_collisions=avoid, planner=planner)
    data["degradation"] = {"enabled": False}  # the planners as they are
    return optgesture.solve(spec_from_dict(data, source=f"{name}.yaml", base_dir=ROOT))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    print("optgesture collision benchmark")
    print(f"load average {os.getloadavg()[0]:.2f}; median of {args.repeats} runs")
    head = f"{'problem':17s} {'planner':9s} {'solve':>8s} {'iter':>5s} {'re-solves':>9s} "
    head += f"{'arm-arm':>9s} {'arm-body':>9s} {'free max':>9s} {'T':>6s}  verified"
    print(head)
    units = f"{'[ms]':>8s} {'':5s} {'':9s} {'[mm]':>9s} {'[mm]':>9s} {'[mm]':>9s} {'[s]':>6s}"
    print(f"{'':17s} {'':9s} {units}")
    ratios = {}
    ref = None
    for name in PROBLEMS:
        times = {}
        for avoid, planner in ((False, "joint"), (True, "joint"), (True, "sequential")):
            label = planner if avoid else "unaware"
            try:
                runs = [solve(name, avoid, planner) for _ in range(args.repeats)]
            except optgesture.SolveError as exc:
                print(f"{name:17s} {label:10s} failed: {exc}")
                times[(avoid, planner)] = float("nan")
                continue
            r = runs[-1]
            t = statistics.median(x.path.stats.total_solve_time for x in runs)
            times[(avoid, planner)] = t
            mesh = check_trajectory(r.robot, r.timed.times, r.timed.positions, level="mesh")
            m = r.report.metrics
            err = sum(x["position_error_mm"] for x in r.report.targets)
            print(
                f"{name:17s} {label:10s} {1e3 * t:8.1f} {r.path.stats.total_iterations:5d} "
                f"{r.path.stats.to_dict().get('collision_iterations', 0):9d} "
                f"{1e3 * mesh.minima['arm-arm'].distance:9.1f} "
                f"{1e3 * mesh.minima['arm-body'].distance:9.1f} "
                f"{m['position_error_max_free_mm']:9.3f} {r.timed.duration:6.2f}  {r.verified}"
                f"  (sum of target errors {err:.1f} mm)"
            )
            if name == "pr2_ball" and avoid and planner == "joint":
                ref = r
        ratios[name] = times[(True, "joint")] / times[(False, "joint")]
    print("solve time joint / unaware: " + ", ".join(f"{k} {v:.2f}x" for k, v in ratios.items()))
    # the collision check of 3 s at 100 Hz over all active pairs
    t3 = ref.timed.times <= 3.0
    times, angles = subsample(ref.timed.times[t3], ref.timed.positions[t3], 100.0)
    print(f"check input: {len(times)} samples over {times[-1] - times[0]:.2f} s")
    for level in ("hull", "mesh"):
        ts = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            check_trajectory(ref.robot, times, angles, rate=100.0, level=level)
            ts.append(time.perf_counter() - t0)
        print(
            f"collision check, 3 s of pr2_ball at 100 Hz, all active pairs, {level}: "
            f"{1e3 * statistics.median(ts):.1f} ms"
        )
    print(
        f"target: constraints add <= 2x to the reference solve: {ratios['pr2_ball']:.2f}x "
        f"{'PASS' if ratios['pr2_ball'] <= 2 else 'MISS'}"
    )


if __name__ == "__main__":
    main()
