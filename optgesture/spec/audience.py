"""The spec's audience (viewers, an audience area) and the legibility for it."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from optgesture.spec.strict import MAX_WEIGHT, NO_BOOL, Point, Side, Strict, Weight


class ViewerSpec(Strict):
    """One viewer (an interaction partner's eyes).

    Attributes:
        position: eye position in the robot's base frame [m].
        weight: relative weight in ``audience.combine: weighted``.

    """

    position: Point
    weight: Annotated[float, Field(gt=0, le=MAX_WEIGHT), NO_BOOL] = 1.0


class AreaSpec(Strict):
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
        Annotated[int, Field(ge=1, le=16), NO_BOOL], Annotated[int, Field(ge=1, le=16), NO_BOOL]
    ] = (3, 3)
    weight: Annotated[float, Field(gt=0, le=MAX_WEIGHT), NO_BOOL] = 1.0


class AudienceSpec(Strict):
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


class LegibilitySpec(Strict):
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

    weight: Annotated[float, Field(ge=0, le=1), NO_BOOL] = 0.0
    chord_weight: Weight = 0.0
    viewpoint: Literal["auto", "fixed"] = "auto"
    visibility: bool = False
    distractors: list[str] = []
