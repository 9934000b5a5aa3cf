"""The scene's first stages: the robot, the object placed in front of it, the speech timing.

Each is a function of the spec (and the stages before). Errors in the spec's content are
re-raised as :class:`~optgesture.errors.SpecError` naming the file and the YAML key.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from optgesture.errors import (
    MeshError,
    RobotConfigError,
    SpecError,
    UnknownNameError,
)
from optgesture.robot.config import find_robot_config
from optgesture.robot.model import Robot, load_robot
from optgesture.shapes import (
    PRIMITIVES,
    load_mesh,
    make_primitive,
    normalize,
    require_file,
)
from optgesture.shapes.placed import PlacedObject
from optgesture.spec import LoadedSpec
from optgesture.timing.speech import Speech, speech_from_spec


def resolve_robot(loaded: LoadedSpec) -> Robot:
    """The spec's robot; unknown names and missing config files are SpecErrors on ``robot``."""
    return load_robot(robot_config_path(loaded))


def robot_config_path(loaded: LoadedSpec) -> Path:
    """The spec's robot config file (nothing is loaded).

    Raises:
        SpecError: on ``robot``: an unknown name (the bundled ones are listed) or a missing
            config file.

    """
    try:
        return find_robot_config(loaded.spec.robot, loaded.base_dir)
    except UnknownNameError as exc:
        raise SpecError(loaded.source, "robot", str(exc)) from None
    except RobotConfigError as exc:
        raise SpecError(
            loaded.source, "robot", f"robot config file not found: {exc.source}"
        ) from None


def check_files(loaded: LoadedSpec) -> None:
    """Check that the robot and the mesh the spec names exist, without loading them.

    A sweep checks every problem so, before any runs (:func:`robot_config_path`).

    Raises:
        SpecError: on ``robot`` or ``object.mesh``.

    """
    robot_config_path(loaded)
    if loaded.spec.object.mesh is not None:
        try:
            require_file(mesh_path(loaded))
        except MeshError as exc:
            raise SpecError(loaded.source, "object.mesh", str(exc)) from None


def mesh_path(loaded: LoadedSpec) -> Path:
    """The spec's ``object.mesh`` file; a relative path starts from the spec's folder."""
    path = Path(loaded.spec.object.mesh or "").expanduser()
    return path if path.is_absolute() else loaded.base_dir / path


def keyframe_points(loaded: LoadedSpec, robot: Robot) -> np.ndarray:
    """(M, n, 3) keyframe positions relative to the centre [m], scaled to ``object.size``.

    Raises:
        SpecError: a keyframe without one position per hand (``object.keyframes[i]``).

    """
    o = loaded.spec.object
    n = robot.n_effectors
    for i, kf in enumerate(o.keyframes or []):
        if len(kf) != n:
            raise SpecError(
                loaded.source,
                f"object.keyframes[{i}]",
                f"{len(kf)} positions; robot {robot.name} has {n} hands "
                f"({', '.join(robot.effector_names)}): one position each",
            )
    P = np.asarray(o.keyframes, float)
    extent = float(np.ptp(P.reshape(-1, 3), axis=0).max())
    if o.size is not None and extent > 0:
        P = P * (o.size / extent)
    return P


def _keyframe_object(loaded: LoadedSpec, robot: Robot) -> PlacedObject:
    """A use gesture: the keyframes, and their convex hull as the object's stand-in shape."""
    P = keyframe_points(loaded, robot).reshape(-1, 3)
    centred = P - P.mean(axis=0)
    solid = len(P) >= 4 and np.linalg.svd(centred, compute_uv=False)[-1] > 1e-6
    mesh = trimesh.convex.convex_hull(P) if solid else None  # flat keyframes: a ball stands in
    if mesh is None:
        mesh = trimesh.creation.icosphere(1, radius=max(np.ptp(P, axis=0).max(), 0.02) / 2)
        mesh.apply_translation(P.mean(axis=0))
    T = np.eye(4)
    o = loaded.spec.object
    T[:3, 3] = o.centre if o.centre is not None else robot.config.gesture_space.centre
    size = float(max(np.ptp(P, axis=0).max(), 1e-3))
    return PlacedObject("keyframes", mesh, size, T, np.eye(4))


def place_object(loaded: LoadedSpec, robot: Robot) -> PlacedObject:
    """Build or load the object, normalize its size and place it in the gesture space."""
    o = loaded.spec.object
    if o.keyframes is not None:
        return _keyframe_object(loaded, robot)
    src, key = loaded.source, "object"
    try:
        if o.primitive is not None:
            key = "object.primitive" if o.primitive not in PRIMITIVES else "object.params"
            raw, source = make_primitive(o.primitive, o.params), f"primitive:{o.primitive}"
        else:
            key = "object.mesh"
            path = mesh_path(loaded)
            raw, source = load_mesh(path), str(path)
        if o.simplify == "hull":
            raw = raw.convex_hull
        elif o.simplify == "box":
            box = trimesh.creation.box(extents=raw.extents)
            raw = box.apply_translation(raw.bounds.mean(axis=0))
        size = o.size or robot.config.gesture_space.size
        key = "object.size"
        mesh, T_obj_file = normalize(raw, size)
    except UnknownNameError as exc:
        msg = str(exc)
        if exc.kind != "primitive":
            key = "object.params"
            if not exc.valid:
                msg = f"primitive '{o.primitive}' takes no parameters (got '{exc.name}')"
        raise SpecError(src, key, msg) from None
    except MeshError as exc:
        raise SpecError(src, key, str(exc)) from None
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler(
        "xyz", o.rotation_deg or (0.0, 0.0, 0.0), degrees=True
    ).as_matrix()
    T[:3, 3] = o.centre if o.centre is not None else robot.config.gesture_space.centre
    return PlacedObject(source, mesh, float(size), T, T_obj_file)


def speech_of(loaded: LoadedSpec) -> Speech | None:
    """The spec's speech timing (None without a keyword); errors name ``timing.*`` keys."""
    return speech_from_spec(loaded.spec.timing, loaded.source)
