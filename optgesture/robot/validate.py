"""Checks of a robot config against its URDF model: names exist, arms are chains."""

from __future__ import annotations

import pinocchio as pin

from optgesture.errors import RobotConfigError, UnknownNameError
from optgesture.robot.config import RobotConfig

REVOLUTE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
CONTINUOUS = {
    "JointModelRUBX",
    "JointModelRUBY",
    "JointModelRUBZ",
    "JointModelRevoluteUnboundedUnaligned",
}
PRISMATIC = {"JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"}


def check_names(cfg: RobotConfig, model: pin.Model, source: str) -> None:
    """Every frame and joint the config names exists (the error lists the valid ones).

    Raises:
        RobotConfigError: naming the config file and the key.

    """
    joints = [n for n in model.names[1:]]
    frames = [f.name for f in model.frames]
    where = f"robot {cfg.name}"
    if not model.existFrame(cfg.base_frame):
        raise RobotConfigError(
            source, "base_frame", str(UnknownNameError("frame", cfg.base_frame, where, frames))
        )
    for i, ee in enumerate(cfg.end_effectors):
        if not model.existFrame(ee.frame):
            raise RobotConfigError(
                source,
                f"end_effectors[{i}].frame",
                str(UnknownNameError("frame", ee.frame, where, frames)),
            )
        for k, jn in enumerate(ee.joints):
            if jn not in joints:
                raise RobotConfigError(
                    source,
                    f"end_effectors[{i}].joints[{k}]",
                    str(UnknownNameError("joint", jn, where, joints)),
                )
    for key in ("locked", "rest"):
        for jn in getattr(cfg, key):
            if jn not in joints:
                raise RobotConfigError(
                    source, f"{key}.{jn}", str(UnknownNameError("joint", jn, where, joints))
                )
    for key in ("velocity", "acceleration"):
        for jn in getattr(cfg.limits, key):
            if jn not in joints:
                raise RobotConfigError(
                    source,
                    f"limits.{key}.{jn}",
                    str(UnknownNameError("joint", jn, where, joints)),
                )


def check_chain(cfg: RobotConfig, model: pin.Model, source: str) -> None:
    """Each arm joint must be an ancestor of its tool frame."""
    for i, ee in enumerate(cfg.end_effectors):
        j = model.frames[model.getFrameId(ee.frame)].parentJoint
        ancestors = set()
        while j > 0:
            ancestors.add(model.names[j])
            j = model.parents[j]
        for k, jn in enumerate(ee.joints):
            if jn not in ancestors:
                raise RobotConfigError(
                    source,
                    f"end_effectors[{i}].joints[{k}]",
                    f"joint '{jn}' does not move frame '{ee.frame}' (not on its kinematic chain)",
                )
            jm = model.joints[model.getJointId(jn)]
            kind = jm.shortname()
            if kind not in REVOLUTE | CONTINUOUS | PRISMATIC:
                raise RobotConfigError(
                    source,
                    f"end_effectors[{i}].joints[{k}]",
                    f"joint '{jn}' is of unsupported type {kind} (1-DoF joints only)",
                )
