"""The legibility stages before the optimizer: the audience, the object's view, the spec's view.

Each takes the loaded spec and the previous stages' values (robot, placed object); errors in
the spec's content are :class:`SpecError` naming the file and the YAML key.
"""

from __future__ import annotations

import dataclasses
import warnings
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation

from optgesture.depiction import STROKE_TECHNIQUES
from optgesture.errors import SpecError
from optgesture.legibility.typical import typical_view
from optgesture.legibility.viewers import FRONT, Audience, make_audience
from optgesture.legibility.viewpoint import View, best_view
from optgesture.legibility.visibility import inside_robot
from optgesture.robot.model import Robot
from optgesture.spec import LoadedSpec

if TYPE_CHECKING:
    from optgesture.shapes.placed import PlacedObject

__all__ = ["audience_of", "orient_object", "resolve_view", "view_direction"]


def orient_object(
    loaded: LoadedSpec, obj: PlacedObject, audience: Audience
) -> tuple[PlacedObject, View | None]:
    """Turn the object's most identifiable view to the audience, unless the spec fixes it.

    A stroke technique draws the silhouette only: its view is the one whose silhouette reads
    as no other primitive (:func:`~optgesture.legibility.typical.typical_view`); the points
    and the outline keep :func:`~optgesture.legibility.viewpoint.best_view`.
    """
    s = loaded.spec
    fixed = s.object.rotation_deg is not None or s.object.keyframes is not None
    if fixed or s.legibility.viewpoint != "auto":
        return obj, None
    search = typical_view if s.technique in STROKE_TECHNIQUES else best_view
    view = search(obj.mesh, audience.direction, exclude=s.object.primitive)
    T = obj.T_base_object.copy()
    T[:3, :3] = view.rotation @ T[:3, :3]
    return dataclasses.replace(obj, T_base_object=T), view


def resolve_view(loaded: LoadedSpec, obj: PlacedObject, audience: Audience) -> LoadedSpec:
    """The spec with the chosen view direction and object rotation filled in."""
    s = loaded.spec
    update: dict = {}
    if s.sampling.view_direction is None:
        direction = tuple(float(x) for x in audience.direction)
        update["sampling"] = s.sampling.model_copy(update={"view_direction": direction})
    if s.object.rotation_deg is None:
        with warnings.catch_warnings():  # gimbal lock: any one of the equivalent triples
            warnings.simplefilter("ignore", UserWarning)
            euler = Rotation.from_matrix(obj.T_base_object[:3, :3]).as_euler("xyz", degrees=True)
        rotation = tuple(float(x) for x in euler)
        update["object"] = s.object.model_copy(update={"rotation_deg": rotation})
    if not update:
        return loaded
    return dataclasses.replace(loaded, spec=s.model_copy(update=update))


def audience_of(loaded: LoadedSpec, robot: Robot, obj: PlacedObject) -> Audience:
    """The spec's viewers, looking at the placed object; checked against object and robot.

    Raises:
        SpecError: a viewer inside the object or inside the robot (the key names it).

    """
    cfg = robot.config
    default = cfg.viewer
    if default is None:
        default = np.asarray(cfg.gesture_space.centre) + [FRONT, 0.0, 0.0]
    centre = obj.T_base_object[:3, 3]
    audience = make_audience(loaded.spec.audience, loaded.source, centre, obj.size, default)
    for v in audience.viewers:
        link = inside_robot(robot, v.eye)
        if link is not None:
            raise SpecError(
                loaded.source,
                v.key,
                f"viewer at {np.round(v.eye, 3).tolist()} is inside the robot (link {link})",
            )
    return audience


def view_direction(loaded: LoadedSpec, robot: Robot, obj: PlacedObject) -> np.ndarray:
    """``sampling.view_direction``, or the audience's direction when it is not set."""
    given = loaded.spec.sampling.view_direction
    if given is not None:
        return np.asarray(given, float)
    return audience_of(loaded, robot, obj).direction
