"""From an utterance to a catalog category (or one named object).

The noun phrases (:mod:`optgesture.front.language.nouns`) are tried in order, the presented one
first: the phrase's last two words, then its head, as an object's name or alias (that object
alone is a candidate: "a tennis ball"), else as a category word (the category's name, or a
lexicon synonym or hypernym: "an orb" -> ball). The caller may name the noun instead.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass
from typing import Literal

from optgesture.errors import LanguageError, NoIconicGesture, short_repr
from optgesture.front.catalog.catalog import Catalog
from optgesture.front.catalog.entry import Entry
from optgesture.front.language.nouns import NounPhrase, noun_phrases, words_of
from optgesture.front.language.plural import singular

How = Literal["name", "alias", "category", "lexicon"]


@dataclass(frozen=True)
class Match:
    """A word found in the catalog.

    Attributes:
        category: the category it names.
        named: the one object it names, or None (a category word).
        how: ``name`` or ``alias`` (an object's), ``category`` (the category's own name) or
            ``lexicon`` (a synonym or hypernym of the bundled lexicon).

    """

    category: str
    named: Entry | None
    how: How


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
    how: How
    keyword: str


def match(catalog: Catalog, word: str) -> Match | None:
    """The word (or, failing it, the word with its last word singular) in the catalog."""
    w = " ".join(word.lower().split())
    for cand in (w, " ".join([*w.split()[:-1], singular(w.split()[-1])])):
        if cand in catalog.names:
            e = catalog.names[cand]
            return Match(e.spec.category, e, "name" if cand == e.spec.name.lower() else "alias")
        if cand in catalog.words:
            cat = catalog.words[cand]
            return Match(cat, None, "category" if cand == cat else "lexicon")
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
    phrases = tuple(noun_phrases(utterance))
    if noun is not None:
        return _resolve_noun(utterance, phrases, catalog, noun)
    if not phrases:
        raise NoIconicGesture(
            f"no iconic gesture: {short_repr(utterance)} names no object (no noun)"
        )
    for p in phrases:
        for word in ([p.compound] if p.compound else []) + [p.words[-1]]:
            found = match(catalog, word)
            if found is not None:
                return _resolution(utterance, phrases, p, word, found)
    raise LanguageError(_unknown(phrases[0].words[-1], catalog))


def _resolve_noun(
    utterance: str, phrases: tuple[NounPhrase, ...], catalog: Catalog, noun: str
) -> Resolution:
    """The resolution of the noun the caller names (it must be spoken)."""
    spoken = [w.lower() for w in words_of(utterance)]
    key = noun.lower().split()
    if not all(k in spoken or singular(k) in map(singular, spoken) for k in key):
        raise LanguageError(f"noun '{noun}' is not in the utterance '{utterance}'")
    found = match(catalog, noun)
    if found is None:
        raise LanguageError(_unknown(noun, catalog))
    head = singular(key[-1])
    phrase = next((p for p in phrases if p.head == head), None) or NounPhrase(
        words=tuple(noun.split()),
        head=head,
        compound=None,
        start=0,
        plural=False,
        count=None,
        presented=True,
    )
    return _resolution(utterance, phrases, phrase, noun, found)


def _resolution(
    utterance: str, phrases: tuple[NounPhrase, ...], phrase: NounPhrase, word: str, found: Match
) -> Resolution:
    return Resolution(
        utterance=utterance,
        phrases=phrases,
        phrase=phrase,
        word=word,
        category=found.category,
        named=found.named,
        how=found.how,
        keyword=phrase.words[-1],
    )


def _unknown(word: str, catalog: Catalog) -> str:
    near = difflib.get_close_matches(singular(word.lower()), list(catalog.words), n=5, cutoff=0.5)
    cats = sorted({catalog.words[w] for w in near})
    hint = (
        f"nearest known: {', '.join(near)} (categories {', '.join(cats)})"
        if near
        else (f"known categories: {', '.join(catalog.categories)}")
    )
    return f"unknown object '{word}': the catalog has nothing by that name; {hint}"
