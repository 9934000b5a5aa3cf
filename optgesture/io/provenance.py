"""The robot block of a trajectory file: written from a robot, resolved again on any machine.

A trajectory file names its robot portably, so that a copy on the robot's computer (another
install, another venv) still finds it, and a consumer with only the URDF can recompute the
hands:

- ``name``, and ``bundled``: a robot shipped with optgesture is found again by name
  (:func:`~optgesture.robot.config.find_robot_config`), wherever this install keeps its configs;
- ``config``: a user config's path relative to the trajectory file's folder (None for a
  bundled robot, or when the two share no folder); ``config_path``: its absolute path when
  written, a hint only; ``config_sha256``: the config text's sha256;
- ``urdf``: ``<source>:<path inside the source>`` (``example-robot-data:robots/...``,
  ``qibullet:pepper.urdf``, ``icub-models:...``; :mod:`optgesture.robot.sources`), or for a
  URDF of the user's a path relative to the trajectory file's folder; ``urdf_path``: its
  absolute path when written (a hint); ``urdf_sha256``: the URDF file's sha256;
- ``base_frame``, ``meshes``; ``locked``: every URDF joint outside the arms and the value
  it was held at [rad or m] (a list of configuration values for a joint of several);
- ``tools``: per end-effector ``name``, ``frame`` (the name used in ``end_effectors``),
  ``urdf_frame`` (the URDF link the tool is fixed to) and ``T_frame_tool`` (4x4: the tool
  point in that link's frame [m]). Talos' ``gripper_left_base_link:left_tool`` is no URDF
  frame: it is ``gripper_left_base_link`` and a 12 cm offset.

The hands are ``T_base_tool = T_world_base^-1 T_world_frame T_frame_tool`` with the arm joints
at ``positions`` and every other joint at ``locked``.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from optgesture.errors import OptGestureError
from optgesture.robot.config import find_robot_config
from optgesture.robot.sources import locate, split_source

if TYPE_CHECKING:
    from optgesture.robot.model import Robot

FILE_KEY = "file"
"""Key under which :func:`~optgesture.io.trajectory.read_trajectory` records the file a
document was read from (absolute; it is not written to files)."""


def sha256_file(path: str | Path) -> str:
    """The sha256 of a file's bytes (hex)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _relative(path: Path, folder: Path | None) -> str | None:
    """``path`` relative to ``folder`` (``..`` allowed), or None when there is none."""
    if folder is None:
        return None
    try:
        return Path(os.path.relpath(path.resolve(), folder.resolve())).as_posix()
    except ValueError:  # another drive
        return None


def is_bundled(robot: Robot) -> bool:
    """True when the robot's config is the one optgesture ships under its name."""
    try:
        return find_robot_config(robot.name).resolve() == robot.config_path.resolve()
    except OptGestureError:
        return False


def _locked(robot: Robot) -> dict[str, Any]:
    from optgesture.robot.model import locked_configuration  # here for start-up time: pinocchio

    full = robot.full_model
    q_ref = locked_configuration(robot.config, full)
    arm = set(robot.joint_names)
    out: dict[str, Any] = {}
    for j in range(1, full.njoints):
        name, jm = full.names[j], full.joints[j]
        if name in arm:
            continue
        q = q_ref[jm.idx_q : jm.idx_q + jm.nq]
        if jm.nq == 2 and jm.nv == 1:  # continuous: cos, sin
            out[name] = float(np.arctan2(q[1], q[0]))
        elif jm.nq == 1:
            out[name] = float(q[0])
        else:
            out[name] = [float(x) for x in q]
    return out


def _tools(robot: Robot) -> list[dict[str, Any]]:
    full = robot.full_model
    tools = []
    for ee in robot.config.end_effectors:
        frame = full.frames[full.getFrameId(ee.frame)]
        tool = full.frames[full.getFrameId(ee.tool_frame)]
        T_frame_tool = (
            frame.placement.actInv(tool.placement).homogeneous
            if tool.name != frame.name
            else np.eye(4)
        )
        tools.append(
            {
                "name": ee.name,
                "frame": ee.tool_frame,
                "urdf_frame": ee.frame,
                "T_frame_tool": T_frame_tool,
            }
        )
    return tools


