"""Time to write the playback page and the plots for the reference problem.

Target (issue 3): HTML + plots <= 3 s, HTML <= 15 MB. The baseline, measured in the same run,
is meshcat's standard route to the same page: its server subprocess, one ``viz.display`` per
animation frame through ``Animation.at_frame``, and the server's ``static_html``.

    python benchmarks/output_bench.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

import optgesture
from optgesture.viz import write_plots
from optgesture.viz.playback import FPS, _visual_model, full_configurations, write_playback

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "problems" / "pr2_ball.yaml"


def baseline_html(doc: dict) -> str:
    """meshcat's documented route: server, frame-by-frame display, static_html."""
    import meshcat
    from meshcat.animation import Animation
    from pinocchio.visualize import MeshcatVisualizer

    from optgesture.viz.objects import robot_of

    robot = robot_of(doc)
    model, visual = _visual_model(robot)
    times = doc["times"]
    frames = np.arange(0.0, times[-1] + 0.5 / FPS, 1.0 / FPS)
    angles = np.column_stack(
        [np.interp(frames, times, doc["positions"][:, j]) for j in range(doc["positions"].shape[1])]
    )
    Q = full_configurations(robot, list(doc["joint_names"]), angles)
    with contextlib.redirect_stdout(io.StringIO()):
        vis = meshcat.Visualizer()
    try:
        viz = MeshcatVisualizer(model, pin.GeometryModel(), visual)
        viz.initViewer(viewer=vis)
        viz.loadViewerModel(rootNodeName="robot")
        anim = Animation(default_framerate=FPS)
        real = viz.viewer
        for i, q in enumerate(Q):
            with anim.at_frame(vis, i) as frame:
                viz.viewer = frame
                viz.display(q)
        viz.viewer = real
        vis.set_animation(anim, play=False)
        return vis.static_html()
    finally:
        vis.window.server_proc.kill()


def timed(fn, repeats: int) -> tuple[float, object]:
    out, ts = None, []
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="optgesture-output-bench-"))
    result = optgesture.solve(SPEC)
    doc = optgesture.read_trajectory(optgesture.write_trajectory(result, folder / "t.json"))
    write_playback(doc, folder / "warm.html")  # imports, URDF meshes cached by the OS
    write_plots(doc, folder / "warm")

    t_html, page = timed(lambda: write_playback(doc, folder / "gesture.html"), args.repeats)
    t_plots, pngs = timed(lambda: write_plots(doc, folder), args.repeats)
    t_base, base = timed(lambda: baseline_html(doc), max(1, args.repeats // 2))
    size = page.stat().st_size / 1e6
    total = t_html + t_plots
    import subprocess
    import sys

    cold = []
    for _ in range(max(1, args.repeats // 2)):
        t = time.perf_counter()
        subprocess.run(
            [
                sys.executable,
                "-m",
                "optgesture",
                "view",
                str(folder / "t.json"),
                "-o",
                str(folder / "cold.html"),
                "--plots",
            ],
            check=True,
            capture_output=True,
        )
        cold.append(time.perf_counter() - t)

    cpu = next(
        (
            ln.split(":", 1)[1].strip()
            for ln in Path("/proc/cpuinfo").read_text().splitlines()
            if ln.startswith("model name")
        ),
        platform.processor(),
    )
    print("optgesture output benchmark (problems/pr2_ball.yaml)")
    print(
        f"machine: {cpu}, {os.cpu_count()} cores; python {platform.python_version()}; "
        f"load average {os.getloadavg()[0]:.2f}"
    )
    print(
        f"trajectory: {doc['times'][-1]:.2f} s, {len(doc['times'])} samples; "
        f"{args.repeats} runs per figure (median)"
    )
    print(f"  playback HTML      {1e3 * t_html:8.1f} ms   {size:.1f} MB")
    print(f"  plots ({len(pngs)} PNG)      {1e3 * t_plots:8.1f} ms")
    print(
        f"  baseline HTML      {1e3 * t_base:8.1f} ms   {len(base) / 1e6:.1f} MB "
        "(meshcat server + frame-by-frame display)"
    )
    print(f"  ratio HTML / baseline: {t_html / t_base:.2f}")
    print(
        f"  cold process: optgesture view --plots {statistics.median(cold):.2f} s "
        "(Python start and imports included)"
    )
    print(f"target HTML + plots <= 3 s: {total:.2f} s {'PASS' if total <= 3 else 'MISS'}")
    print(f"target HTML <= 15 MB: {size:.1f} MB {'PASS' if size <= 15 else 'MISS'}")


if __name__ == "__main__":
    main()
