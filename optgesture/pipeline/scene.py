"""The scene a gesture is planned in: everything the optimizer starts from, built in one place.

:func:`prepare_scene` runs the stages before the optimizer in order: the speech timing, the
robot, the object placed in its gesture space, the audience, the object turned to its most
identifiable view (and the spec filled in with the view chosen), the samples or strokes, the
goal tuples (reach checked) and the shapes the trace may read as. ``solve``, ``validate``,
``batch`` and ``say`` all start from it, so a spec ``validate`` accepts is one ``solve``
prepares the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

from optgesture.goals import GoalSet
from optgesture.legibility.candidates import Candidates, shape_candidates
from optgesture.legibility.stages import audience_of, orient_object, resolve_view
from optgesture.legibility.viewers import Audience
from optgesture.legibility.viewpoint import View
from optgesture.pipeline.drawing import sample_object
from optgesture.pipeline.goals import make_goals
from optgesture.pipeline.objects import place_object, resolve_robot, speech_of
from optgesture.robot.model import Robot
from optgesture.shapes import Samples
from optgesture.shapes.placed import PlacedObject
from optgesture.spec import LoadedSpec
from optgesture.timing.speech import Speech


@dataclass(frozen=True)
class Scene:
    """What the optimizer starts from.

    Attributes:
        loaded: the spec, with the view direction and object rotation chosen filled in.
        speech: the utterance's timing, or None without a keyword.
        robot: the robot.
        obj: the object, placed and turned to its view.
        audience: the viewers.
        view: the view search's outcome, or None where the spec fixes the rotation.
        samples: the sampled points or the strokes' targets (object frame).
        goals: the ordered goal tuples (base frame).
        candidates: the shapes the trace may read as (None for a use gesture's keyframes).

    """

    loaded: LoadedSpec
    speech: Speech | None
    robot: Robot
    obj: PlacedObject
    audience: Audience
    view: View | None
    samples: Samples
    goals: GoalSet
    candidates: Candidates | None


def prepare_scene(loaded: LoadedSpec) -> Scene:
    """Run every stage before the optimizer (see the module's docstring).

    Raises:
        SpecError: the spec's content is invalid (its file and YAML key named).
        UnreachableTargetsError: targets out of the arms' reach.

    """
    speech = speech_of(loaded)
    robot = resolve_robot(loaded)
    obj = place_object(loaded, robot)
    audience = audience_of(loaded, robot, obj)
    obj, view = orient_object(loaded, obj, audience)
    loaded = resolve_view(loaded, obj, audience)  # the output names what was chosen
    samples = sample_object(loaded, obj, robot)
    goals = make_goals(loaded, robot, obj, samples)  # also checks the knots against the tuples
    keyframes = loaded.spec.object.keyframes is not None
    candidates = None if keyframes else shape_candidates(loaded, obj)
    return Scene(loaded, speech, robot, obj, audience, view, samples, goals, candidates)
