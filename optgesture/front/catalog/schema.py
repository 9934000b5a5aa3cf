"""The catalog file's schema (YAML): objects with a category, aliases, shapes and a size."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, model_validator


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class FormSpec(_Strict):
    """A 3D form: a primitive (with shape ratios) or a mesh file (relative to the catalog).

    Attributes:
        primitive: a primitive name (see ``optgesture.shapes.PRIMITIVES``).
        params: its shape ratios.
        mesh: a mesh file.

    """

    primitive: str | None = None
    params: dict[str, float] = {}
    mesh: str | None = None

    @model_validator(mode="after")
    def _one(self) -> FormSpec:
        if (self.primitive is None) == (self.mesh is None):
            raise ValueError("give exactly one of 'primitive' or 'mesh'")
        return self


class UseSpec(_Strict):
    """A *use* gesture: how the hands move when using the object (hammer -> hammering).

    Attributes:
        keyframes: goal positions, one per hand (in the robot config's order) per keyframe,
            relative to the gesture space's centre, base frame axes [m].
        repeat: how many times the keyframes are played.

    """

    keyframes: Annotated[list[list[tuple[float, float, float]]], Field(min_length=2)]
    repeat: Annotated[int, Field(ge=1, le=10)] = 1


class EntrySpec(_Strict):
    """One catalog object.

    Attributes:
        name: unique name (also a word that names it).
        category: what it is an example of ("ball").
        aliases: other words or phrases that name it.
        form: its 3D form, if it has one.
        outline: a 2D outline file (SVG or DXF), if it has one.
        size: real-world largest extent [m].
        complexity: how hard it is to trace, in [0, 1]; default: measured
            (:func:`optgesture.front.catalog.complexity.complexity`).
        use: a use gesture, if it has one.

    """

    name: Annotated[str, Field(min_length=1)]
    category: Annotated[str, Field(min_length=1)]
    aliases: list[str] = []
    form: FormSpec | None = None
    outline: str | None = None
    size: Annotated[float, Field(gt=0, le=3)]
    complexity: Annotated[float, Field(ge=0, le=1)] | None = None
    use: UseSpec | None = None

    @model_validator(mode="after")
    def _some_shape(self) -> EntrySpec:
        if self.form is None and self.outline is None and self.use is None:
            raise ValueError("give a 'form' (3D), an 'outline' (2D) or a 'use' gesture")
        return self


class CatalogFile(_Strict):
    """A catalog file: its objects.

    Attributes:
        objects: the entries.

    """

    objects: list[EntrySpec]
