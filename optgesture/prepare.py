"""The stages before the optimizer: robot, object, samples, goal tuples.

Each is a function of the spec and the previous stages' values. Errors in the spec's content
are re-raised as :class:`SpecError` naming the file and the YAML key, so ``optgesture
validate`` can run all of them without solving.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from optgesture.depiction import STROKE_TECHNIQUES, DepictionError, Scene, Strokes
from optgesture.errors import (
    MeshError,
    RobotConfigError,
    SpecError,
    UnknownNameError,
    UnreachableTargetsError,
)
from optgesture.goals import GoalSet, build_goalset
from optgesture.goals.goalset import GoalError
from optgesture.goals.tuples import valid_count_hint
from optgesture.legibility.stages import view_direction
from optgesture.robot.config import find_robot_config
from optgesture.robot.model import Robot, load_robot
from optgesture.robot.reach import arm_reach, unreachable
from optgesture.shapes import (
    PRIMITIVES,
    Samples,
    load_mesh,
    make_primitive,
    normalize,
    require_file,
    sample,
)
from optgesture.shapes.sampling import view_basis
from optgesture.shapes.symmetry import is_mirror_symmetric, sample_mirrored
from optgesture.spec import LoadedSpec
from optgesture.timing.speech import Speech, speech_from_spec

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlacedObject:
    """The traced object as placed in front of the robot.

    Attributes:
        source: ``primitive:<name>`` or the mesh file path.
        mesh: the normalized mesh (object frame, largest extent = size).
        size: largest extent [m].
        T_base_object: pose of the object in the robot's base frame (4x4).
        T_object_file: maps the mesh file's coordinates into the object frame (4x4).

    """

    source: str
    mesh: trimesh.Trimesh
    size: float
    T_base_object: np.ndarray
    T_object_file: np.ndarray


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


def mirror_plane(robot: Robot, obj: PlacedObject) -> tuple[np.ndarray, np.ndarray] | None:
    """The robot's sagittal plane in the object frame, if it is a plane of symmetry of both.

    Returns ``(point, unit normal)`` in the object frame when the robot has two hands, one on
    each side, and the placed object is mirror-symmetric about the plane; else None.
    """
    if robot.n_effectors != 2:
        return None
    sides = effector_sides(robot)
    if not sides[0] * sides[1] < 0:
        return None
    sag = robot.config.sagittal
    R, t = obj.T_base_object[:3, :3], obj.T_base_object[:3, 3]
    normal = R.T @ (np.asarray(sag.normal) / np.linalg.norm(sag.normal))
    point = R.T @ (np.asarray(sag.point) - t)
    if not is_mirror_symmetric(obj.mesh, point, normal):
        return None
    return point, normal


def speech_of(loaded: LoadedSpec) -> Speech | None:
    """The spec's speech timing (None without a keyword); errors name ``timing.*`` keys."""
    return speech_from_spec(loaded.spec.timing, loaded.source)


def sample_object(loaded: LoadedSpec, obj: PlacedObject, robot: Robot | None = None) -> Samples:
    """Sample the object in the spec's mode (outline: as seen from the view direction).

    With ``sampling.mirror: auto`` and an object that is symmetric about the robot's sagittal
    plane, the samples come in exact mirror pairs, so that the hands trace mirror images.
    Without a robot, the unset view direction is +x.
    """
    s = loaded.spec.sampling
    if loaded.spec.object.keyframes is not None and robot is not None:
        P = keyframe_points(loaded, robot).reshape(-1, 3)
        away = P - P.mean(axis=0)
        norm = np.linalg.norm(away, axis=1, keepdims=True)
        normals = np.where(norm > 1e-9, away / np.maximum(norm, 1e-12), [1.0, 0.0, 0.0])
        return Samples(P, normals, "surface")
    technique = loaded.spec.technique
    if technique in STROKE_TECHNIQUES and robot is not None:
        return depict(loaded, obj, robot).to_samples()
    mode = "outline" if technique == "outline" else "surface"
    if robot is not None:
        direction = view_direction(loaded, robot, obj)
    else:
        direction = np.asarray(s.view_direction or (1.0, 0.0, 0.0), float)
    view = obj.T_base_object[:3, :3].T @ direction  # into the object frame
    plane = None
    if robot is not None and s.mirror == "auto" and s.n % 2 == 0:
        plane = mirror_plane(robot, obj)
        if plane is not None and mode == "outline" and abs(view @ plane[1]) > 1e-6:
            plane = None  # the outline seen from an oblique viewer is not symmetric
    try:
        if plane is not None:
            log.debug("mirror-symmetric sampling about the sagittal plane")
            return sample_mirrored(
                obj.mesh, mode, s.n, s.seed, plane[0], plane[1], view_direction=view
            )
        return sample(obj.mesh, mode, s.n, s.seed, view_direction=view)
    except MeshError as exc:
        key = "sampling.view_direction" if mode == "outline" else "sampling"
        raise SpecError(loaded.source, key, str(exc)) from None


