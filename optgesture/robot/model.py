"""A robot: its Pinocchio model reduced to the arm joints, limits, and angle <-> q conversion.

Optimization variables are joint *angles* (one per degree of freedom). Pinocchio's
configuration vector ``q`` stores a continuous (unbounded revolute) joint as a cos/sin pair,
so ``nq != nv``; :meth:`Robot.q_from_angles` and :meth:`Robot.angles_from_q` convert.
"""

from __future__ import annotations

import functools
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from optgesture.errors import RobotConfigError
from optgesture.readonly import read_only
from optgesture.robot.config import (
    RobotConfig,
    find_robot_config,
    load_robot_config,
    resolve_urdf,
)
from optgesture.robot.limits import joint_limits, rest_posture
from optgesture.robot.placements import joint_placements
from optgesture.robot.validate import (
    check_chain,
    check_names,
)

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class Robot:
    """A robot reduced to its arm joints.

    Attributes:
        config: the validated robot config.
        config_path: the file the config came from.
        urdf_path: the URDF used.
        package_dirs: folders where its ``package://`` mesh URIs resolve.
        meshes: whether its mesh files are available; False: the config's capsule proxies
            stand in for them in collisions and playback.
        full_model: the Pinocchio model of the whole URDF.
        model: the model reduced to the arm joints (others locked).
        joint_names: arm joints in the order of the angle vector.
        continuous: per angle, True for a continuous (unbounded) joint.
        lower: lower joint limits [rad]; -inf for continuous joints.
        upper: upper joint limits [rad]; +inf for continuous joints.
        velocity_limits: [rad/s], after overrides and scaling.
        acceleration_limits: [rad/s^2], after overrides and scaling.
        effort_limits: [Nm or N], after the config's ``dynamics.effort_limits``; inf where
            neither gives a positive limit (such joints are reported unchecked).
        rest: rest posture as angles [rad].
        effector_frames: tool frame name per end-effector.
        effector_frame_ids: frame ids in ``model`` per end-effector.
        effector_joints: per end-effector, indices into the angle vector of its arm joints.
        approach_axes: (n, 3) approach axis of each tool, in its tool frame.
        base_frame_id: id in ``model`` of the base frame; goals are expressed in it.

    """

    config: RobotConfig
    config_path: Path
    urdf_path: Path
    package_dirs: tuple[str, ...]
    meshes: bool
    full_model: pin.Model
    model: pin.Model
    joint_names: tuple[str, ...]
    continuous: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    velocity_limits: np.ndarray
    acceleration_limits: np.ndarray
    effort_limits: np.ndarray
    rest: np.ndarray
    effector_frames: tuple[str, ...]
    effector_frame_ids: tuple[int, ...]
    effector_joints: tuple[np.ndarray, ...]
    approach_axes: np.ndarray
    base_frame_id: int

    def __post_init__(self) -> None:
        # one Robot serves every solve of the process (load_robot's cache): its arrays are
        # read-only, so an in-place change raises instead of changing every later solve
        read_only(self)

    @property
    def name(self) -> str:
        """The robot's name."""
        return self.config.name

    @property
    def nv(self) -> int:
        """Number of arm joint angles."""
        return len(self.joint_names)

    @property
    def n_effectors(self) -> int:
        """Number of end-effectors."""
        return len(self.effector_frames)

    @property
    def effector_names(self) -> tuple[str, ...]:
        """End-effector names, in tuple-column order."""
        return tuple(e.name for e in self.config.end_effectors)

    def q_from_angles(self, angles: np.ndarray) -> np.ndarray:
        """Pinocchio configuration of the reduced model from joint angles.

        Args:
            angles: (nv,) joint angles [rad or m].

        """
        q = np.empty(self.model.nq)
        for j in range(1, self.model.njoints):
            jm = self.model.joints[j]
            a = angles[jm.idx_v]
            if jm.nq == 2:
                q[jm.idx_q] = np.cos(a)
                q[jm.idx_q + 1] = np.sin(a)
            else:
                q[jm.idx_q] = a
        return q

    def configurations(self, angles: np.ndarray) -> np.ndarray:
        """(T, nq) configurations from (T, nv) joint angles: q_from_angles, vectorized."""
        angles = np.atleast_2d(np.asarray(angles, dtype=float))
        Q = np.empty((angles.shape[0], self.model.nq))
        for j in range(1, self.model.njoints):
            jm = self.model.joints[j]
            a = angles[:, jm.idx_v]
            if jm.nq == 2:
                Q[:, jm.idx_q], Q[:, jm.idx_q + 1] = np.cos(a), np.sin(a)
            else:
                Q[:, jm.idx_q] = a
        return Q

    def angles_from_q(self, q: np.ndarray) -> np.ndarray:
        """Joint angles from a configuration of the reduced model (inverse of q_from_angles)."""
        a = np.empty(self.model.nv)
        for j in range(1, self.model.njoints):
            jm = self.model.joints[j]
            if jm.nq == 2:
                a[jm.idx_v] = np.arctan2(q[jm.idx_q + 1], q[jm.idx_q])
            else:
                a[jm.idx_v] = q[jm.idx_q]
        return a

    def frame_poses(self, angles: np.ndarray) -> list[pin.SE3]:
        """World poses ``T_base_ee`` of the end-effector frames by Pinocchio (numeric)."""
        data = self.model.createData()
        pin.framesForwardKinematics(self.model, data, self.q_from_angles(angles))
        T_world_base = data.oMf[self.base_frame_id]
        return [T_world_base.actInv(data.oMf[f]) for f in self.effector_frame_ids]

    def effector_positions(self, angles: np.ndarray) -> np.ndarray:
        """(T, n, 3) tool-frame positions in the base frame, from (T, nv) angles [m].

        The joints are placed for all samples at once (:func:`joint_placements`, numpy); the
        base frame does not move with the arms. A 500 Hz check of an 11 s gesture (5500
        samples, PR2) takes ~21 ms, against ~40 ms sample by sample with Pinocchio.
        """
        model = self.model
        qs = self.configurations(angles)
        data = model.createData()
        pin.framesForwardKinematics(model, data, qs[0])
        T_bw = data.oMf[self.base_frame_id].inverse()
        frames = [model.frames[f] for f in self.effector_frame_ids]
        joints = [f.parentJoint for f in frames]
        R, p = joint_placements(model, qs)
        R, p = R[:, joints], p[:, joints]
        out = np.stack(
            [p[:, e] + R[:, e] @ f.placement.translation for e, f in enumerate(frames)], axis=1
        )
        return out @ T_bw.rotation.T + T_bw.translation

    def clip(self, angles: np.ndarray) -> np.ndarray:
        """Angles clipped into the joint limits."""
        return np.clip(angles, self.lower, self.upper)


