"""Browser playback: one self-contained HTML page that animates the robot performing a gesture.

The page is meshcat's static export (three.js and the scene inlined, so it works offline),
animated through Pinocchio's ``MeshcatVisualizer`` with the robot's URDF meshes, capped in
triangles for display (:mod:`optgesture.viz.meshes`). It plays at once and loops. It shows
each hand's path (the stroke in the hand's colour, preparation and retraction faint), the
target points, the traced object as a faint wireframe, and the scene from the first viewer's
eye, looking at the object's centre (the other viewers are yellow spheres). meshcat's "Open
Controls" panel has play, pause and the time slider (Animations).

The scene is recorded in process (:mod:`optgesture.viz.scene`), so no meshcat server, socket
or port is involved.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from optgesture.atomic import write_atomic
from optgesture.collision.proxies import proxy_geometry
from optgesture.errors import OptGestureError
from optgesture.legibility.viewers import FRONT
from optgesture.robot.model import package_dirs
from optgesture.viz.meshes import display_mesh
from optgesture.viz.objects import object_mesh, robot_of

log = logging.getLogger(__name__)

FPS = 25.0
HAND_COLOURS = (0xE4572E, 0x2E86AB, 0x76B041, 0xF3A712)
MIN_FOV = 30.0  # [deg] the camera's narrowest vertical field of view
LOOP = float("inf")  # repetitions of the animation: it loops until the page is closed


def _meshcat() -> tuple[Any, Any, Any, Any]:
    # meshcat is imported here and after this guard only (viz.scene too): a missing meshcat (a
    # dependency) is a one-line error, not a traceback
    try:
        import meshcat
        import meshcat.geometry as mg
        from meshcat.animation import Animation
        from pinocchio.visualize import MeshcatVisualizer
    except ImportError as exc:  # pragma: no cover - meshcat is a dependency
        raise OptGestureError(f"playback needs meshcat ({exc}); pip install meshcat") from None
    return meshcat, mg, Animation, MeshcatVisualizer


def new_visualizer(title: str = "optgesture") -> Any:
    """A meshcat Visualizer that records its scene in process (no server)."""
    from optgesture.viz.scene import SceneRecorder  # meshcat's: after the guard, as below

    meshcat = _meshcat()[0]
    return meshcat.Visualizer(window=SceneRecorder(title))


def _display_visualizer(base: type, mg: Any) -> type:
    """Pinocchio's ``MeshcatVisualizer`` that sends each mesh file as a display mesh."""

    class DisplayVisualizer(base):  # type: ignore[misc, valid-type]
        def loadMeshFromFile(self, geometry_object: Any) -> Any:  # noqa: N802 (Pinocchio's)
            mesh = display_mesh(geometry_object)
            if mesh is None:
                return super().loadMeshFromFile(geometry_object)
            return mg.TriangularMeshGeometry(*mesh)

    return DisplayVisualizer


def _visual_model(robot: Any) -> tuple[pin.Model, pin.GeometryModel]:
    """The full URDF model and its visual geometry.

    The URDF's meshes, or the config's capsule proxies when they are not installed (Pepper).
    """
    model = robot.full_model
    if not robot.meshes:
        return model, proxy_geometry(robot, str(robot.config_path), model)
    geom = pin.buildGeomFromUrdf(
        model, str(robot.urdf_path), pin.GeometryType.VISUAL, package_dirs=package_dirs(robot)
    )
    return model, geom


def full_configurations(robot: Any, joint_names: list[str], angles: np.ndarray) -> np.ndarray:
    """(T, nq) configurations of the full URDF model: arm angles, locked joints, neutral rest.

    Args:
        robot: the robot.
        joint_names: names of the columns of ``angles``.
        angles: (T, nv) joint angles [rad].

    """
    full = robot.full_model
    q0 = pin.neutral(full)
    for jn, value in robot.config.locked.items():
        jm = full.joints[full.getJointId(jn)]
        if jm.nq == 2:
            q0[jm.idx_q : jm.idx_q + 2] = np.cos(value), np.sin(value)
        else:
            q0[jm.idx_q] = value
    Q = np.tile(q0, (angles.shape[0], 1))
    for k, jn in enumerate(joint_names):
        jm = full.joints[full.getJointId(jn)]
        if jm.nq == 2:
            Q[:, jm.idx_q], Q[:, jm.idx_q + 1] = np.cos(angles[:, k]), np.sin(angles[:, k])
        else:
            Q[:, jm.idx_q] = angles[:, k]
    return Q


