"""From a spec to a verified, timed trajectory: the scene, one solve, retries, degradation.

- :mod:`~optgesture.pipeline.objects`: the robot, the placed object, the speech timing;
- :mod:`~optgesture.pipeline.drawing`: the samples or the depiction technique's strokes;
- :mod:`~optgesture.pipeline.goals`: the goal tuples, reach checked;
- :mod:`~optgesture.pipeline.scene`: :class:`Scene` and :func:`prepare_scene`, those stages
  in order (what ``solve``, ``validate``, ``batch`` and ``say`` start from);
- :mod:`~optgesture.pipeline.retries`: optimize, retime, verify, re-solve with wider margins;
- :mod:`~optgesture.pipeline.once`: one solve of one spec, and its figures;
- :mod:`~optgesture.pipeline.degrade`: what to give up when a shape cannot be traced;
- :mod:`~optgesture.pipeline.solve`: :func:`solve`, attempts until one verifies or none is
  left; :mod:`~optgesture.pipeline.result`: :class:`Result`.

It may import every package below it (spec, robot, shapes, goals, depiction, front,
legibility, nlp, timing, collision, verify, io); only batch, tune, viz and the CLI import it
(tests/test_layers.py). The names below are imported on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from optgesture.lazy import lazy_names

_EXPORTS = {
    "Result": "optgesture.pipeline.result",
    "Scene": "optgesture.pipeline.scene",
    "make_goals": "optgesture.pipeline.goals",
    "place_object": "optgesture.pipeline.objects",
    "prepare_scene": "optgesture.pipeline.scene",
    "resolve_robot": "optgesture.pipeline.objects",
    "sample_object": "optgesture.pipeline.drawing",
    "solve": "optgesture.pipeline.solve",
    "speech_of": "optgesture.pipeline.objects",
}
__all__ = [
    "Result",
    "Scene",
    "make_goals",
    "place_object",
    "prepare_scene",
    "resolve_robot",
    "sample_object",
    "solve",
    "speech_of",
]

if TYPE_CHECKING:
    from optgesture.pipeline.drawing import sample_object
    from optgesture.pipeline.goals import make_goals
    from optgesture.pipeline.objects import place_object, resolve_robot, speech_of
    from optgesture.pipeline.result import Result
    from optgesture.pipeline.scene import Scene, prepare_scene
    from optgesture.pipeline.solve import solve


__getattr__, __dir__ = lazy_names(__name__, _EXPORTS, __all__)
