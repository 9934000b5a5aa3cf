"""Loading, merging and validating object catalogs; each entry's shapes and measures.

The bundled catalog (``optgesture/data/catalog/catalog.yaml``) is always loaded first; user
catalog files are merged after it, in order. A name (or alias) may be defined once across all
files; shape files must exist and load. Errors are :class:`CatalogError` naming the file and
the YAML key (``objects[3].form.mesh``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

from optgesture.errors import CatalogError, MeshError, UnknownNameError
from optgesture.front.catalog.complexity import complexity, front_silhouette
from optgesture.front.catalog.schema import CatalogFile, EntrySpec
from optgesture.shapes import PRIMITIVES, load_mesh, make_primitive, normalize
from optgesture.spec.load import read_yaml, validate_model

BUNDLED = Path(__file__).resolve().parents[2] / "data" / "catalog" / "catalog.yaml"
SLAB = 0.02  # thickness of an extruded 2D outline, over its size
REACH_SAMPLES = 24  # unit-size surface samples kept for the reachability factor


@dataclass(frozen=True, eq=False)
class Entry:
    """One catalog object, loaded.

    Attributes:
        spec: the entry as written.
        source: its catalog file.
        index: its position in that file (for error keys).
        meshes: per representation (``form``, ``outline``), its mesh with unit largest
            extent, centred; an outline is a thin slab facing +x.
        complexity: per representation, its complexity in [0, 1] (``use``: keyframes
            played / 20).
        samples: per representation, (24, 3) surface samples of the unit mesh; for ``use``,
            the keyframes' positions over their extent.

    """

    spec: EntrySpec
    source: str
    index: int
    meshes: dict[str, trimesh.Trimesh] = field(default_factory=dict)
    complexity: dict[str, float] = field(default_factory=dict)
    samples: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def name(self) -> str:
        """Its name."""
        return self.spec.name

    def file(self, relative: str) -> Path:
        """A path of the entry's catalog, resolved against the catalog's folder."""
        p = Path(relative).expanduser()
        return p if p.is_absolute() else Path(self.source).parent / p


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


def _load_entry(spec: EntrySpec, source: str, index: int) -> Entry:
    entry = Entry(spec, source, index)
    where = f"objects[{index}]"
    if spec.form is not None:
        key = f"{where}.form"
        try:
            if spec.form.primitive is not None:
                key += ".primitive"
                raw = make_primitive(spec.form.primitive, spec.form.params)
            else:
                key += ".mesh"
                path = entry.file(spec.form.mesh)  # type: ignore[arg-type]
                if not path.is_file():
                    raise CatalogError(source, key, f"mesh file not found: {path}")
                raw = load_mesh(path)
            entry.meshes["form"] = normalize(raw, 1.0)[0]
        except UnknownNameError as exc:
            msg = str(exc) if exc.kind == "primitive" else f"{exc} (primitives: {PRIMITIVES})"
            raise CatalogError(source, key, msg) from None
        except MeshError as exc:
            raise CatalogError(source, key, str(exc)) from None
    if spec.outline is not None:
        key = f"{where}.outline"
        path = entry.file(spec.outline)
        if not path.is_file():
            raise CatalogError(source, key, f"outline file not found: {path}")
        try:
            entry.meshes["outline"] = normalize(_outline_mesh(path), 1.0)[0]
        except (MeshError, ValueError, KeyError, ImportError) as exc:
            raise CatalogError(source, key, f"cannot read the outline {path}: {exc}") from None
    if spec.use is not None:
        kf = np.asarray(spec.use.keyframes, float)
        if len({len(k) for k in spec.use.keyframes}) != 1:
            raise CatalogError(
                source, f"{where}.use.keyframes", "every keyframe needs as many positions"
            )
        pts = np.tile(kf.reshape(-1, 3), (spec.use.repeat, 1))
        entry.samples["use"] = pts / max(float(np.ptp(pts, axis=0).max()), 1e-6)
        entry.complexity["use"] = (
            spec.complexity
            if spec.complexity is not None
            else min(1.0, len(kf) * spec.use.repeat / 20.0)
        )
    for rep, mesh in entry.meshes.items():
        entry.complexity[rep] = (
            spec.complexity if spec.complexity is not None else complexity(front_silhouette(mesh))
        )
        entry.samples[rep] = trimesh.sample.sample_surface(mesh, REACH_SAMPLES, seed=0)[0]
    return entry


@dataclass(frozen=True, eq=False)
class Catalog:
    """Every known object, by name and by category.

    Attributes:
        entries: in load order (bundled first).
        words: every name, alias and (via the lexicon) category word -> category.
        names: every name and alias -> its entry.

    """

    entries: tuple[Entry, ...]
    words: dict[str, str]
    names: dict[str, Entry]

    @property
    def categories(self) -> list[str]:
        """The categories, sorted."""
        return sorted({e.spec.category for e in self.entries})

    def in_category(self, category: str) -> list[Entry]:
        """The entries of a category, in load order."""
        return [e for e in self.entries if e.spec.category == category]


def _key(word: str) -> str:
    return " ".join(word.lower().split())


def _load_file(path: Path) -> list[Entry]:
    data = read_yaml(path, CatalogError)
    spec = validate_model(CatalogFile, data, str(path), CatalogError)
    return [_load_entry(e, str(path), i) for i, e in enumerate(spec.objects)]


@functools.lru_cache(maxsize=8)
def _cached(paths: tuple[str, ...]) -> Catalog:
    return build_catalog([BUNDLED, *map(Path, paths)])


def build_catalog(paths: list[Path]) -> Catalog:
    """Load and merge catalog files (no cache); see :func:`load_catalog`."""
    from optgesture.front.language.lexicon import lexicon_words

    entries: list[Entry] = []
    names: dict[str, Entry] = {}
    for path in paths:
        if not Path(path).is_file():
            raise CatalogError(str(path), "", "catalog file not found")
        for e in _load_file(Path(path)):
            for i, word in enumerate([e.spec.name, *e.spec.aliases]):
                k = _key(word)
                if k in names:
                    other = names[k]
                    key = f"objects[{e.index}]." + ("name" if i == 0 else f"aliases[{i - 1}]")
                    raise CatalogError(
                        e.source,
                        key,
                        f"'{word}' is already the name or an alias of '{other.name}' "
                        f"({other.source})",
                    )
                names[k] = e
            entries.append(e)
    words = {k: e.spec.category for k, e in names.items()}
    categories = {e.spec.category for e in entries}
    words.update({c: c for c in categories})
    for word, category in lexicon_words().items():
        if category in categories:
            words.setdefault(word, category)
    return Catalog(tuple(entries), words, names)


def load_catalog(paths: list[str | Path] | tuple = ()) -> Catalog:
    """The bundled catalog merged with user catalog files (cached per list of paths).

    Raises:
        CatalogError: a file is missing or malformed, a name or alias is defined twice, a
            shape file is missing or unreadable (file and key named).

    """
    return _cached(tuple(str(Path(p).resolve()) for p in paths))
