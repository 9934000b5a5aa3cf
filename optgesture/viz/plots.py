"""PNG plots of a trajectory document: 3D hand paths, the viewer's image plane, and all four.

(The joint curves: :mod:`optgesture.viz.joints`; the hands' speed and curvature:
:mod:`optgesture.viz.speed`; what they share: :mod:`optgesture.viz.figure`.)

Every function takes the document returned by :func:`optgesture.io.trajectory.read_trajectory`
and writes one PNG atomically (rendered to bytes first, then
:func:`optgesture.atomic.write_atomic`), so a failed plot never leaves a partial file.
Matplotlib is used through its object API with the Agg canvas only (no pyplot state, no
display).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.patches import PathPatch
from matplotlib.path import Path as MplPath
from numpy.typing import ArrayLike

from optgesture.robot.model import Robot
from optgesture.shapes.sampling import view_basis
from optgesture.viz.figure import DPI, HAND_COLORS, effectors, heading, new_figure, save_png
from optgesture.viz.joints import plot_joints
from optgesture.viz.objects import object_contour, object_silhouette, robot_of
from optgesture.viz.speed import plot_speed

MAX_SAMPLES = 400  # forward-kinematics samples per hand drawn in the path plots
PLOT_FILES = {
    "joints": "joints.png",
    "paths": "paths.png",
    "viewer": "viewer.png",
    "speed": "speed.png",
}


# --- data -----------------------------------------------------------------------------------


def _decimate(count: int, max_samples: int) -> np.ndarray:
    """Evenly spread sample indices, always including the first and the last."""
    k = max(2, min(count, int(max_samples)))
    return np.unique(np.linspace(0, count - 1, k).round().astype(int))


def effector_paths(
    doc: dict[str, Any], max_samples: int = MAX_SAMPLES, robot: Robot | None = None
) -> np.ndarray:
    """Tool positions along the trajectory by Pinocchio forward kinematics.

    Args:
        doc: trajectory document.
        max_samples: at most this many evenly spread samples (first and last included).
        robot: the trajectory's robot (default: :func:`robot_of`).

    Returns:
        (n_effectors, S, 3) tool positions in the base frame [m], in the document's
        end-effector order.

    """
    robot = robot or robot_of(doc)
    names = list(doc["joint_names"])
    columns = np.array([names.index(j) for j in robot.joint_names], dtype=int)
    rows = _decimate(len(doc["times"]), max_samples)
    effs = [robot.effector_names.index(e["name"]) for e in effectors(doc, robot)]
    out = np.empty((len(effs), len(rows), 3))
    for s, angles in enumerate(doc["positions"][np.ix_(rows, columns)]):
        poses = robot.frame_poses(angles)
        for k, e in enumerate(effs):
            out[k, s] = poses[e].translation
    return out


def _targets(doc: dict[str, Any], eff: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """A hand's targets in the order it reaches them.

    Returns:
        Positions (M, 3) [m], and per target whether verification reports it ``constrained``
        (relaxed because the hands may not come closer than the hand separation).

    """
    tg = sorted(eff.get("targets", []), key=lambda t: (t["time"], t.get("tuple", 0)))
    held = {
        t.get("tuple")
        for t in (doc.get("verification") or {}).get("targets", [])
        if t.get("constrained") and t.get("end_effector") == eff["name"]
    }
    pos = np.array([t["position"] for t in tg], dtype=float).reshape(-1, 3)
    return pos, np.array([t.get("tuple") in held for t in tg], dtype=bool)


Scene = list[tuple[str, str, np.ndarray, np.ndarray, np.ndarray]]


def _scene(doc: dict[str, Any], max_samples: int) -> Scene:
    """Per hand: name, colour, path (S, 3) [m], targets (M, 3) [m], constrained mask (M,)."""
    robot = robot_of(doc)
    paths = effector_paths(doc, max_samples, robot)
    return [
        (eff["name"], HAND_COLORS[k % len(HAND_COLORS)], p, *_targets(doc, eff))
        for k, (eff, p) in enumerate(zip(effectors(doc, robot), paths, strict=True))
    ]


def _view_direction(doc: dict[str, Any]) -> np.ndarray:
    """The spec's ``sampling.view_direction`` (base frame), default +x."""
    sampling = (doc.get("spec") or {}).get("sampling") or {}
    return np.asarray(sampling.get("view_direction", (1.0, 0.0, 0.0)), dtype=float)


