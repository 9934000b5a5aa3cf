"""The joint curves of a trajectory document as a PNG: positions, velocities, accelerations."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from optgesture.viz.figure import DPI, effectors, heading, new_figure, save_png
from optgesture.viz.objects import robot_of


def plot_joints(doc: dict[str, Any], path: str | Path, dpi: int = DPI) -> Path:
    """Joint positions, velocities and accelerations over time, one column per arm.

    Limits are dashed lines in the joint's colour (position limits of continuous joints are
    infinite and left out); target times are light vertical lines.

    Returns:
        The written PNG's path.

    """
    robot = robot_of(doc)
    names = list(doc["joint_names"])
    effs = effectors(doc, robot)
    arms = {e.name: e.joints for e in robot.config.end_effectors}
    groups = [(e["name"], [names.index(j) for j in arms[e["name"]]]) for e in effs]
    groups = groups or [("all", list(range(len(names))))]
    order = {n: i for i, n in enumerate(robot.joint_names)}
    vel, acc = robot.velocity_limits, robot.acceleration_limits
    rows = (  # document key, axis label, (lower, upper) limits in robot joint order
        ("positions", "position [rad]", (robot.lower, robot.upper)),
        ("velocities", "velocity [rad/s]", (-vel, vel)),
        ("accelerations", "acceleration [rad/s^2]", (-acc, acc)),
    )
    t = doc["times"]
    marks = sorted({tg["time"] for e in effs for tg in e.get("targets", [])})
    fig = new_figure(6.0 * len(groups), 9.0)
    axes = fig.subplots(3, len(groups), sharex=True, squeeze=False)
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.06, top=0.87, hspace=0.08, wspace=0.2)
    for c, (hand, cols) in enumerate(groups):
        for ax, (key, label, (lo, hi)) in zip(axes[:, c], rows, strict=True):
            if marks:
                ax.vlines(
                    marks, 0, 1, transform=ax.get_xaxis_transform(), colors="0.85", lw=0.8, zorder=0
                )
            levels, colors = [], []
            for k, j in enumerate(cols):
                color = f"C{k % 10}"
                short = names[j].removesuffix("_joint")
                ax.plot(t, doc[key][:, j], color=color, lw=1.3, label=short)
                i = order[names[j]]
                finite = [v for v in (lo[i], hi[i]) if np.isfinite(v)]
                levels += finite  # continuous joints have no (finite) position limits
                colors += [color] * len(finite)
            if levels:
                ax.hlines(levels, t[0], t[-1], colors=colors, linestyles="--", lw=0.8, alpha=0.6)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        axes[0, c].legend(
            title=f"{hand} arm",
            loc="lower center",
            bbox_to_anchor=(0.5, 1.0),
            ncol=4,
            fontsize=7,
            frameon=False,
        )
        axes[-1, c].set_xlabel("time [s]")
    fig.suptitle(f"{heading(doc)} (dashed: limits; grey: target times)")
    return save_png(fig, path, dpi)