def scene_of(loaded: LoadedSpec, obj: PlacedObject, robot: Robot) -> Scene:
    """What a depiction technique draws from, in the object frame.

    The viewer looks from the view direction; the hands keep the optimization's separation
    (the minimum distance plus the margin); ``sampling.n`` targets are split evenly among the
    hands.

    Raises:
        SpecError: on ``sampling.n``: not a multiple of the hands, or fewer than 2 per hand.

    """
    n, count = robot.n_effectors, loaded.spec.sampling.n
    if count % n or count < 2 * n:
        hint = f"N={2 * n}" if count < 2 * n else valid_count_hint(count, n)
        raise SpecError(
            loaded.source,
            "sampling.n",
            f"{count} targets: use a multiple of {n} hands, >= {2 * n} ({hint})",
        )
    R, t = obj.T_base_object[:3, :3], obj.T_base_object[:3, 3]
    sag = robot.config.sagittal
    lateral = np.asarray(sag.normal, float) / np.linalg.norm(sag.normal)
    opt = loaded.spec.optimization
    view = R.T @ view_direction(loaded, robot, obj)
    up = view_basis(view, R.T @ np.array([0.0, 0.0, 1.0]))[1]  # seen from above: another axis
    return Scene(
        mesh=obj.mesh,
        view=view,
        up=up,
        sides=effector_sides(robot),
        lateral=R.T @ lateral,
        plane_offset=float((np.asarray(sag.point) - t) @ lateral),
        separation=opt.hand_distance(robot.config.min_effector_distance) + opt.separation_margin,
        knots=count // n,
        span=hands_span(robot),
    )


def hands_span(robot: Robot) -> float:
    """An upper bound on how far apart the hands can be [m]; inf for one hand.

    The shoulders' distance plus both arms' reach (:func:`~optgesture.robot.reach.arm_reach`).
    """
    if robot.n_effectors != 2:
        return float("inf")
    shoulders, reach = arm_reach(robot)
    return float(np.linalg.norm(shoulders[0] - shoulders[1]) + reach.sum())


def depict(loaded: LoadedSpec, obj: PlacedObject, robot: Robot) -> Strokes:
    """The hands' strokes of the spec's stroke technique (``trace``, ``enclose``, ``auto``).

    Raises:
        SpecError: on ``sampling.n`` (see :func:`scene_of`) or on ``depiction.technique``
            (the technique cannot depict this object with these hands).

    """
    d = loaded.spec.depiction
    scene = scene_of(loaded, obj, robot)
    try:
        strokes = STROKE_TECHNIQUES[loaded.spec.technique](scene, d.hands)
    except DepictionError as exc:
        raise SpecError(loaded.source, "depiction.technique", str(exc)) from None
    log.info("depiction: %s (%s)", strokes.technique, strokes.reason)
    return strokes


def uses_strokes(loaded: LoadedSpec) -> bool:
    """Whether the spec's technique draws strokes (their knots are the tuples, in order)."""
    s = loaded.spec
    return s.object.keyframes is None and s.technique in STROKE_TECHNIQUES


def effector_sides(robot: Robot) -> np.ndarray:
    """Signed distance of each hand (at rest) from the sagittal plane, along its normal [m]."""
    sag = robot.config.sagittal
    normal = np.asarray(sag.normal) / np.linalg.norm(sag.normal)
    return np.array([(T.translation - sag.point) @ normal for T in robot.frame_poses(robot.rest)])


def make_goals(loaded: LoadedSpec, robot: Robot, obj: PlacedObject, samples: Samples) -> GoalSet:
    """Group, order and orient the goals; check the knots and the arms' reach."""
    g, sag = loaded.spec.goals, robot.config.sagittal
    manual, order = g.tuples, g.order
    if uses_strokes(loaded) and (manual is not None or order != "auto"):
        technique = loaded.spec.technique
        key = "goals.tuples" if manual is not None else "goals.order"
        raise SpecError(
            loaded.source,
            key,
            f"depiction.technique {technique} draws its strokes in order, hand by hand; "
            "manual tuples and orders apply to the points and outline techniques",
        )
    if loaded.spec.object.keyframes is not None or uses_strokes(loaded):  # knots in order
        n = robot.n_effectors
        M = len(samples) // n
        manual, order = [[m * n + e for e in range(n)] for m in range(M)], list(range(M))
    opt = loaded.spec.optimization  # [m] how far apart the optimization keeps the hands:
    separation = opt.hand_distance(robot.config.min_effector_distance) + opt.separation_margin
    try:
        goals = build_goalset(
            samples,
            obj.T_base_object,
            robot.approach_axes,
            robot.n_effectors,
            effector_sides(robot),
            sag.point,
            sag.normal,
            grouping=g.grouping,
            manual_tuples=manual,
            order=order,
            separation=separation,
        )
    except GoalError as exc:
        msg = str(exc)
        if msg.startswith("manual"):
            key = "goals.tuples"
        elif msg.startswith("order"):
            key = "goals.order"
        elif "points cannot form" in msg:
            key = "sampling.n"
        elif msg.startswith("grouping"):
            key = "goals.grouping"
        else:
            key = "goals"
        raise SpecError(loaded.source, key, msg) from None
    if goals.n_tuples < 2:  # a stroke goes from one tuple to the next (keyframes: >= 2)
        n = robot.n_effectors
        raise SpecError(
            loaded.source,
            "sampling.n",
            f"{n} points make a single {n}-tuple: a stroke needs at least 2; use N >= {2 * n}",
        )
    K = loaded.spec.optimization.knots
    if K is not None and K < goals.n_tuples:
        raise SpecError(
            loaded.source,
            "optimization.knots",
            f"{K} knots cannot carry {goals.n_tuples} goal tuples; use at least {goals.n_tuples}",
        )
    far = unreachable(robot, goals.positions)
    if far:
        listed = ", ".join(
            f"{t['end_effector']} #{t['tuple']} ({t['excess'] * 100:.0f} cm too far)"
            for t in far[:5]
        )
        more = f" and {len(far) - 5} more" if len(far) > 5 else ""
        raise UnreachableTargetsError(
            loaded.source,
            "object.centre" if loaded.spec.object.centre else "object.size",
            f"{len(far)} of {goals.positions[:, :, 0].size} targets are out of the arms' reach: "
            f"{listed}{more}",
            far,
        )
    return goals
