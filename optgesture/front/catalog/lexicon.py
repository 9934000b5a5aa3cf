"""The bundled lexicon: words that name a category without being an object's name or alias.

``optgesture/data/catalog/lexicon.yaml`` maps each category to its synonyms and hypernyms
("sphere", "orb" -> ball). The catalog adds them to its words (for the categories it has); the
language front looks words up there. It lives with the catalog, below the language front, so
that loading a catalog never imports the language front.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from pathlib import Path
from types import MappingProxyType

import yaml

LEXICON = Path(__file__).resolve().parents[2] / "data" / "catalog" / "lexicon.yaml"


@functools.lru_cache(maxsize=1)
def lexicon_words() -> Mapping[str, str]:
    """Every lexicon word (lower case) -> its category (read-only: the table is cached)."""
    data = yaml.safe_load(LEXICON.read_text(encoding="utf-8")) or {}
    return MappingProxyType({w.lower(): cat for cat, words in data.items() for w in words})
