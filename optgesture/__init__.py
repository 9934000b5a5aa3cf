"""optgesture: object-based gestures for socially interactive robots.

Typical use::

    import optgesture
    result = optgesture.solve("problems/pr2_ball.yaml")
    if result.verified:
        optgesture.write_trajectory(result, "out/trajectory.json")

The public names are imported on first use (PEP 562), so ``import optgesture`` and the CLI's
light commands do not load CasADi, Pinocchio or trimesh until a solve needs them.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING

from optgesture.lazy import lazy_names
from optgesture.version import __version__

# the library only logs: what is shown, and where, is the application's choice (the CLI's)
logging.getLogger(__name__).addHandler(logging.NullHandler())

_EXPORTS = {
    "CatalogError": "optgesture.errors",
    "LanguageError": "optgesture.errors",
    "NoIconicGesture": "optgesture.errors",
    "load_catalog": "optgesture.front.catalog.catalog",
    "Context": "optgesture.front.salience.context",
    "choose": "optgesture.front.say",
    "gesture_spec": "optgesture.front.say",
    "MeshError": "optgesture.errors",
    "MissingExtraError": "optgesture.errors",
    "SchedulerError": "optgesture.errors",
    "SweepError": "optgesture.errors",
    "OptGestureError": "optgesture.errors",
    "RetimingError": "optgesture.errors",
    "RobotConfigError": "optgesture.errors",
    "SolveError": "optgesture.errors",
    "SpecError": "optgesture.errors",
    "TrajectoryFormatError": "optgesture.errors",
    "UnknownNameError": "optgesture.errors",
    "UnreachableTargetsError": "optgesture.errors",
    "VerificationError": "optgesture.errors",
    "read_trajectory": "optgesture.io.trajectory",
    "write_trajectory": "optgesture.pipeline.document",
    "Result": "optgesture.pipeline",
    "solve": "optgesture.pipeline",
    "Robot": "optgesture.robot.model",
    "load_robot": "optgesture.robot.model",
    "GestureSpec": "optgesture.spec",
    "LoadedSpec": "optgesture.spec",
    "json_schema": "optgesture.spec",
    "load_spec": "optgesture.spec",
    "spec_from_dict": "optgesture.spec",
    "spec_from_yaml": "optgesture.spec",
}

__all__ = [
    "CatalogError",
    "Context",
    "GestureSpec",
    "LanguageError",
    "LoadedSpec",
    "MeshError",
    "MissingExtraError",
    "NoIconicGesture",
    "OptGestureError",
    "Result",
    "RetimingError",
    "Robot",
    "RobotConfigError",
    "SchedulerError",
    "SolveError",
    "SpecError",
    "SweepError",
    "TrajectoryFormatError",
    "UnknownNameError",
    "UnreachableTargetsError",
    "VerificationError",
    "choose",
    "gesture_spec",
    "load_catalog",
    "__version__",
    "json_schema",
    "load_robot",
    "load_spec",
    "read_trajectory",
    "solve",
    "spec_from_dict",
    "spec_from_yaml",
    "write_trajectory",
]

if TYPE_CHECKING:
    from optgesture.errors import (
        CatalogError,
        LanguageError,
        MeshError,
        MissingExtraError,
        NoIconicGesture,
        OptGestureError,
        RetimingError,
        RobotConfigError,
        SchedulerError,
        SolveError,
        SpecError,
        SweepError,
        TrajectoryFormatError,
        UnknownNameError,
        UnreachableTargetsError,
        VerificationError,
    )
    from optgesture.front.catalog.catalog import load_catalog
    from optgesture.front.salience.context import Context
    from optgesture.front.say import choose, gesture_spec
    from optgesture.io.trajectory import read_trajectory
    from optgesture.pipeline import Result, solve
    from optgesture.pipeline.document import write_trajectory
    from optgesture.robot.model import Robot, load_robot
    from optgesture.spec import (
        GestureSpec,
        LoadedSpec,
        json_schema,
        load_spec,
        spec_from_dict,
        spec_from_yaml,
    )


__getattr__, __dir__ = lazy_names(__name__, _EXPORTS, __all__)