def _world_from_base(robot: Any) -> np.ndarray:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.q_from_angles(robot.rest))
    return data.oMf[robot.base_frame_id].homogeneous


def _viewers(doc: dict[str, Any]) -> np.ndarray:
    """(V, 3) the audience's eyes, base frame [m]; the first is the camera.

    A trajectory file without an audience (written before it was recorded) gets the default
    viewer: in front of the object along ``sampling.view_direction``.
    """
    eyes = [v["position"] for v in (doc.get("audience") or {}).get("viewers") or []]
    if eyes:
        return np.asarray(eyes, float)
    centre = np.asarray(doc["object"]["T_base_object"], float)[:3, 3]
    view = np.asarray(doc["spec"]["sampling"]["view_direction"], float)
    reach = 0.5 * float(doc["object"]["size"]) + FRONT
    return (centre + reach * view / np.linalg.norm(view))[None]


def _add_markers(vis: Any, mg: Any, doc: dict[str, Any], T_wb: np.ndarray) -> None:
    """Targets, object wireframe, and the viewers other than the camera's."""
    R_wb, p_wb = T_wb[:3, :3], T_wb[:3, 3]
    size = float(doc["object"]["size"])
    radius = max(0.006, 0.025 * size)
    for e, ee in enumerate(doc["end_effectors"]):
        colour = HAND_COLOURS[e % len(HAND_COLOURS)]
        material = mg.MeshLambertMaterial(color=colour)
        for t in ee["targets"]:
            p = R_wb @ np.asarray(t["position"]) + p_wb
            node = vis["targets"][ee["name"]][f"t{t['tuple']:03d}"]
            node.set_object(mg.Sphere(radius), material)
            node.set_transform(_translation(p))
    T_world_object = T_wb @ np.asarray(doc["object"]["T_base_object"])
    mesh = object_mesh(doc)  # None (with a warning) if, e.g., the mesh file moved
    if mesh is not None:
        vis["object"].set_object(
            mg.TriangularMeshGeometry(mesh.vertices, mesh.faces),
            mg.MeshBasicMaterial(color=0x555555, wireframe=True, opacity=0.25, transparent=True),
        )
        vis["object"].set_transform(T_world_object)
    for i, eye in enumerate(_viewers(doc)[1:], start=1):
        vis["viewers"][f"v{i}"].set_object(mg.Sphere(0.06), mg.MeshLambertMaterial(color=0xF2C14E))
        vis["viewers"][f"v{i}"].set_transform(_translation(R_wb @ eye + p_wb))


def _add_paths(
    vis: Any, mg: Any, doc: dict[str, Any], robot: Any, angles: np.ndarray, frames: np.ndarray
) -> None:
    """Each hand's path as lines in the base frame: the stroke opaque, the rest faint.

    Args:
        vis: the visualizer.
        mg: ``meshcat.geometry``.
        doc: the trajectory document.
        robot: its robot.
        angles: (F, nv) joint angles at the animation frames, in ``doc["joint_names"]`` order.
        frames: (F,) their times [s].

    """
    names = list(doc["joint_names"])
    hands = robot.effector_positions(angles[:, [names.index(j) for j in robot.joint_names]])
    stroke = (doc.get("timing") or {}).get("stroke") or [frames[0], frames[-1]]
    inside = (frames >= stroke[0] - 1e-9) & (frames <= stroke[1] + 1e-9)
    vis["paths"].set_transform(_world_from_base(robot))
    for e, ee in enumerate(doc["end_effectors"]):
        colour = HAND_COLOURS[e % len(HAND_COLOURS)]
        path = hands[:, e]  # the file lists its hands in the robot's order; names only label
        node = vis["paths"][ee["name"]]
        faint = mg.LineBasicMaterial(color=colour, opacity=0.35, transparent=True)
        node["whole"].set_object(mg.Line(mg.PointsGeometry(path.T.astype(np.float32)), faint))
        if inside.sum() >= 2:
            line = mg.PointsGeometry(path[inside].T.astype(np.float32))
            node["stroke"].set_object(mg.Line(line, mg.LineBasicMaterial(color=colour)))


