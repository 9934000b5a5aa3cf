"""Loading, merging and validating object catalogs (each entry: :mod:`.entry`).

The bundled catalog (``optgesture/data/catalog/catalog.yaml``) is always loaded first; user
catalog files are merged after it, in order. A name (or alias) may be defined once across all
files; shape files must exist and load. Errors are :class:`CatalogError` naming the file and
the YAML key (``objects[3].form.mesh``).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType

from optgesture.errors import CatalogError
from optgesture.front.catalog.entry import Entry, load_entry
from optgesture.front.catalog.lexicon import lexicon_words
from optgesture.front.catalog.schema import CatalogFile
from optgesture.spec.load import read_yaml, validate_model

BUNDLED = Path(__file__).resolve().parents[2] / "data" / "catalog" / "catalog.yaml"


@dataclass(frozen=True, eq=False)
class Catalog:
    """Every known object, by name and by category.

    Attributes:
        entries: in load order (bundled first).
        words: every name, alias and (via the lexicon) category word -> category (read-only:
            catalogs are cached).
        names: every name and alias -> its entry (read-only).

    """

    entries: tuple[Entry, ...]
    words: Mapping[str, str]
    names: Mapping[str, Entry]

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
    return [load_entry(e, str(path), i) for i, e in enumerate(spec.objects)]


@functools.lru_cache(maxsize=8)
def _cached(paths: tuple[str, ...]) -> Catalog:
    return build_catalog([BUNDLED, *map(Path, paths)])


def build_catalog(paths: Sequence[str | Path]) -> Catalog:
    """Load and merge catalog files (no cache); see :func:`load_catalog`.

    Args:
        paths: the catalog files, in order (:func:`load_catalog` puts :data:`BUNDLED` first).

    Raises:
        CatalogError: a file is missing or malformed, a name or alias is defined twice, a
            shape file is missing or unreadable (file and key named).

    """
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
    return Catalog(tuple(entries), MappingProxyType(words), MappingProxyType(names))


def load_catalog(paths: Sequence[str | Path] = ()) -> Catalog:
    """The bundled catalog merged with user catalog files (cached per list of paths).

    Args:
        paths: user catalog files, merged after the bundled one in order.

    Raises:
        CatalogError: a file is missing or malformed, a name or alias is defined twice, a
            shape file is missing or unreadable (file and key named).

    """
    return _cached(tuple(str(Path(p).resolve()) for p in paths))
