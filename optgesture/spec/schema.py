"""The gesture problem spec: *what* to solve, validated, in metres, seconds and radians.

Exported as JSON Schema by ``optgesture schema``. Unknown keys are errors, so a typo in a
weight name does not silently fall back to a default. Every number is finite (``.nan`` and
``.inf`` are refused) and within a physical range, so that a value like ``size: 1e308`` is
refused at its own key instead of overflowing a later stage: positions within
:data:`REACH` of the robot's base, object sizes up to :data:`MAX_SIZE`, a stroke of at most
:data:`MAX_DURATION`, weights up to :data:`MAX_WEIGHT`.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    field_validator,
    model_validator,
)


def _not_bool(value: Any) -> Any:
    # pydantic's lax mode reads true/false as 1/0; in a spec that is always a mistake
    if isinstance(value, bool):
        raise ValueError("expected a number, not true/false")
    return value


REACH = 10.0
"""[m] the largest coordinate of a position in the robot's base frame (centre, viewers)."""
MAX_SIZE = 5.0
"""[m] the largest object size (and audience area side: twice it)."""
MAX_DURATION = 120.0
"""[s] the longest stroke, stroke budget and utterance (word timings: ten times it)."""
MAX_WEIGHT = 1e9
"""The largest cost weight (the default position weight is 1e5)."""

_NO_BOOL = BeforeValidator(_not_bool)  # after the Field constraints, so they stay in the schema
Coordinate = Annotated[float, Field(ge=-REACH, le=REACH), _NO_BOOL]
Point = tuple[Coordinate, Coordinate, Coordinate]  # a position, base frame [m]
Component = Annotated[float, Field(ge=-1e3, le=1e3), _NO_BOOL]
Direction = tuple[Component, Component, Component]  # normalized: only its direction counts
Angle = Annotated[float, Field(ge=-360, le=360), _NO_BOOL]  # [deg]
Ratio = Annotated[float, Field(gt=0, le=1e3), _NO_BOOL]  # a primitive's shape ratio
Weight = Annotated[float, Field(ge=0, le=MAX_WEIGHT), _NO_BOOL]
Seconds = Annotated[float, Field(gt=0, le=MAX_DURATION), _NO_BOOL]
Side = Annotated[float, Field(ge=0, le=2 * MAX_SIZE), _NO_BOOL]  # of an audience area [m]
Onset = Annotated[float, Field(ge=0, le=10 * MAX_DURATION), _NO_BOOL]  # a word's time [s]
Index = Annotated[int, Field(ge=0, le=4095), _NO_BOOL]  # of a sample or tuple (n <= 4096)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class ObjectSpec(_Strict):
    """The object to trace: a primitive or a mesh file, and where it is placed.

    Attributes:
        primitive: a primitive name (sphere, box, cylinder, cone, pyramid, torus, ...).
        mesh: a mesh file (OBJ, STL, PLY, GLB), relative to the spec file.
        keyframes: a *use* gesture instead of a shape: goal positions, one per hand (in the
            robot config's order) per keyframe, relative to ``centre``, base frame axes [m];
            reached in order, with no orientation goal (``hammer``: the right hand strikes).
        params: primitive parameters (shape ratios in (0, 1000], see
            ``optgesture.shapes.primitives``).
        size: largest extent of the traced object, (0, 5] [m]; default: the robot's gesture
            space.
        centre: object centre in the robot's base frame, each coordinate within +-10 [m];
            default: the gesture space.
        simplify: trace a simpler shape: ``hull`` (the mesh's convex hull) or ``box`` (its
            bounding box); what ``degradation`` uses when the shape cannot be traced.
        rotation_deg: roll, pitch, yaw of the object, each within +-360 [deg], applied about
            its centre;
            default: turned so that its most identifiable view faces the audience
            (``legibility.viewpoint: auto``), else unrotated.

    """

    primitive: str | None = None
    mesh: str | None = None
    keyframes: list[list[Point]] | None = None
    params: dict[str, Ratio] = {}
    size: Annotated[float, Field(gt=0, le=MAX_SIZE), _NO_BOOL] | None = None
    centre: Point | None = None
    rotation_deg: tuple[Angle, Angle, Angle] | None = None
    simplify: Literal["none", "hull", "box"] = "none"

    @field_validator("keyframes")
    @classmethod
    def _two_keyframes(cls, v: list | None) -> list | None:
        if v is not None and len(v) < 2:
            raise ValueError(f"a use gesture needs at least two keyframes, got {len(v)}")
        return v

    @model_validator(mode="after")
    def _one_source(self) -> ObjectSpec:
        if sum(x is not None for x in (self.primitive, self.mesh, self.keyframes)) != 1:
            raise ValueError("give exactly one of 'primitive', 'mesh' or 'keyframes'")
        if self.mesh is not None and self.params:
            raise ValueError("'params' apply to primitives only")
        return self


