"""The spec's goals (how samples become ordered tuples) and the trajectory optimization."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Discriminator, Field, Tag

from optgesture.spec.strict import NO_BOOL, Index, Strict, Weight

# 'auto' or a list of tuple indices; the discriminator keeps pydantic from reporting the
# errors of both alternatives (and the error key from naming the alternative)
_Order = Annotated[
    Annotated[Literal["auto"], Tag("auto")] | Annotated[list[Index], Tag("list")],
    Discriminator(lambda v: "auto" if isinstance(v, str) else "list"),
]


class GoalsSpec(Strict):
    """How samples become ordered n-tuples of goal poses.

    Attributes:
        grouping: ``auto`` (mirror pairs when the shape allows), ``mirror``, ``nearest``, or
            ``separated`` (mirror pairs, but no pair closer than the hands may come: for small
            robots and objects).
        tuples: manual grouping: lists of sample indices, one per end-effector.
        order: ``auto`` (short path by 2-opt) or a permutation of the tuple indices.

    """

    grouping: Literal["auto", "mirror", "nearest", "separated"] = "auto"
    tuples: list[list[Index]] | None = None
    order: _Order = "auto"


class WeightsSpec(Strict):
    """Cost weights (each term is a mean, so weights do not depend on problem size), in [0, 1e9].

    Attributes:
        position: tracking of goal positions, per squared metre.
        orientation: tracking of the approach axis (1 - cos of the angle error).
        velocity: squared joint steps between knots [1/rad^2].
        acceleration: squared second differences of joints between knots [1/rad^2].
        rest: squared distance to the rest posture [1/rad^2].
        phase_path: pull of the preparation's and the retraction's free knots (and of the
            hands half-way between them) to their guide, per squared metre: the shortest way
            in task space from the hand at rest to the stroke's end that keeps off the
            object's silhouette as the viewer sees it (grown by 10% of its extent): the
            straight line where that is clear, else round the outline
            (:mod:`optgesture.nlp.transitions`); 0: joint-space smoothness alone.

    """

    position: Weight = 1.0e5
    orientation: Weight = 10.0
    velocity: Weight = 1.0
    acceleration: Weight = 1.0
    rest: Weight = 1.0e-3
    phase_path: Weight = 1.0e4


class OptimizationSpec(Strict):
    """The trajectory optimization.

    Attributes:
        knots: number of knots of the stroke; default one per tuple (>= the number of
            tuples).
        phase_knots: free knots of the preparation and of the retraction each, between the
            rest posture (a fixed knot) and the stroke; planned in the same NLP, so the hands
            keep apart and off the body on the way too (``timing.phases: false`` drops them).
            Two, so that ``weights.phase_path`` can bend the hands' way round the object
            (with one, the leg into the stroke cut across a traced ball's silhouette).
        weights: cost weights.
        orientation: ``axis`` (approach axis against the normal; roll free), ``full``
            (the whole goal rotation) or ``none``.
        min_effector_distance: minimum distance between end-effectors [m]; default: robot's.
        warm_start: initial guess: ``ik`` (per-waypoint inverse kinematics) or ``rest``.
        limit_margin: knots stay this far inside the joint limits [rad], since the spline
            through them overshoots a little between knots.
        separation_margin: added to the minimum end-effector distance in the optimization
            [m], for the same reason; verification checks the distance without it.
        max_iterations: Ipopt iteration limit.
        tolerance: Ipopt convergence tolerance (``tol``).
        acceptable_tolerance: Ipopt also stops when the (scaled) dual infeasibility is below
            this and the objective changed by less than 0.1% over 3 iterations
            (``acceptable_tol``).
        planner: ``joint`` (one NLP over all arms) or ``sequential`` (the seed's: one arm
            after the other, the earlier arms as moving obstacles).
        avoid_collisions: keep the links' convex proxies ``collision_distance`` apart at the
            knots and half-way between them, arm against arm and arm against body, by
            linearized Coal distances re-solved in an outer loop.
        collision_distance: the distance kept between the convex proxies [m].
        jit: compile the NLP to C with the system's C compiler; the first solve of a structure
            compiles for seconds, later ones (in any process) load it from the disk cache.

    """

    knots: Annotated[int, Field(ge=2, le=1024), NO_BOOL] | None = None
    phase_knots: Annotated[int, Field(ge=0, le=16), NO_BOOL] = 2
    weights: WeightsSpec = WeightsSpec()
    orientation: Literal["axis", "full", "none"] = "axis"
    min_effector_distance: Annotated[float, Field(ge=0, le=1), NO_BOOL] | None = None
    warm_start: Literal["ik", "rest"] = "rest"
    limit_margin: Annotated[float, Field(ge=0, le=0.5), NO_BOOL] = 0.05
    separation_margin: Annotated[float, Field(ge=0, le=0.5), NO_BOOL] = 0.03
    max_iterations: Annotated[int, Field(ge=1, le=100_000), NO_BOOL] = 500
    tolerance: Annotated[float, Field(gt=0, le=1), NO_BOOL] = 1e-6
    acceptable_tolerance: Annotated[float, Field(gt=0, le=1e3), NO_BOOL] = 1e-2
    jit: bool = False
    planner: Literal["joint", "sequential"] = "joint"
    avoid_collisions: bool = True
    collision_distance: Annotated[float, Field(ge=0, le=0.2), NO_BOOL] = 0.015

    def hand_distance(self, robot_default: float) -> float:
        """The minimum distance between end-effectors [m]: this spec's, else the robot's."""
        return robot_default if self.min_effector_distance is None else self.min_effector_distance