def _object_centre(doc: dict[str, Any]) -> np.ndarray | None:
    T = (doc.get("object") or {}).get("T_base_object")
    return None if T is None else np.asarray(T, dtype=float)[:3, 3]


def project_to_viewer(
    points: ArrayLike,
    view_direction: ArrayLike,
    origin: ArrayLike = (0.0, 0.0, 0.0),
    up: Sequence[float] = (0.0, 0.0, 1.0),
) -> np.ndarray:
    """Orthographic projection onto the viewer's image plane.

    Args:
        points: (N, 3) points in the base frame [m].
        view_direction: vector from the object towards the viewer (normalized here).
        origin: point that maps to (0, 0) [m].
        up: world direction that appears "up" to the viewer.

    Returns:
        (N, 2) coordinates (right, up) as seen by the viewer [m].

    """
    basis = view_basis(view_direction, up)
    p = np.asarray(points, dtype=float).reshape(-1, 3) - np.asarray(origin, dtype=float)
    return p @ basis[:2].T


# --- rendering ------------------------------------------------------------------------------


def plot_paths(
    doc: dict[str, Any], path: str | Path, dpi: int = DPI, max_samples: int = MAX_SAMPLES
) -> Path:
    """3D tool paths over the trajectory against their targets, equal axis scaling.

    Triangles mark the start; hollow targets are ``constrained`` (relaxed by the hand
    separation, see verification).

    Returns:
        The written PNG's path.

    """
    return _draw_paths(doc, _scene(doc, max_samples), path, dpi)


def _draw_paths(doc: dict[str, Any], scene: Scene, path: str | Path, dpi: int) -> Path:
    fig = new_figure(8.0, 7.5)
    ax = fig.add_subplot(projection="3d")
    clouds = [np.zeros((0, 3))]
    for name, color, p, tg, held in scene:
        ax.plot(*p.T, color=color, lw=1.5, label=f"{name} path")
        ax.scatter(*p[0], color=color, marker="^", s=50, depthshade=False)
        face = np.where(held[:, None], (1.0, 1.0, 1.0, 0.0), to_rgba(color))
        style = {"edgecolors": color, "s": 30, "depthshade": False}
        ax.scatter(*tg.T, c=face, label=f"{name} targets" if len(tg) else None, **style)
        clouds += [p, tg]
    centre = _object_centre(doc)
    if centre is not None:
        ax.scatter(*centre, color="k", marker="+", s=80, label="object centre")
        clouds.append(centre[None])
    pts = np.vstack(clouds)
    mid = 0.5 * (pts.max(axis=0) + pts.min(axis=0))
    half = 0.55 * max(float(np.ptp(pts, axis=0).max()), 1e-3)  # a cube: equal axis scaling
    for a, m in zip("xyz", mid, strict=True):
        ax.set(**{f"{a}lim": (m - half, m + half), f"{a}label": f"{a} [m]"})
    ax.set_box_aspect((1.0, 1.0, 1.0))
    view = _view_direction(doc)
    ax.view_init(elev=20.0, azim=float(np.degrees(np.arctan2(view[1], view[0]))) - 35.0)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title(f"{heading(doc)}\ntool paths in the base frame (hollow: constrained)")
    return save_png(fig, path, dpi)