class SamplingSpec(_Strict):
    """How points are sampled on the object.

    Attributes:
        mode: the baseline samplers' mode, used only when ``depiction.technique`` is unset:
            ``surface`` (even samples of the surface, as ``depiction.technique: points``) or
            ``outline`` (even samples of the silhouette, as ``depiction.technique:
            outline``); unset: ``depiction.technique`` decides (default ``auto``).
        n: number of points; a multiple of the number of end-effectors.
        seed: random seed (same seed, same points).
        view_direction: outline mode: direction from the object towards the viewer, in the
            robot's base frame; default: towards the audience (the viewers' weighted mean
            direction; straight ahead, +x, for the default viewer).

    """

    mode: Literal["surface", "outline"] | None = None
    n: Annotated[int, Field(ge=1, le=4096), _NO_BOOL] = 32
    seed: Annotated[int, Field(ge=0, le=2**63 - 1), _NO_BOOL] = 0
    view_direction: Direction | None = None
    mirror: Literal["auto", "off"] = "auto"

    @field_validator("view_direction")
    @classmethod
    def _nonzero(cls, v: Direction | None) -> Direction | None:
        if v is None:
            return None
        n = math.sqrt(sum(c * c for c in v))
        if n < 1e-9:
            raise ValueError("view_direction must be a non-zero vector")
        return (v[0] / n, v[1] / n, v[2] / n)


class DepictionSpec(_Strict):
    """How the hands show the object.

    Attributes:
        technique: ``trace`` (the hands draw the silhouette the audience sees, its outline
            and the holes that carry identity, as continuous strokes), ``enclose`` (both
            hands hold the object's extent, palms facing each other: a size gesture),
            ``mold`` (the palms sweep over the surface: the silhouette's rim, then the front
            half of the horizontal cross-section through the centre, which shows depth),
            ``auto`` (chosen from the object and the hands; the trajectory file's
            ``object.depiction`` says which and why),
            ``points`` (even samples of the surface, as ``sampling.mode: surface``) or
            ``outline`` (even samples of the outline, as ``sampling.mode: outline``);
            unset: the baseline ``sampling.mode`` names if it is set, ``points`` if
            ``goals.tuples`` or ``goals.order`` is given, else ``auto``.
            ``trace``, ``enclose`` and ``mold`` use ``sampling.n`` as the number of targets
            (split evenly among the hands).
        hands: how two hands share a traced contour: ``rotate`` (each hand takes the half
            on its side, both going the same way round, so the contour closes), ``mirror``
            (both from top to bottom, stopping where they would come closer than the hands'
            separation), ``alternate`` (one hand after the other: each draws the half on its
            side while the other holds still beside the object, then they swap; the contour
            closes, in twice the strokes), or ``auto`` (per contour: ``alternate`` for a hole
            narrower than two separations, else ``rotate`` if it keeps the hands apart, else
            ``mirror`` if it leaves at most 15% of the contour undrawn, else
            ``alternate``). One hand traces each contour whole.

    """

    technique: Literal["trace", "enclose", "mold", "auto", "points", "outline"] | None = None
    hands: Literal["auto", "rotate", "mirror", "alternate"] = "auto"

    def resolved(self, mode: str | None, manual: bool = False) -> str:
        """The technique in force.

        Args:
            mode: ``sampling.mode``.
            manual: whether ``goals.tuples`` or ``goals.order`` is given (they index samples).

        Returns:
            The set technique; else the baseline ``mode`` names (``points`` for ``surface``,
            ``outline``); else ``points`` for manual tuples or orders; else ``auto``.

        """
        if self.technique is not None:
            return self.technique
        if mode is not None:
            return "points" if mode == "surface" else "outline"
        return "points" if manual else "auto"