def _place_camera(vis: Any, target: np.ndarray, eye: np.ndarray, shown: np.ndarray) -> None:
    """Put the camera at ``eye``, looking at (and orbiting around) ``target`` (world) [m].

    Its vertical field of view is the narrowest (at most meshcat's 75 deg) that shows the
    ``shown`` (N, 3) points (world) [m], with a margin.

    meshcat's camera sits in ``/Cameras/default/rotated``, whose frame is y up (x, z, -y of
    the z-up scene); ``/Cameras/default`` stays at the origin, so the orbit controls' target
    (a point of the scene, :meth:`SceneRecorder.look_at`) and the camera's position are in
    the same frame.
    """
    axis = (target - eye) / np.linalg.norm(target - eye)
    rays = shown - eye
    cos = (rays @ axis) / np.maximum(np.linalg.norm(rays, axis=1), 1e-9)
    half = np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))).max()
    camera = vis["/Cameras/default/rotated/<object>"]
    camera.set_property("fov", float(np.clip(2.3 * half, MIN_FOV, 75.0)))
    x, y, z = (float(c) for c in eye)
    camera.set_property("position", [x, z, -y])
    vis.window.look_at(target)


def _translation(p: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _animation(vis: Any, viz: Any, Q: np.ndarray, fps: float) -> Any:
    """Meshcat animation clips of every moving visual, built in batch.

    meshcat's frame-by-frame API converts each matrix to a quaternion with an eigen
    decomposition (about 80 us each); here the placements of all frames are computed first and
    converted together. Only position and orientation are animated: each node's scale (the
    mesh scale) stays as ``viz.display`` set it.
    """
    from meshcat.animation import Animation, AnimationClip, AnimationTrack  # after the guard

    model, data = viz.model, viz.data
    gmodel, gdata = viz.visual_model, viz.visual_data
    n_geom = len(gmodel.geometryObjects)
    T = np.empty((len(Q), n_geom, 4, 4))
    for f, q in enumerate(Q):
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, gmodel, gdata)
        for g in range(n_geom):
            T[f, g] = gdata.oMg[g].homogeneous
    anim = Animation(default_framerate=fps)
    frames = list(range(len(Q)))
    for g, obj in enumerate(gmodel.geometryObjects):
        if np.allclose(T[:, g], T[0, g], atol=1e-9):
            continue  # does not move: its transform from viz.display holds
        quat = Rotation.from_matrix(T[:, g, :3, :3]).as_quat()  # x, y, z, w (three.js order)
        path = vis[viz.getViewerNodeName(obj, pin.GeometryType.VISUAL)].path
        anim.clips[path] = AnimationClip(
            tracks={
                "position": AnimationTrack("position", "vector3", frames, T[:, g, :3, 3].tolist()),
                "quaternion": AnimationTrack("quaternion", "quaternion", frames, quat.tolist()),
            },
            fps=fps,
        )
    return anim


def playback_html(doc: dict[str, Any], fps: float = FPS) -> str:
    """The playback page of a trajectory document (see ``optgesture.read_trajectory``).

    Args:
        doc: the trajectory document.
        fps: animation frames per second [Hz].

    Returns:
        The HTML text (self-contained).

    """
    _, mg, _, MeshcatVisualizer = _meshcat()
    robot = robot_of(doc)
    model, visual = _visual_model(robot)
    times = np.asarray(doc["times"], float)
    # frames evenly from start to end, at the rate nearest to fps that ends on the last sample
    count = max(2, int(np.ceil(times[-1] * fps)) + 1)
    frames = np.linspace(0.0, times[-1], count)
    fps = (count - 1) / times[-1] if times[-1] > 0 else fps
    angles = np.column_stack(
        [np.interp(frames, times, doc["positions"][:, j]) for j in range(doc["positions"].shape[1])]
    )
    Q = full_configurations(robot, list(doc["joint_names"]), angles)
    vis = new_visualizer(f"{doc.get('name', 'gesture')} - optgesture")
    viz = _display_visualizer(MeshcatVisualizer, mg)(model, pin.GeometryModel(), visual)
    viz.initViewer(viewer=vis)
    viz.loadViewerModel(rootNodeName="robot")
    T_wb = _world_from_base(robot)
    _add_markers(vis, mg, doc, T_wb)
    _add_paths(vis, mg, doc, robot, angles, frames)
    centre = (T_wb @ np.asarray(doc["object"]["T_base_object"]))[:3, 3]
    viz.display(Q[0])
    shown = np.array([m.translation for m in viz.visual_data.oMg])
    _place_camera(vis, centre, T_wb[:3, :3] @ _viewers(doc)[0] + T_wb[:3, 3], shown)
    vis.set_animation(_animation(vis, viz, Q, fps), play=True, repetitions=LOOP)
    html = vis.static_html()
    log.info("playback: %d frames, %.1f MB", len(frames), len(html) / 1e6)
    return html


def write_playback(doc: dict[str, Any], path: str | Path, fps: float = FPS) -> Path:
    """Write the playback page atomically (temp file, then rename)."""
    return write_atomic(path, playback_html(doc, fps))
