"""Robot configs (``*.yaml``): which URDF, which arms, rest posture, limits, gesture space.

A config names everything the pipeline needs that a URDF does not say: the end-effectors and
their arm joints, the tool's approach axis, a rest posture, acceleration limits (URDFs carry
none), and where in front of the robot gestures are performed. Every number is finite
(``.nan`` and ``.inf`` are refused at their key) and within a physical range: positions within
10 m of the base, joint values within 100 rad (or m), limits up to 1000 rad/s (rad/s^2).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

from optgesture.errors import MissingExtraError, RobotConfigError, UnknownNameError
from optgesture.robot.collision_config import CollisionConfig
from optgesture.robot.config_types import Distance, Effort, Joint, Length, Rate, StrictModel, Vec3
from optgesture.robot.sources import Located, locate
from optgesture.spec.load import read_yaml, validate_model

ROBOTS_DIR = Path(__file__).resolve().parents[1] / "data" / "robots"
"""The bundled robot configs (``optgesture/data/robots/``, shipped inside the package)."""


class EndEffectorConfig(StrictModel):
    """One end-effector (hand) and the arm that moves it.

    Attributes:
        name: short name used in specs and outputs ("left").
        frame: the URDF frame of the tool.
        joints: the arm joints that move it, from the shoulder outwards.
        approach_axis: unit axis in the tool frame that points into the traced surface.
        offset: where the tool point is in ``frame`` [m], when the URDF has no frame there
            (Talos: between the fingertips, 12 cm from the gripper's base frame).
        controller: the robot's joint trajectory controller for this arm's joints (PR2:
            ``r_arm_controller``); ``export --per-arm`` writes one goal per controller, named
            after it. Default: the end-effector's name.
        action: that controller's ``control_msgs/FollowJointTrajectory`` action. Default:
            ``/<controller>/follow_joint_trajectory``.

    """

    name: str
    frame: str
    joints: list[str] = Field(min_length=1)
    approach_axis: Vec3 = (1.0, 0.0, 0.0)
    offset: Vec3 = (0.0, 0.0, 0.0)
    controller: str | None = Field(default=None, pattern=r"^[A-Za-z0-9_.-]+$")
    action: str | None = Field(default=None, pattern=r"^/?[A-Za-z0-9_/~-]+$")

    @property
    def tool_frame(self) -> str:
        """The frame that traces: ``frame``, or a frame added at ``offset`` from it."""
        return self.frame if self.offset == (0.0, 0.0, 0.0) else f"{self.frame}:{self.name}_tool"

    @field_validator("approach_axis")
    @classmethod
    def _unit(cls, v: Vec3) -> Vec3:
        n = float(np.linalg.norm(v))
        if n < 1e-9:
            raise ValueError("approach_axis must be a non-zero vector")
        return (v[0] / n, v[1] / n, v[2] / n)


class LimitsConfig(StrictModel):
    """Velocity and acceleration limits of the arm joints.

    Attributes:
        velocity: per-joint overrides of the URDF velocity limits [rad/s].
        acceleration: per-joint acceleration limits [rad/s^2].
        default_acceleration: acceleration limit of joints not listed [rad/s^2].
        velocity_scale: factor applied to every velocity limit [0.01, 1].
        acceleration_scale: factor applied to every acceleration limit [0.01, 1].

    """

    velocity: dict[str, Rate] = {}
    acceleration: dict[str, Rate] = {}
    default_acceleration: Rate = 3.0
    velocity_scale: Annotated[float, Field(ge=0.01, le=1)] = 1.0
    acceleration_scale: Annotated[float, Field(ge=0.01, le=1)] = 1.0


class ComfortConfig(StrictModel):
    """The share of the hardware limits a gesture keeps within (the ``human`` timing profile).

    Attributes:
        velocity: of every joint's velocity limit, (0, 1].
        acceleration: of every joint's acceleration limit, (0, 1].

    """

    velocity: Annotated[float, Field(gt=0, le=1)] = 0.5
    acceleration: Annotated[float, Field(gt=0, le=1)] = 0.5


class DynamicsConfig(StrictModel):
    """What the arm motors must supply, for the effort check (:mod:`optgesture.robot.dynamics`).

    Attributes:
        gravity: what carries the arms' weight. ``motors``: the joint motors (their controller
            commands the gravity torques, as Baxter's does), so the full inverse dynamics
            ``RNEA(q, qd, qdd)`` is checked against the effort limits. ``counterbalanced``:
            a mechanism (the PR2's springs) carries it, so the motors supply only the inertial
            and Coriolis torques, ``RNEA(q, qd, qdd) - g(q)``.
        counterbalanced_joints: with ``gravity: motors``, the arm joints whose gravity torque
            a spring carries all the same (Baxter's shoulder pitch ``s1``): the motors supply
            the rest of theirs, ``RNEA - g`` at these joints.
        effort_limits: ``urdf`` (or ``{}``): the URDF's effort limits; or limits per arm joint
            [Nm] that replace the URDF's for the joints named (the others keep the URDF's). A
            joint without a positive limit is reported as unchecked.

    """

    gravity: Literal["motors", "counterbalanced"] = "motors"
    counterbalanced_joints: list[str] = []
    effort_limits: dict[str, Effort] = {}

    @field_validator("effort_limits", mode="before")
    @classmethod
    def _urdf(cls, v: object) -> object:
        if isinstance(v, str):
            if v != "urdf":
                raise ValueError("must be 'urdf' or a mapping of arm joints to effort limits [Nm]")
            return {}  # no replacement: the URDF's
        return v

    @model_validator(mode="after")
    def _joints_with_motors(self) -> DynamicsConfig:
        if self.gravity == "counterbalanced" and self.counterbalanced_joints:
            raise ValueError(
                "counterbalanced_joints apply with gravity: motors (with gravity: "
                "counterbalanced, every joint is)"
            )
        return self


class GestureSpaceConfig(StrictModel):
    """Where gestures are performed, in the robot's base frame.

    Attributes:
        centre: centre of the gesture space [m].
        size: default largest extent of a traced object [m].

    """

    centre: Vec3
    size: Length


class SagittalConfig(StrictModel):
    """The robot's plane of left/right symmetry, in the base frame.

    Attributes:
        point: a point on the plane [m].
        normal: the plane's normal, pointing to the robot's left.

    """

    point: Vec3 = (0.0, 0.0, 0.0)
    normal: Vec3 = (0.0, 1.0, 0.0)


class RobotConfig(StrictModel):
    """A robot config file.

    Attributes:
        name: robot name.
        urdf: a path (relative to the config file), or ``<source>:<path>`` inside an
            installed package: ``example-robot-data``, ``icub-models``, ``qibullet``
            (:mod:`optgesture.robot.sources`).
        base_frame: the frame gestures and goals are expressed in.
        end_effectors: the hands, in the order of tuple columns.
        locked: values of joints that are not part of any arm [rad or m]; others at neutral.
        rest: rest posture of the arm joints [rad]; joints not listed rest at 0 (clipped).
        limits: velocity and acceleration limits.
        comfort: the share of those limits the ``human`` timing profile keeps within.
        gesture_space: default placement and size of gestures.
        sagittal: the left/right symmetry plane.
        min_effector_distance: default minimum distance between end-effectors [m].
        collision: self-collision checking (safety margin, pairs to check).
        viewer: default viewer eye position, base frame [m]; default 1.5 m in front of the
            gesture space's centre, at its height.
        orientation_scale: factor on every spec's orientation weight for this robot: arms with
            fewer than 6 joints (Pepper's and NAO's have 5) cannot reach every orientation, so
            the orientation term is softer; the position term is what verification judges.
        dynamics: what carries the arms' weight, and the effort limits the joint torques are
            checked against.

    """

    name: str
    urdf: str
    base_frame: str
    end_effectors: list[EndEffectorConfig] = Field(min_length=1)
    locked: dict[str, Joint] = {}
    rest: dict[str, Joint] = {}
    limits: LimitsConfig = LimitsConfig()
    comfort: ComfortConfig = ComfortConfig()
    gesture_space: GestureSpaceConfig
    sagittal: SagittalConfig = SagittalConfig()
    min_effector_distance: Distance = 0.08
    collision: CollisionConfig = CollisionConfig()
    viewer: Vec3 | None = None
    orientation_scale: Annotated[float, Field(ge=0, le=100)] = 1.0
    dynamics: DynamicsConfig = DynamicsConfig()

    @field_validator("end_effectors")
    @classmethod
    def _unique(cls, effectors: list[EndEffectorConfig]) -> list[EndEffectorConfig]:
        names = [e.name for e in effectors]
        if len(set(names)) != len(names):
            raise ValueError(f"end-effector names must be unique, got {names}")
        joints = [j for e in effectors for j in e.joints]
        dup = sorted({j for j in joints if joints.count(j) > 1})
        if dup:
            raise ValueError(f"joints shared by several end-effectors: {dup}")
        return effectors


def resolve_urdf(cfg: RobotConfig, source: Path | None) -> Located:
    """Resolve the config's ``urdf`` entry (:mod:`optgesture.robot.sources`) to a file.

    Raises:
        RobotConfigError: the file does not exist, or its source package is not installed
            (the message names the install command).

    """
    where = str(source or "<robot>")
    try:
        found = locate(cfg.urdf, source.parent if source is not None else None)
    except MissingExtraError as exc:
        raise RobotConfigError(where, "urdf", str(exc)) from None
    if not found.path.is_file():
        raise RobotConfigError(where, "urdf", f"URDF not found: {found.path}")
    return found


def bundled_robots() -> list[str]:
    """Names of the robot configs shipped in the package (:data:`ROBOTS_DIR`)."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml"))


def find_robot_config(name_or_path: str | Path, relative_to: Path | None = None) -> Path:
    """Find a robot config by bundled name (``pr2``) or by path.

    Raises:
        UnknownNameError: neither a bundled name nor an existing file.

    """
    s = str(name_or_path)
    if s.endswith((".yaml", ".yml")) or "/" in s:
        p = Path(s).expanduser()
        if not p.is_absolute() and relative_to is not None:
            p = relative_to / p  # like mesh paths: relative to the spec's folder
        if p.is_file():
            return p
        raise RobotConfigError(str(p), "", "robot config file not found")
    p = ROBOTS_DIR / f"{s}.yaml"
    if p.is_file():
        return p
    raise UnknownNameError("robot", s, "bundled robots are", bundled_robots(), verb="")


def load_robot_config(path: str | Path) -> RobotConfig:
    """Read and validate a robot config file."""
    data = read_yaml(path, RobotConfigError)
    return validate_model(RobotConfig, data, str(path), RobotConfigError)