# 'auto' or a list of tuple indices; the discriminator keeps pydantic from reporting the
# errors of both alternatives (and the error key from naming the alternative)
_Order = Annotated[
    Annotated[Literal["auto"], Tag("auto")] | Annotated[list[Index], Tag("list")],
    Discriminator(lambda v: "auto" if isinstance(v, str) else "list"),
]


class GoalsSpec(_Strict):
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


class WeightsSpec(_Strict):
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


class OptimizationSpec(_Strict):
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

    knots: Annotated[int, Field(ge=2, le=1024), _NO_BOOL] | None = None
    phase_knots: Annotated[int, Field(ge=0, le=16), _NO_BOOL] = 2
    weights: WeightsSpec = WeightsSpec()
    orientation: Literal["axis", "full", "none"] = "axis"
    min_effector_distance: Annotated[float, Field(ge=0, le=1), _NO_BOOL] | None = None
    warm_start: Literal["ik", "rest"] = "rest"
    limit_margin: Annotated[float, Field(ge=0, le=0.5), _NO_BOOL] = 0.05
    separation_margin: Annotated[float, Field(ge=0, le=0.5), _NO_BOOL] = 0.03
    max_iterations: Annotated[int, Field(ge=1, le=100_000), _NO_BOOL] = 500
    tolerance: Annotated[float, Field(gt=0, le=1), _NO_BOOL] = 1e-6
    acceptable_tolerance: Annotated[float, Field(gt=0, le=1e3), _NO_BOOL] = 1e-2
    jit: bool = False
    planner: Literal["joint", "sequential"] = "joint"
    avoid_collisions: bool = True
    collision_distance: Annotated[float, Field(ge=0, le=0.2), _NO_BOOL] = 0.015

    def hand_distance(self, robot_default: float) -> float:
        """The minimum distance between end-effectors [m]: this spec's, else the robot's."""
        return robot_default if self.min_effector_distance is None else self.min_effector_distance


class WordSpec(_Strict):
    """One word of the utterance, as a TTS engine reports its boundaries.

    Attributes:
        word: the word.
        start: its onset from the start of the utterance [s].
        end: its end [s].

    """

    word: str
    start: Onset
    end: Onset


Fraction = Annotated[float, Field(gt=0, le=1), _NO_BOOL]  # a share of a limit, in (0, 1]


class ComfortSpec(_Strict):
    """The share of the hardware limits the human timing profile keeps within.

    Attributes:
        velocity: of every joint's velocity limit, (0, 1]; default: the robot config's
            ``comfort.velocity``.
        acceleration: of every joint's acceleration limit, (0, 1]; default: the robot
            config's ``comfort.acceleration``.

    """

    velocity: Fraction | None = None
    acceleration: Fraction | None = None


class FitSpec(_Strict):
    """Fitting a stroke over its budget before degradation (``optgesture.timing.fit``).

    Attributes:
        enabled: make the stroke faster, then smaller, before degrading; off: degrade at once.
        max_comfort: ``faster`` raises ``timing.comfort`` up to this share of the hardware
            limits, (0, 1].
        min_size: ``smaller`` scales ``object.size`` down to this share of the original,
            (0, 1].
        attempts: re-solves the rule may take in all, [1, 8].

    """

    enabled: bool = True
    max_comfort: Fraction = 0.8
    min_size: Fraction = 0.7
    attempts: Annotated[int, Field(ge=1, le=8), _NO_BOOL] = 4


