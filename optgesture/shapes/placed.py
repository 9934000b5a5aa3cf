"""An object as placed in front of the robot: its normalized mesh and its pose in the base frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh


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
