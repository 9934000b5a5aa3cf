"""Legibility: the cost of the viewpoint search and of the image-plane term, same run.

On the reference problem (PR2 ball) and on the small ball at the midline (whose mirror
partners cannot both be reached, so where the hands give way matters), the full
``optgesture.solve`` (sampling, goals, solve, retiming, verification, metrics), median of
--repeats, with:

- base: ``object.rotation_deg: [0, 0, 0]`` (no search), ``legibility.weight: 0``;
- viewpoint: the search on (``rotation_deg`` unset);
- term: ``legibility.weight: 0.9``;
- both.

Printed: time, ratio to base, Ipopt iterations, the viewer-projected shape fidelity (lower is
better), the hands' visible fractions, and whether the gesture verified. Issue 5's target:
<= 1.5x on the reference problem.

    python benchmarks/legibility_bench.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import yaml

import optgesture
from optgesture.spec import spec_from_dict

ROOT = Path(__file__).resolve().parents[1]
VARIANTS = {
    "base": (False, 0.0),
    "viewpoint": (True, 0.0),
    "term": (False, 0.9),
    "both": (True, 0.9),
}


def solve(name: str, search: bool, weight: float):
    data = yaml.safe_load((ROOT / "problems" / f"{name}.yaml").read_text())
    if search:
        data["object"].pop("rotation_deg", None)
    else:
        data["object"]["rotation_deg"] = [0, 0, 0]
    data["legibility"] = {"weight": weight}
    data["degradation"] = {"enabled": False}
    return optgesture.solve(spec_from_dict(data, source=f"{name}.yaml", base_dir=ROOT / "problems"))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print("optgesture legibility benchmark")
    print(f"load average {os.getloadavg()[0]:.2f}; median of {args.repeats} runs")
    print(
        f"{'problem':15s} {'variant':10s} {'solve':>8s} {'ratio':>6s} {'iter':>5s} "
        f"{'fidelity':>9s} {'visible L/R':>12s}  verified"
    )
    for name in ("pr2_ball", "pr2_small_ball"):
        base = None
        for label, (search, weight) in VARIANTS.items():
            solve(name, search, weight)  # warm: the NLP is built once per structure
            times = []
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                r = solve(name, search, weight)
                times.append(time.perf_counter() - t0)
            t = statistics.median(times)
            base = t if base is None else base
            m = r.report.metrics
            print(
                f"{name:15s} {label:10s} {1e3 * t:8.1f} {t / base:6.2f} "
                f"{r.path.stats.total_iterations:5d} {m['fidelity']:9.4f} "
                f"{m['visible_left']:5.2f}/{m['visible_right']:<5.2f}  {r.verified}"
            )


if __name__ == "__main__":
    main()
