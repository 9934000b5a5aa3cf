"""The shapes a gesture could be read as: the object, the primitives, everyday meshes.

The candidates of the identification score (:mod:`optgesture.legibility.recognize`), each a
unit mesh and whether it turns with the object:

- every primitive with its default parameters (the object's own parameters when it is that
  primitive), turned like the object, so that a box and its trace share their orientation;
- the bundled catalog's entries drawn from a mesh or an outline file (mug, bottle, star,
  heart), upright as the catalog defines them; entries made of a primitive are that
  primitive with other ratios, and would only tie with it;
- the spec's ``legibility.distractors``: primitive names (turned like the object) or mesh
  files (upright; relative paths start from the spec's folder).

The object is its primitive's name, or its mesh file's stem.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import trimesh

from optgesture.errors import OptGestureError, SpecError
from optgesture.front.catalog.catalog import load_catalog
from optgesture.shapes import MESH_FORMATS, PRIMITIVES, load_mesh, make_primitive, normalize
from optgesture.spec import LoadedSpec

if TYPE_CHECKING:
    from optgesture.shapes.placed import PlacedObject

__all__ = ["Candidate", "Candidates", "shape_candidates"]


@dataclass(frozen=True)
class Candidate:
    """One shape the trace may read as.

    Attributes:
        name: its name (a primitive's name, a catalog entry's, a file's stem).
        mesh: unit largest extent, centred (object frame).
        turned: it takes the object's rotation (else it stays upright in the base frame).
        primitive: it is one of the primitives.

    """

    name: str
    mesh: trimesh.Trimesh
    turned: bool
    primitive: bool

    def T_base(self, T_base_object: np.ndarray, size: float) -> np.ndarray:
        """(4, 4) its pose, scaled to ``size`` [m], at the object's centre."""
        T = np.eye(4)
        T[:3, :3] = (T_base_object[:3, :3] if self.turned else np.eye(3)) * size
        T[:3, 3] = T_base_object[:3, 3]
        return T


@dataclass(frozen=True)
class Candidates:
    """Every candidate, and which is the object.

    Attributes:
        shapes: the candidates (names unique).
        true: the object's name.

    """

    shapes: tuple[Candidate, ...]
    true: str


def _catalog_shapes() -> list[Candidate]:
    out = []
    for e in load_catalog().entries:
        form = e.spec.form
        mesh = e.meshes.get("form") if form is not None and form.mesh is not None else None
        mesh = mesh if mesh is not None else e.meshes.get("outline")
        if mesh is not None:
            out.append(Candidate(e.name, mesh, False, False))
    return out


def _distractor(loaded: LoadedSpec, i: int, item: str) -> Candidate:
    key = f"legibility.distractors[{i}]"
    if item in PRIMITIVES:
        return Candidate(item, make_primitive(item), True, True)
    path = Path(item).expanduser()
    path = path if path.is_absolute() else loaded.base_dir / path
    if path.suffix.lower().lstrip(".") not in MESH_FORMATS:
        raise SpecError(
            loaded.source,
            key,
            f"'{item}' is neither a primitive ({', '.join(PRIMITIVES)}) nor a mesh file "
            f"({', '.join(MESH_FORMATS)})",
        )
    try:
        mesh = normalize(load_mesh(path), 1.0)[0]
    except OptGestureError as exc:
        raise SpecError(loaded.source, key, str(exc)) from None
    return Candidate(path.stem, mesh, False, False)


def shape_candidates(loaded: LoadedSpec, obj: PlacedObject) -> Candidates:
    """The candidates for a spec's object (see the module's docstring).

    Raises:
        SpecError: a distractor that is neither a primitive nor a readable mesh file
            (``legibility.distractors[i]``).

    """
    o = loaded.spec.object
    true = o.primitive if o.primitive is not None else Path(o.mesh or "object").stem
    unit = obj.mesh.copy()
    unit.apply_translation(-unit.bounds.mean(axis=0))
    unit.apply_scale(1.0 / float(unit.extents.max()))
    shapes = {true: Candidate(true, unit, True, o.primitive is not None)}
    for p in PRIMITIVES:
        shapes.setdefault(p, Candidate(p, make_primitive(p), True, True))
    for c in _catalog_shapes():
        shapes.setdefault(c.name, c)
    for i, item in enumerate(loaded.spec.legibility.distractors):
        c = _distractor(loaded, i, item)
        shapes.setdefault(c.name, c)
    return Candidates(tuple(shapes.values()), true)
