"""What the hands draw: the object's samples or a technique's strokes, and the hands' sides.

:func:`sample_object` samples the object in the spec's mode (the seed's ``points`` and
``outline`` baselines) or asks the spec's depiction technique (:mod:`optgesture.depiction`)
for its strokes, drawn on the :class:`~optgesture.depiction.Canvas` of :func:`canvas_of`.
"""

from __future__ import annotations

import logging

import numpy as np

from optgesture.depiction import STROKE_TECHNIQUES, Canvas, DepictionError, Strokes
from optgesture.errors import (
    MeshError,
    SpecError,
)
from optgesture.goals.tuples import valid_count_hint
from optgesture.legibility.stages import view_direction
from optgesture.pipeline.objects import keyframe_points
from optgesture.robot.model import Robot
from optgesture.robot.reach import arm_reach
from optgesture.shapes import (
    Samples,
    sample,
)
from optgesture.shapes.placed import PlacedObject
from optgesture.shapes.sampling import view_basis
from optgesture.shapes.symmetry import is_mirror_symmetric, sample_mirrored
from optgesture.spec import LoadedSpec

log = logging.getLogger(__name__)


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


def canvas_of(loaded: LoadedSpec, obj: PlacedObject, robot: Robot) -> Canvas:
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
    return Canvas(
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
        SpecError: on ``sampling.n`` (see :func:`canvas_of`) or on ``depiction.technique``
            (the technique cannot depict this object with these hands).

    """
    d = loaded.spec.depiction
    scene = canvas_of(loaded, obj, robot)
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