def robot_block(robot: Robot, trajectory: str | Path | None = None) -> dict[str, Any]:
    """The robot block of a trajectory file (see the module's docstring).

    Args:
        robot: the robot the trajectory was made for.
        trajectory: the file it is written to (relative paths start from its folder); None
            writes no relative paths.

    """
    folder = Path(trajectory).parent if trajectory is not None else None
    bundled = is_bundled(robot)
    source, _ = split_source(robot.config.urdf)
    return {
        "name": robot.name,
        "bundled": bundled,
        "config": None if bundled else _relative(robot.config_path, folder),
        "config_path": str(robot.config_path),
        "config_sha256": sha256_file(robot.config_path),
        "urdf": robot.config.urdf if source else _relative(robot.urdf_path, folder),
        "urdf_path": str(robot.urdf_path),
        "urdf_sha256": sha256_file(robot.urdf_path),
        "base_frame": robot.config.base_frame,
        "meshes": robot.meshes,
        "locked": _locked(robot),
        "tools": _tools(robot),
    }


@dataclass
class Resolved:
    """What a trajectory document's robot block resolves to on this machine.

    Attributes:
        config: the robot config found, or None.
        urdf: the URDF found, or None.
        urdf_ref: the URDF as the file names it (a portable reference, or a path).
        urdf_matches: False when the URDF found differs from the one the trajectory was made
            with; None when it cannot be told (no URDF found, or no hash in the file).
        urdf_error: why no URDF was found ("" when one was).
        warnings: one-line messages: a config or URDF that differs or is missing.

    """

    config: Path | None = None
    urdf: Path | None = None
    urdf_ref: str = ""
    urdf_matches: bool | None = None
    urdf_error: str = ""
    warnings: list[str] = field(default_factory=list)


def _folder(doc: dict[str, Any]) -> Path | None:
    src = doc.get(FILE_KEY)
    return Path(src).parent if isinstance(src, str) and src else None


def _path(value: Any, folder: Path | None) -> Path | None:
    if not isinstance(value, str) or not value:
        return None
    p = Path(value).expanduser()
    if p.is_absolute() or folder is None:
        return p
    return Path(os.path.normpath(folder / p))  # "out/../robots": also when out/ is gone


def _find_config(info: dict[str, Any], folder: Path | None, out: Resolved) -> None:
    name = info.get("name")
    tried: list[Path] = []
    if info.get("bundled") and isinstance(name, str):
        try:
            tried.append(find_robot_config(name))
        except OptGestureError as exc:
            out.warnings.append(f"the bundled robot '{name}' is not in this install ({exc})")
    for key in ("config", "config_path"):
        p = _path(info.get(key), folder if key == "config" else None)
        if p is not None and p.is_file() and p not in tried:
            tried.append(p)
    if not tried:
        if not info.get("bundled"):
            where = info.get("config") or info.get("config_path")
            out.warnings.append(f"the robot config {where} is not found")
        return
    want = info.get("config_sha256")
    matching = [p for p in tried if want is None or sha256_file(p) == want]
    out.config = (matching or tried)[0]
    if not matching:
        out.warnings.append(
            f"the robot config {out.config} differs from the one the trajectory was made with "
            f"(sha256 {sha256_file(out.config)[:12]} here, {str(want)[:12]} in the file)"
        )


def _find_urdf(info: dict[str, Any], folder: Path | None, out: Resolved) -> None:
    ref = info.get("urdf")
    out.urdf_ref = ref if isinstance(ref, str) else str(info.get("urdf_path"))
    candidates: list[Path] = []
    if isinstance(ref, str) and split_source(ref)[0] is not None:
        try:
            candidates.append(locate(ref, None).path)
        except OptGestureError as exc:
            out.urdf_error = str(exc)
    else:
        candidates += filter(None, (_path(ref, folder), _path(info.get("urdf_path"), None)))
    found = [p for p in candidates if p.is_file()]
    if not found:
        out.urdf_error = out.urdf_error or f"the URDF {out.urdf_ref} is not found"
        out.warnings.append(out.urdf_error)
        return
    out.urdf = found[0]
    want = info.get("urdf_sha256")
    if want is None:
        return
    here = sha256_file(out.urdf)
    out.urdf_matches = here == want
    if not out.urdf_matches:
        out.warnings.append(
            f"the URDF {out.urdf_ref} installed here ({out.urdf}) differs from the one the "
            f"trajectory was made with (sha256 {here[:12]} here, {str(want)[:12]} in the file)"
        )


def resolve(doc: dict[str, Any]) -> Resolved:
    """Find a trajectory document's robot config and URDF on this machine.

    A bundled robot is found by name; a user config by its path relative to the trajectory
    file (when the document was read from one), then by the absolute path it had; a URDF by
    its portable reference. Each is compared with the sha256 the file holds.
    """
    info = doc.get("robot")
    out = Resolved()
    if not isinstance(info, dict):
        out.urdf_error = "the trajectory names no robot"
        out.warnings.append(out.urdf_error)
        return out
    folder = _folder(doc)
    _find_config(info, folder, out)
    _find_urdf(info, folder, out)
    return out
