"""What the optimizer gets beyond the goals: made once from the scene, the same every attempt.

The stroke's joint step under a requested duration, the image-plane (legibility) cost, the
hands' lines of sight, the phases' guide path, the comfort fractions and which hand draws at
each tuple (:class:`Terms`, :func:`optimizer_terms`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from optgesture.legibility.cost import ImageTerm, image_term
from optgesture.legibility.occlusion import sight_rows
from optgesture.legibility.stages import view_direction
from optgesture.nlp.solve import knot_layout
from optgesture.nlp.transitions import PhaseGuide, phase_guide
from optgesture.pipeline.scene import Scene
from optgesture.timing.comfort import comfort_of

#: The hands' lines of sight at some knots: their rows and the worst clearance [m].
Sight = Callable[[np.ndarray], tuple[dict[Any, Any], float]]


@dataclass(frozen=True)
class Terms:
    """What the optimizer gets beyond the goals, made from the scene.

    Attributes:
        knots: the path's knots, phases included.
        comfort: the comfort fractions of the velocity and acceleration limits [-].
        drawn: (M, n) whether each hand draws at each tuple.
        step: (nv,) the largest joint step between stroke knots [rad] (a duration's), or None.
        image: the image-plane (legibility) cost, or None.
        sight: the lines-of-sight rows (``legibility.visibility``), or None.
        guide: the phases' guide path, or None.

    """

    knots: int
    comfort: tuple[float, float]
    drawn: np.ndarray
    step: np.ndarray | None
    image: ImageTerm | None
    sight: Sight | None
    guide: PhaseGuide | None


def optimizer_terms(scene: Scene) -> Terms:
    """The optimizer's terms for a prepared scene (see :class:`Terms`)."""
    s, robot, goals = scene.loaded.spec, scene.robot, scene.goals
    K = s.optimization.knots or goals.n_tuples  # the stroke's
    comfort = comfort_of(s.timing, robot.config.comfort)
    drawn = scene.samples.drawn(goals.indices)  # whether each hand draws at each tuple
    step = None
    if s.timing.duration is not None:
        step = robot.velocity_limits * comfort[0] * s.timing.duration / max(K - 1, 1)
    K_all, _, kt = knot_layout(s.optimization, goals.n_tuples, s.timing.phases)
    image = None
    leg = s.legibility
    if leg.weight > 0 or leg.chord_weight > 0:
        image = image_term(
            scene.audience,
            goals.positions,
            np.array(kt),
            K_all,
            leg.weight * s.optimization.weights.position,
            leg.chord_weight,
            depth_only=True,
        )
    sight = None
    if leg.visibility:  # keep the hands' lines of sight clear at the stroke's knots
        stroke_knots = np.arange(kt[0], kt[-1] + 1)

        def sight(X: np.ndarray) -> tuple[dict[Any, Any], float]:
            rows, worst, _ = sight_rows(robot, scene.audience, X, stroke_knots)
            return rows, worst

    guide = None
    if s.timing.phases and s.optimization.phase_knots and s.optimization.weights.phase_path:
        obj = scene.obj
        guide = phase_guide(
            robot.effector_positions(robot.rest[None])[0],
            goals.positions,
            None if s.object.keyframes is not None else obj.mesh,
            obj.T_base_object,
            view_direction(scene.loaded, robot, obj),
            s.optimization.phase_knots,
            s.optimization.weights.phase_path,
        )
    return Terms(K_all, comfort, drawn, step, image, sight, guide)
