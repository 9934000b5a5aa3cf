"""How long the preparation and retraction arcs are, and how much of them crosses the object.

For each trajectory (a solved ``trajectory.json``, or a problem solved here with
``depiction.technique: trace``), per hand, from the trajectory's samples and forward kinematics
(not from the optimizer): the preparation's and the retraction's path length [m] against the
straight line between their ends (the ratio), against the stroke's length, and the share of
their length over the object's silhouette as the viewer sees it (``sampling.view_direction``,
orthographic, as ``optgesture view --plots`` draws it).

Usage::

    python benchmarks/phase_arcs.py problems/pr2_ball_trace.yaml problems/pepper_ball.yaml ...
    python benchmarks/phase_arcs.py OUT/trajectory.json ...

A problem is solved with ``depiction.technique: trace`` (and ``timing.phases`` on) into a
temporary folder; its wall time is printed too. Exit code 0 whatever the figures.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402
from shapely.geometry import LineString  # noqa: E402

from optgesture.shapes.sampling import view_basis  # noqa: E402
from optgesture.viz.objects import object_silhouette  # noqa: E402
from optgesture.viz.plots import effector_paths  # noqa: E402


def _length(p: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def arcs(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """Per hand: each phase's length [m], straight distance [m], ratio, share over the object."""
    times = np.asarray(doc["times"], float)
    start, end = doc["timing"]["stroke"]
    doc = dict(doc, positions=np.asarray(doc["positions"], float))
    paths = effector_paths(doc, max_samples=len(times))
    view = np.asarray(doc["spec"]["sampling"].get("view_direction", (1, 0, 0)), float)
    basis = view_basis(view)
    centre = np.asarray(doc["object"]["T_base_object"], float)[:3, 3]
    shape = object_silhouette(doc, basis, centre)
    rows = []
    for eff, p in zip(doc["end_effectors"], paths, strict=True):
        phase = {
            "preparation": p[times <= start + 1e-9],
            "stroke": p[(times >= start - 1e-9) & (times <= end + 1e-9)],
            "retraction": p[times >= end - 1e-9],
        }
        row: dict[str, Any] = {"hand": eff["name"]}
        stroke = _length(phase["stroke"])
        for name in ("preparation", "retraction"):
            q = phase[name]
            length, straight = _length(q), float(np.linalg.norm(q[-1] - q[0]))
            xy = (q - centre) @ basis[:2].T
            over = LineString(xy).intersection(shape).length if shape is not None else np.nan
            row[name] = {
                "length_m": length,
                "straight_m": straight,
                "ratio": length / max(straight, 1e-9),
                "of_stroke": length / max(stroke, 1e-9),
                "over_object": over / max(LineString(xy).length, 1e-9),
            }
        row["stroke_m"] = stroke
        rows.append(row)
    return rows


def _solve(problem: Path, folder: Path) -> tuple[dict[str, Any], float]:
    raw = yaml.safe_load(problem.read_text())
    raw["depiction"] = {**(raw.get("depiction") or {}), "technique": "trace"}
    timing = raw.get("timing") or {}
    timing.pop("phases", None)
    if timing:
        raw["timing"] = timing
    else:
        raw.pop("timing", None)
    copy = folder / f"{problem.stem}_trace.yaml"
    copy.write_text(yaml.safe_dump(raw))
    out = folder / problem.stem
    t0 = time.perf_counter()
    cmd = [sys.executable, "-m", "optgesture", "solve", str(copy), "-o", str(out)]
    subprocess.run(cmd, cwd=ROOT, check=False, capture_output=True)
    wall = time.perf_counter() - t0
    found = sorted(out.glob("trajectory*.json"))
    if not found:
        raise SystemExit(f"{problem}: the solve wrote no trajectory")
    return json.loads(found[0].read_text()), wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("inputs", nargs="+", type=Path, help="problems (.yaml) or trajectory.json")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for item in args.inputs:
            wall = None
            if item.suffix in (".yaml", ".yml"):
                doc, wall = _solve(item, Path(tmp))
            else:
                doc = json.loads(item.read_text())
            head = f"{doc['name']}: verified {doc['verified']}"
            if wall is not None:
                head += f", solved in {wall:.1f} s"
            print(head)
            for row in arcs(doc):
                for name in ("preparation", "retraction"):
                    r = row[name]
                    print(
                        f"  {row['hand']:>12} {name:<11} {r['length_m']:.3f} m, straight "
                        f"{r['straight_m']:.3f} m (x{r['ratio']:.2f}), {r['of_stroke']:.2f} of "
                        f"the stroke ({row['stroke_m']:.3f} m), {100 * r['over_object']:.0f}% "
                        "over the object"
                    )


if __name__ == "__main__":
    main()
