"""Plural to singular, for English nouns.

Plurals are reduced by English rules with a table of exceptions (:data:`IRREGULAR`) and of
words that end in ``s`` without being plural (:data:`NOT_PLURAL`). The resolver looks up both
the word and its singular in the catalog.
"""

from __future__ import annotations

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
    """The singular of an English noun.

    Args:
        word: a noun, singular or plural, any case.

    Returns:
        Its singular, lower case ("Boxes" -> "box", "dice" -> "die", "glass" -> "glass").

    """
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