def locked_configuration(cfg: RobotConfig, full: pin.Model) -> np.ndarray:
    """The configuration of the whole URDF model that the arms move in.

    Every joint outside the arms is held at its ``locked`` value [rad or m], or at Pinocchio's
    neutral configuration when the config does not list it.
    """
    q_ref = pin.neutral(full)
    for jn, value in cfg.locked.items():
        jm = full.joints[full.getJointId(jn)]
        if jm.nq == 2:
            q_ref[jm.idx_q : jm.idx_q + 2] = [np.cos(value), np.sin(value)]
        else:
            q_ref[jm.idx_q] = value
    return q_ref


def build_robot(cfg: RobotConfig, config_path: Path) -> Robot:
    """Build a :class:`Robot` from a validated config."""
    source = str(config_path)
    found = resolve_urdf(cfg, config_path)
    urdf = found.path
    try:
        full = pin.buildModelFromUrdf(str(urdf))
    except Exception as exc:  # noqa: BLE001 - Pinocchio raises plain RuntimeError/ValueError
        raise RobotConfigError(source, "urdf", f"cannot parse URDF {urdf}: {exc}") from None
    check_names(cfg, full, source)
    check_chain(cfg, full, source)
    for ee in cfg.end_effectors:  # tool points the URDF has no frame for
        if ee.tool_frame != ee.frame:
            parent = full.getFrameId(ee.frame)
            f = full.frames[parent]
            place = f.placement * pin.SE3(np.eye(3), np.asarray(ee.offset, float))
            full.addFrame(pin.Frame(ee.tool_frame, f.parentJoint, parent, place, pin.OP_FRAME))

    arm = {j for ee in cfg.end_effectors for j in ee.joints}
    q_ref = locked_configuration(cfg, full)
    lock = [full.getJointId(n) for n in full.names[1:] if n not in arm]
    model = pin.buildReducedModel(full, lock, q_ref) if lock else full.copy()

    names = tuple(model.names[1:])
    limits = joint_limits(cfg, model, source)
    rest = rest_posture(cfg, names, limits, source)
    lim = cfg.limits
    ee_joints = tuple(
        np.array([names.index(j) for j in ee.joints], dtype=int) for ee in cfg.end_effectors
    )
    robot = Robot(
        config=cfg,
        config_path=config_path,
        urdf_path=urdf,
        package_dirs=found.package_dirs,
        meshes=found.meshes,
        full_model=full,
        model=model,
        joint_names=names,
        continuous=limits.continuous,
        lower=limits.lower,
        upper=limits.upper,
        velocity_limits=limits.velocity * lim.velocity_scale,
        acceleration_limits=limits.acceleration * lim.acceleration_scale,
        effort_limits=limits.effort,
        rest=rest,
        effector_frames=tuple(ee.tool_frame for ee in cfg.end_effectors),
        effector_frame_ids=tuple(model.getFrameId(ee.tool_frame) for ee in cfg.end_effectors),
        effector_joints=ee_joints,
        approach_axes=np.array([ee.approach_axis for ee in cfg.end_effectors]),
        base_frame_id=model.getFrameId(cfg.base_frame),
    )
    log.debug("robot %s: %d arm joints (%s)", cfg.name, model.nv, ", ".join(names))
    return robot


def package_dirs(robot: Robot) -> list[str]:
    """Folders where ``package://`` mesh URIs of the robot's URDF are resolved."""
    return [str(robot.urdf_path.parent), *robot.package_dirs]


@functools.lru_cache(maxsize=16)
def _load_cached(path: str, mtime: float) -> Robot:
    p = Path(path)
    return build_robot(load_robot_config(p), p)


def load_robot(name_or_path: str | Path, relative_to: Path | None = None) -> Robot:
    """Load a robot by bundled name (``"pr2"``) or config path; cached per file version."""
    path = find_robot_config(name_or_path, relative_to).resolve()
    return _load_cached(str(path), path.stat().st_mtime)
