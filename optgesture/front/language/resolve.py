"""From an utterance to a catalog category (or one named object).

The noun phrases (:mod:`optgesture.front.language.nouns`) are tried in order, the presented one
first: the phrase's last two words, then its head, as an object's name or alias (that object
alone is a candidate: "a tennis ball"), else as a category word (the category's name, or a
lexicon synonym or hypernym: "an orb" -> ball). The caller may name the noun instead.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from optgesture.errors import LanguageError, NoIconicGesture, short_repr
from optgesture.front.catalog.catalog import Catalog, Entry
from optgesture.front.language.lexicon import singular
from optgesture.front.language.nouns import NounPhrase, noun_phrases, words_of


@dataclass(frozen=True)
class Resolution:
    """What an utterance presents.

    Attributes:
        utterance: the text.
        phrases: its noun phrases (presented first).
        phrase: the phrase that resolved.
        word: the word or compound that matched.
        category: the category.
        named: the one object the phrase names, or None (any of the category).
        how: ``name``, ``alias``, ``category`` or ``lexicon``.
        keyword: the spoken word the stroke goes with (the phrase's head as written).

    """

    utterance: str
    phrases: tuple[NounPhrase, ...]
    phrase: NounPhrase
    word: str
    category: str
    named: Entry | None
    how: str
    keyword: str


def _match(catalog: Catalog, word: str) -> tuple[str, Entry | None, str] | None:
    w = " ".join(word.lower().split())
    for cand in (w, " ".join([*w.split()[:-1], singular(w.split()[-1])])):
        if cand in catalog.names:
            e = catalog.names[cand]
            how = "name" if cand == e.spec.name.lower() else "alias"
            return e.spec.category, e, how
        if cand in catalog.words:
            cat = catalog.words[cand]
            return cat, None, "category" if cand == cat else "lexicon"
    return None


def resolve(utterance: str, catalog: Catalog, noun: str | None = None) -> Resolution:
    """The category (or object) an utterance presents.

    Args:
        utterance: what the robot is about to say.
        catalog: the known objects.
        noun: the noun to gesture, when the caller knows it (it must occur in the utterance).

    Raises:
        NoIconicGesture: no noun at all (a LanguageError; not a mistake: no gesture).
        LanguageError: an empty utterance, a noun that names nothing known (the nearest
            known words are listed), or ``noun`` not spoken.

    """
    if not isinstance(utterance, str) or not utterance.strip():
        raise LanguageError("the utterance is empty: there is nothing to gesture")
    phrases = noun_phrases(utterance)
    if noun is not None:
        spoken = [w.lower() for w in words_of(utterance)]
        key = noun.lower().split()
        if not all(k in spoken or singular(k) in map(singular, spoken) for k in key):
            raise LanguageError(f"noun '{noun}' is not in the utterance '{utterance}'")
        found = _match(catalog, noun)
        if found is None:
            raise LanguageError(_unknown(noun, catalog))
        head = singular(key[-1])
        phrase = next((p for p in phrases if p.head == head), None) or NounPhrase(
            tuple(noun.split()), head, None, 0, False, None, True
        )
        return Resolution(
            utterance, tuple(phrases), phrase, noun, found[0], found[1], found[2], phrase.words[-1]
        )
    if not phrases:
        raise NoIconicGesture(
            f"no iconic gesture: {short_repr(utterance)} names no object (no noun)"
        )
    for p in phrases:
        for word in ([p.compound] if p.compound else []) + [p.words[-1]]:
            found = _match(catalog, word)
            if found is not None:
                return Resolution(
                    utterance, tuple(phrases), p, word, found[0], found[1], found[2], p.words[-1]
                )
    raise LanguageError(_unknown(phrases[0].words[-1], catalog))


def _unknown(word: str, catalog: Catalog) -> str:
    near = difflib.get_close_matches(singular(word.lower()), list(catalog.words), n=5, cutoff=0.5)
    cats = sorted({catalog.words[w] for w in near})
    hint = (
        f"nearest known: {', '.join(near)} (categories {', '.join(cats)})"
        if near
        else (f"known categories: {', '.join(catalog.categories)}")
    )
    return f"unknown object '{word}': the catalog has nothing by that name; {hint}"
