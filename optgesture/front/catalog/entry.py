"""One catalog object, loaded: its representations (3D form, 2D outline, use gesture).

Each representation carries what the salience ranking needs of it (its complexity, surface
samples of the unit-size shape) and, for shapes, the unit-size mesh the gesture traces. Errors
are :class:`CatalogError` naming the file and the YAML key (``objects[3].form.mesh``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal, get_args

import numpy as np
import trimesh

from optgesture.errors import CatalogError, MeshError, UnknownNameError
from optgesture.front.catalog.complexity import complexity, front_silhouette
from optgesture.front.catalog.schema import EntrySpec, UseSpec
from optgesture.shapes import PRIMITIVES, load_mesh, make_primitive, normalize

Kind = Literal["form", "outline", "use"]
KINDS: tuple[Kind, ...] = get_args(Kind)
SLAB = 0.02  # thickness of an extruded 2D outline, over its size
REACH_SAMPLES = 24  # unit-size surface samples kept for the reachability factor
USE_STEPS = 20.0  # keyframes played for a use gesture's complexity to reach 1


@dataclass(frozen=True, eq=False)
class Representation:
    """One way to gesture a catalog object.

    Attributes:
        kind: ``form`` (its 3D form), ``outline`` (its 2D outline) or ``use`` (mime using it).
        complexity: how hard it is to trace, in [0, 1] (given in the catalog, else measured;
            ``use``: keyframes played / 20).
        samples: (24, 3) surface samples of the unit-size mesh; for ``use``, the keyframes'
            positions over their extent. Read-only (the catalog is cached).
        mesh: the mesh with unit largest extent, centred (an outline is a thin slab facing
            +x); None for ``use``.

    """

    kind: Kind
    complexity: float
    samples: np.ndarray
    mesh: trimesh.Trimesh | None = None


@dataclass(frozen=True, eq=False)
class Entry:
    """One catalog object, loaded.

    Attributes:
        spec: the entry as written.
        source: its catalog file.
        index: its position in that file (for error keys).
        representations: its representations, in the order ``form``, ``outline``, ``use``
            (those it has).

    """

    spec: EntrySpec
    source: str
    index: int
    representations: tuple[Representation, ...] = ()

    @property
    def name(self) -> str:
        """Its name."""
        return self.spec.name

    @property
    def meshes(self) -> dict[str, trimesh.Trimesh]:
        """Per shape representation (``form``, ``outline``), its unit-size mesh."""
        return {r.kind: r.mesh for r in self.representations if r.mesh is not None}

    def representation(self, kind: str) -> Representation:
        """Its representation of a kind.

        Raises:
            UnknownNameError: it has none of that kind (its kinds are listed).

        """
        for r in self.representations:
            if r.kind == kind:
                return r
        kinds = [r.kind for r in self.representations]
        raise UnknownNameError("representation", kind, f"catalog object '{self.name}'", kinds)

    def file(self, relative: str) -> Path:
        """A path of the entry's catalog, resolved against the catalog's folder."""
        return _catalog_file(self.source, relative)


def _catalog_file(source: str, relative: str) -> Path:
    p = Path(relative).expanduser()
    return p if p.is_absolute() else Path(source).parent / p


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def _outline_mesh(path: Path) -> trimesh.Trimesh:
    """A 2D outline file (SVG, DXF) as a thin slab in the y-z plane, facing +x."""
    loaded = trimesh.load(str(path))
    polys = getattr(loaded, "polygons_full", None)
    if not polys:
        raise MeshError(f"{path} holds no closed outline")
    poly = max(polys, key=lambda p: p.area)
    size = max(np.ptp(np.asarray(poly.exterior.coords), axis=0))
    slab = trimesh.creation.extrude_polygon(poly, SLAB * size)
    # the outline's (x, y) become the base's (-y, z) as seen from +x; the file's y runs down
    # in SVG, so flip it back up
    M = np.array([[0, 0, 1, 0], [-1, 0, 0, 0], [0, -1, 0, 0], [0, 0, 0, 1.0]], float)
    if path.suffix.lower() == ".dxf":
        M[2, 1] = 1.0
    slab.apply_transform(M)
    return slab


def _form_mesh(spec: EntrySpec, source: str, where: str) -> trimesh.Trimesh:
    """The entry's 3D form, unit size (``spec.form`` is set)."""
    assert spec.form is not None
    key = f"{where}.form"
    try:
        if spec.form.primitive is not None:
            key += ".primitive"
            raw = make_primitive(spec.form.primitive, spec.form.params)
        else:
            key += ".mesh"
            assert spec.form.mesh is not None  # the schema asks for one of the two
            path = _catalog_file(source, spec.form.mesh)
            if not path.is_file():
                raise CatalogError(source, key, f"mesh file not found: {path}")
            raw = load_mesh(path)
        return normalize(raw, 1.0)[0]
    except UnknownNameError as exc:
        msg = str(exc) if exc.kind == "primitive" else f"{exc} (primitives: {PRIMITIVES})"
        raise CatalogError(source, key, msg) from None
    except MeshError as exc:
        raise CatalogError(source, key, str(exc)) from None


def _outline(outline: str, source: str, where: str) -> trimesh.Trimesh:
    """The entry's 2D outline as a unit-size slab."""
    key = f"{where}.outline"
    path = _catalog_file(source, outline)
    if not path.is_file():
        raise CatalogError(source, key, f"outline file not found: {path}")
    try:
        return normalize(_outline_mesh(path), 1.0)[0]
    except (MeshError, ValueError, KeyError, ImportError) as exc:
        raise CatalogError(source, key, f"cannot read the outline {path}: {exc}") from None


def _use(use: UseSpec, given: float | None, source: str, where: str) -> Representation:
    """The entry's use gesture: its keyframes' positions over their extent, its complexity."""
    if len({len(k) for k in use.keyframes}) != 1:  # before the array: a ragged one raises
        raise CatalogError(
            source, f"{where}.use.keyframes", "every keyframe needs as many positions"
        )
    kf = np.asarray(use.keyframes, float)
    pts = np.tile(kf.reshape(-1, 3), (use.repeat, 1))
    samples = pts / max(float(np.ptp(pts, axis=0).max()), 1e-6)
    played = given if given is not None else min(1.0, len(kf) * use.repeat / USE_STEPS)
    return Representation("use", played, _read_only(samples))


def _shape(kind: Kind, mesh: trimesh.Trimesh, given: float | None) -> Representation:
    """A shape representation: its measured (or given) complexity and surface samples."""
    measured = given if given is not None else complexity(front_silhouette(mesh))
    samples = trimesh.sample.sample_surface(mesh, REACH_SAMPLES, seed=0)[0]
    return Representation(kind, measured, _read_only(samples), mesh)


def load_entry(spec: EntrySpec, source: str, index: int) -> Entry:
    """Load one catalog object: its shape files, measures and samples.

    Args:
        spec: the entry as written.
        source: its catalog file (shape paths are relative to its folder).
        index: its position in that file (for error keys).

    Raises:
        CatalogError: a shape file is missing or unreadable, an unknown primitive, keyframes
            of unequal lengths (file and key named).

    """
    where = f"objects[{index}]"
    reps: list[Representation] = []
    if spec.form is not None:
        reps.append(_shape("form", _form_mesh(spec, source, where), spec.complexity))
    if spec.outline is not None:
        reps.append(_shape("outline", _outline(spec.outline, source, where), spec.complexity))
    if spec.use is not None:
        reps.append(_use(spec.use, spec.complexity, source, where))
    return Entry(spec, source, index, tuple(reps))