def plot_viewer(
    doc: dict[str, Any], path: str | Path, dpi: int = DPI, max_samples: int = MAX_SAMPLES
) -> Path:
    """The viewer's image plane: traced paths and targets over the object's projected shape.

    Coordinates are (right, up) as seen by the viewer, relative to the object centre (the
    base origin if the document has no object) [m]; the targets of each hand are joined
    (dashed) in the order the hand reaches them.

    Returns:
        The written PNG's path.

    """
    return _draw_viewer(doc, _scene(doc, max_samples), path, dpi)


def _filled(shape: Any, **style: Any) -> PathPatch:
    """A patch that fills a shapely polygon and leaves its holes (a ring's opening) empty."""
    rings = [np.asarray(shape.exterior.coords)] + [np.asarray(r.coords) for r in shape.interiors]
    codes = [
        np.r_[MplPath.MOVETO, np.full(len(r) - 2, MplPath.LINETO), MplPath.CLOSEPOLY] for r in rings
    ]
    return PathPatch(MplPath(np.vstack(rings), np.concatenate(codes)), lw=0, **style)


def _draw_viewer(doc: dict[str, Any], scene: Scene, path: str | Path, dpi: int) -> Path:
    view = _view_direction(doc)
    centre = _object_centre(doc)
    origin = np.zeros(3) if centre is None else centre
    fig = new_figure(8.0, 7.0)
    ax = fig.add_subplot()
    shape = object_silhouette(doc, view_basis(view), origin)
    if shape is not None:
        ax.add_patch(_filled(shape, color="0.85", zorder=0, label="object, projected"))
    for k, ring in enumerate(object_contour(doc, view_basis(view), origin)):
        label = "silhouette contour (judged against)" if k == 0 else None
        ax.plot(*ring.T, color="0.25", lw=1.0, ls=":", zorder=1, label=label)
    for name, color, p, tg, held in scene:
        xy = project_to_viewer(p, view, origin)
        ax.plot(*xy.T, color=color, lw=1.5, label=f"{name} path")
        ax.plot(*xy[0], color=color, marker="^", ms=8, ls="none")
        txy = project_to_viewer(tg, view, origin)
        label = f"{name} targets, in order" if len(tg) else None
        ax.plot(*txy.T, color=color, ls="--", lw=0.9, label=label)
        for mask, face in ((~held, color), (held, "none")):
            ax.plot(*txy[mask].T, ls="none", marker="o", ms=5, mfc=face, mec=color)
    if centre is not None:
        ax.plot(0.0, 0.0, "k+", ms=10, label="object centre")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.set(xlabel="right [m] (as seen by the viewer)", ylabel="up [m]")
    ax.legend(fontsize=8)
    vd = ", ".join(f"{v:.3g}" for v in view)
    title = f"{heading(doc)}\nseen by the viewer from [{vd}] (base frame); hollow: constrained"
    m = (doc.get("verification") or {}).get("metrics") or {}
    if "boundary_f" in m:
        title += (
            f"\nboundary F {m['boundary_f']:.2f} (precision {m['boundary_precision']:.2f}, "
            f"recall {m['boundary_recall']:.2f}); reads as {m['identified_as']} "
            f"(the object ranks {m['true_rank']})"
        )
    ax.set_title(title, fontsize=9)
    return save_png(fig, path, dpi)


def write_plots(doc: dict[str, Any], folder: str | Path, dpi: int = DPI) -> list[Path]:
    """Write ``joints.png``, ``paths.png``, ``viewer.png`` and ``speed.png`` into a folder.

    The folder is created if needed.

    Returns:
        The written paths, in that order.

    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    scene = _scene(doc, MAX_SAMPLES)  # forward kinematics once for both path plots
    return [
        plot_joints(doc, folder / PLOT_FILES["joints"], dpi),
        _draw_paths(doc, scene, folder / PLOT_FILES["paths"], dpi),
        _draw_viewer(doc, scene, folder / PLOT_FILES["viewer"], dpi),
        plot_speed(doc, folder / PLOT_FILES["speed"], dpi),
    ]
