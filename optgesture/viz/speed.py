"""The speed plot of a trajectory document: hand speed and path curvature over time, per hand.

The hands come from forward kinematics of the document's samples, their speed and curvature
as :mod:`optgesture.timing.motion` measures them (the figures in ``verification.metrics``
are taken over the stroke at 200 Hz, the plot shows the document's own samples). The
preparation and the retraction are shaded, the stroke's start and end are marked, and a
hand's line is thin where it does not draw (a stroke technique's idle hand).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from optgesture.legibility.drawn import drawn_mask
from optgesture.timing.motion import REST_SPEED, hand_kinematics
from optgesture.viz.figure import DPI, HAND_COLORS, effectors, heading, new_figure, save_png
from optgesture.viz.objects import robot_of


def hand_speeds(doc: dict[str, Any]) -> tuple[list[str], np.ndarray, np.ndarray, np.ndarray]:
    """The document's hands' speed and curvature at its samples.

    Returns:
        The hands' names, ``speed`` (T, n) [m/s], ``curvature`` (T, n) [1/m] (NaN where the
        hand moves slower than :data:`~optgesture.timing.motion.REST_SPEED` of its peak
        speed where it draws, as the power law leaves out), and whether each hand draws at
        each sample (T, n).

    """
    robot = robot_of(doc)
    names = list(doc["joint_names"])
    angles = np.asarray(doc["positions"])[:, [names.index(j) for j in robot.joint_names]]
    effs = effectors(doc, robot)
    cols = [robot.effector_names.index(e["name"]) for e in effs]
    t = np.asarray(doc["times"], float)
    hands = robot.effector_positions(angles)[:, cols]
    speed, curvature = hand_kinematics(t, hands)
    drawing = np.ones(speed.shape, bool)
    targets = [g for e in effs for g in e.get("targets", [])]
    tuples = sorted({g["tuple"] for g in targets if "tuple" in g})
    # the targets' times and drawing flags, per tuple (as the trajectory file has them)
    if tuples and all("tuple" in g and "time" in g for g in targets):
        times = np.zeros(len(tuples))
        flags = np.ones((len(tuples), len(effs)), bool)
        row = {m: i for i, m in enumerate(tuples)}
        for k, e in enumerate(effs):
            for g in e.get("targets", []):
                times[row[g["tuple"]]] = g["time"]
                flags[row[g["tuple"]], k] = g.get("drawing", True)
        drawing = drawn_mask(t, times, flags)
        stroke = (doc.get("timing") or {}).get("stroke")
        if stroke is not None:  # the way in and out draw nothing
            drawing &= ((t >= stroke[0] - 1e-9) & (t <= stroke[1] + 1e-9))[:, None]
    # at rest as the metrics take it: below REST_SPEED of the hand's peak where it draws
    peak = np.where(drawing.any(axis=0), np.where(drawing, speed, 0.0).max(axis=0), speed.max(0))
    slow = speed < REST_SPEED * peak
    curvature = np.where(slow | ~np.isfinite(curvature), np.nan, curvature)
    return [e["name"] for e in effs], speed, curvature, drawing


def plot_speed(doc: dict[str, Any], path: str | Path, dpi: int = DPI) -> Path:
    """Hand speed (top) and path curvature (bottom, log scale) over time, one line per hand.

    Grey bands: the preparation and the retraction; dashed lines: the stroke's start and end;
    thin line: the hand does not draw there. The title gives the stroke's figures of
    ``verification.metrics`` (SPARC, speed peaks, power-law exponent and r: the worst hand's).

    Returns:
        The written PNG's path.

    """
    names, speed, curvature, drawing = hand_speeds(doc)
    t = np.asarray(doc["times"], float)
    fig = new_figure(9.0, 6.5)
    top, bottom = fig.subplots(2, 1, sharex=True)
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.09, top=0.86, hspace=0.08)
    stroke = (doc.get("timing") or {}).get("stroke")
    for ax in (top, bottom):
        if stroke is not None:
            for a, b in ((t[0], stroke[0]), (stroke[1], t[-1])):
                ax.axvspan(a, b, color="0.92", zorder=0)
            ax.axvline(stroke[0], color="0.4", ls="--", lw=0.9)
            ax.axvline(stroke[1], color="0.4", ls="--", lw=0.9)
        ax.grid(alpha=0.3)
    for k, name in enumerate(names):
        color = HAND_COLORS[k % len(HAND_COLORS)]
        drawn = drawing[:, k]
        for ax, y in ((top, speed[:, k]), (bottom, curvature[:, k])):
            ax.plot(t, np.where(drawn, y, np.nan), color=color, lw=1.6, label=f"{name} hand")
            ax.plot(t, np.where(drawn, np.nan, y), color=color, lw=0.7, alpha=0.8)
    top.set_ylabel("hand speed [m/s]")
    bottom.set_ylabel("path curvature [1/m]")
    if np.isfinite(curvature).any():
        bottom.set_yscale("log")
    bottom.set_xlabel("time [s]")
    top.legend(fontsize=8, loc="upper right")
    m = (doc.get("verification") or {}).get("metrics") or {}
    title = f"{heading(doc)}\nhand speed and curvature (grey: preparation, retraction)"
    if m.get("stroke_sparc") is not None:
        exponent, r = m.get("power_law_exponent"), m.get("power_law_r")
        law = (
            f"power law {exponent:+.2f} (r {r:+.2f})"
            if exponent is not None and math.isfinite(exponent)
            else "power law not fitted"
        )
        title += (
            f"\nstroke: SPARC {m['stroke_sparc']:.2f}, {m['stroke_speed_peaks']} speed peaks, "
            f"{law} (worst hand; humans -0.33)"
        )
    fig.suptitle(title, fontsize=10)
    return save_png(fig, path, dpi)