class TimingSpec(_Strict):
    """Retiming of the joint path, its phases, and their timing from speech.

    Attributes:
        duration: duration of the stroke (the traced shape), (0, 120] [s]; default: as fast
            as the limits allow (within the stroke budget).
        phases: add the preparation (rest posture to the first tuple) and the retraction
            (last tuple back to rest) around the stroke, in the same trajectory.
        utterance: the sentence the gesture goes with.
        words: word timings (every word of the utterance, in order); default: estimated
            from ``utterance`` at ``speaking_rate``.
        keyword: the word the stroke illustrates: the stroke starts at its onset.
        speaking_rate: for estimated word timings [words/s].
        stroke_budget: the longest the stroke may take, (0, 120] [s]; default: from the keyword's
            onset to the end of the utterance (with a keyword), else unbounded.
        rate: sample rate of the output trajectory [Hz].
        interpolation: the joint path between knots: ``cubic`` (C2 spline; it can swing a
            little past the knots, which the re-solves of ``optgesture.pipeline`` correct) or
            ``pchip`` (shape-preserving, C1: no joint leaves the range of its neighbouring
            knots, but gestures took 65% longer on 15 test problems).
        profile: how the path is timed: ``human`` (the stroke at the two-thirds power law,
            rest to rest between corner stops, the phases minimum-jerk, within the comfort
            limits: :mod:`optgesture.timing.human`) or ``optimal`` (time-optimal at the
            hardware limits, TOPP-RA: :mod:`optgesture.timing.retime`).
        comfort: the share of the hardware limits the ``human`` profile keeps within
            (default: the robot config's ``comfort``).
        fit: over its budget, the stroke is made faster (``comfort``), then smaller, before
            degradation drops points.

    """

    duration: Seconds | None = None
    phases: bool = True
    utterance: str | None = None
    words: list[WordSpec] | None = None
    keyword: str | None = None
    speaking_rate: Annotated[float, Field(gt=0, le=10), _NO_BOOL] = 2.5
    stroke_budget: Seconds | None = None
    interpolation: Literal["cubic", "pchip"] = "cubic"
    rate: Annotated[float, Field(ge=100.0, le=2000.0), _NO_BOOL] = 200.0
    profile: Literal["human", "optimal"] = "human"
    comfort: ComfortSpec = ComfortSpec()
    fit: FitSpec = FitSpec()


class VerifySpec(_Strict):
    """Thresholds of the independent verification.

    Attributes:
        position_mm: largest allowed position error at any target [mm].
        orientation_deg: largest allowed approach-axis error at any target [deg]; unset: the
            error is reported but not judged (a hand cannot face every point of a shape).
        rate: rate of the dense limit check [Hz] (>= 100).
        collisions: check the arms against each other and the body with Coal, judging
            penetration on the collision ``mesh``es, on their convex ``hull``s (proxies:
            hulls, convex parts of concave body links, capsules), or ``off``.
        collision_rate: rate of the collision check [Hz] (>= 100).

    """

    position_mm: Annotated[float, Field(gt=0, le=1000), _NO_BOOL] = 5.0
    orientation_deg: Annotated[float, Field(gt=0, le=180), _NO_BOOL] | None = None
    collisions: Literal["mesh", "hull", "off"] = "mesh"
    collision_rate: Annotated[float, Field(ge=100.0, le=1000.0)] = 100.0
    rate: Annotated[float, Field(ge=100.0, le=5000.0), _NO_BOOL] = 500.0


class ViewerSpec(_Strict):
    """One viewer (an interaction partner's eyes).

    Attributes:
        position: eye position in the robot's base frame [m].
        weight: relative weight in ``audience.combine: weighted``.

    """

    position: Point
    weight: Annotated[float, Field(gt=0, le=MAX_WEIGHT), _NO_BOOL] = 1.0


class AreaSpec(_Strict):
    """An audience spread over a horizontal rectangle: a grid of viewers of equal weight.

    Attributes:
        centre: centre of the rectangle, at eye height, base frame [m].
        size: its extent along the base frame's x and y [m].
        n: viewers along x and along y.
        weight: each viewer's weight.

    """

    centre: Point
    size: tuple[Side, Side]
    n: tuple[
        Annotated[int, Field(ge=1, le=16), _NO_BOOL], Annotated[int, Field(ge=1, le=16), _NO_BOOL]
    ] = (3, 3)
    weight: Annotated[float, Field(gt=0, le=MAX_WEIGHT), _NO_BOOL] = 1.0


class AudienceSpec(_Strict):
    """Who watches the gesture.

    Attributes:
        viewers: viewer positions; with no viewers and no area, one viewer stands 1.5 m in
            front of the gesture space (or at the robot config's ``viewer``).
        area: an audience area, sampled as a grid of viewers (added to ``viewers``).
        combine: how per-viewer legibility adds up: ``weighted`` (mean by weight) or
            ``worst`` (the least legible viewer counts).

    """

    viewers: list[ViewerSpec] = []
    area: AreaSpec | None = None
    combine: Literal["weighted", "worst"] = "weighted"


