"""Words: plural to singular, and the bundled lexicon of synonyms and hypernyms.

``optgesture/data/catalog/lexicon.yaml`` maps each category to words that name it without
being an object's name or alias ("sphere", "orb" -> ball). Plurals are reduced by English
rules with a table of exceptions; both the word and its singular are looked up.
"""

from __future__ import annotations

import functools
from pathlib import Path

import yaml

LEXICON = Path(__file__).resolve().parents[2] / "data" / "catalog" / "lexicon.yaml"

IRREGULAR = {
    "dice": "die",
    "knives": "knife",
    "leaves": "leaf",
    "loaves": "loaf",
    "shelves": "shelf",
    "wolves": "wolf",
    "people": "person",
    "mice": "mouse",
    "geese": "goose",
    "teeth": "tooth",
    "feet": "foot",
    "children": "child",
    "tori": "torus",
    "cacti": "cactus",
    "vertices": "vertex",
}
NOT_PLURAL = {"glass", "bus", "torus", "cactus", "news", "lens", "compass", "bonus", "canvas"}


def singular(word: str) -> str:
    """The singular of an English noun (lower case in, lower case out)."""
    w = word.lower()
    if w in IRREGULAR:
        return IRREGULAR[w]
    if w in NOT_PLURAL or len(w) < 3 or not w.endswith("s") or w.endswith("ss"):
        return w
    if w.endswith("ies") and len(w) > 4:
        return w[:-3] + "y"
    if w.endswith(("ches", "shes", "xes", "zes", "sses", "oes")):
        return w[:-2]
    return w[:-1]


@functools.lru_cache(maxsize=1)
def lexicon_words() -> dict[str, str]:
    """Every lexicon word -> its category."""
    data = yaml.safe_load(LEXICON.read_text(encoding="utf-8")) or {}
    return {w.lower(): cat for cat, words in data.items() for w in words}
