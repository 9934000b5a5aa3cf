"""The spec's object: what to show, how its points are sampled and how the hands depict it."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from optgesture.spec.strict import (
    MAX_SIZE,
    NO_BOOL,
    Angle,
    Direction,
    Point,
    Ratio,
    Strict,
)


class ObjectSpec(Strict):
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
    size: Annotated[float, Field(gt=0, le=MAX_SIZE), NO_BOOL] | None = None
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


class SamplingSpec(Strict):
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
    n: Annotated[int, Field(ge=1, le=4096), NO_BOOL] = 32
    seed: Annotated[int, Field(ge=0, le=2**63 - 1), NO_BOOL] = 0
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


class DepictionSpec(Strict):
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