class LegibilitySpec(_Strict):
    """Legibility for the audience, in the viewers' image planes.

    Attributes:
        weight: the share (0 to 1) of the position weight taken off the goals' errors along
            the viewers' lines of sight: at 0.9, an error the viewers cannot see costs a tenth
            of one they see, so a hand that cannot reach its goal gives way in depth.
        chord_weight: weight of the hands' positions half-way between knots against the
            chord between the neighbouring targets, across the lines of sight [1/m^2]: the
            stroke between two targets reads as the shape's edge.
        visibility: keep each hand in every viewer's sight at the stroke's knots: the line
            of sight clears the other links' convex proxies by 2 cm (linearized rows in the
            collision outer loop; joint planner only).
        viewpoint: ``auto``: without ``object.rotation_deg``, search the rotation whose view
            is most identifiable for the audience (:mod:`optgesture.legibility.viewpoint`;
            for a stroke technique, the view whose silhouette is most typical of the object,
            :mod:`optgesture.legibility.typical`); ``fixed``: unrotated.
        distractors: more shapes the identification score may read the trace as: primitive
            names or mesh files (relative to the spec's folder), beside the primitives and the
            catalog's everyday meshes (:mod:`optgesture.legibility.candidates`).

    """

    weight: Annotated[float, Field(ge=0, le=1), _NO_BOOL] = 0.0
    chord_weight: Weight = 0.0
    viewpoint: Literal["auto", "fixed"] = "auto"
    visibility: bool = False
    distractors: list[str] = []


class DegradationSpec(_Strict):
    """What to give up when the shape cannot be traced (``optgesture.degrade``).

    Attributes:
        enabled: degrade instead of failing.
        steps: the order of the steps: ``fewer_points`` (halve ``sampling.n``),
            ``simplify`` (a mesh: its convex hull, then its bounding box), ``smaller``
            (``object.size`` x 0.8), ``closer`` (the object's horizontal distance from the
            shoulders x 0.8: less of the arms' weight to hold). Out of reach, only ``smaller``
            helps; over the effort limits, ``closer`` is tried first, and only there.
        min_points: ``fewer_points`` stops here.
        min_scale: ``smaller`` stops at this fraction of the original size, ``closer`` at
            this fraction of the original distance.

    """

    enabled: bool = True
    steps: list[Literal["fewer_points", "simplify", "smaller", "closer"]] = [
        "fewer_points",
        "simplify",
        "smaller",
        "closer",
    ]
    min_points: Annotated[int, Field(ge=1, le=4096), _NO_BOOL] = 8
    min_scale: Annotated[float, Field(gt=0, le=1), _NO_BOOL] = 0.5


class GestureSpec(_Strict):
    """A gesture problem: a robot traces an object.

    Attributes:
        name: a name for outputs; default: the spec file's stem.
        robot: a bundled robot name (``pr2``) or a robot config path.
        object: what to trace and where.
        sampling: how to sample it.
        depiction: how the hands show it (trace, enclose, or samples).
        goals: grouping and order.
        optimization: the trajectory optimization.
        timing: retiming.
        verify: verification thresholds.
        audience: the viewers.
        legibility: legibility cost settings.
        degradation: what to give up when the shape cannot be traced.

    """

    name: str | None = None
    robot: str = "pr2"
    object: ObjectSpec
    sampling: SamplingSpec = SamplingSpec()
    depiction: DepictionSpec = DepictionSpec()
    goals: GoalsSpec = GoalsSpec()
    optimization: OptimizationSpec = OptimizationSpec()
    timing: TimingSpec = TimingSpec()
    verify: VerifySpec = VerifySpec()
    audience: AudienceSpec = AudienceSpec()
    legibility: LegibilitySpec = LegibilitySpec()
    degradation: DegradationSpec = DegradationSpec()

    @property
    def technique(self) -> str:
        """The depiction technique in force (see :meth:`DepictionSpec.resolved`)."""
        g = self.goals
        manual = g.tuples is not None or g.order != "auto"
        return self.depiction.resolved(self.sampling.mode, manual)
