"""Noun phrases of an utterance, and which one is being presented.

No tagger is needed for the sentences gestures go with: a noun phrase is a run of content
words after a determiner, a number or the start of a clause, ending at a function word or
punctuation; its head is its last word (English noun phrases are head-final: "a big red
ball" -> ball), and its last two words may form a compound ("tennis ball"). The phrase that
follows a presentative ("this is", "these are", "here is", "look at", "it's") is the one
presented; otherwise the first. Interjections and fillers ("hmm", "well", "yes", "ummm") are
no nouns: "Hmm, well, yes." has none, and no iconic gesture goes with it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from optgesture.front.language.plural import singular
from optgesture.front.language.words import (
    AMBIGUOUS,
    COUNTS,
    DETERMINERS,
    FILLER,
    FUNCTION,
    NUMBERS,
    PRESENTATIVES,
    SUBJECTS,
)

_TOKEN = re.compile(r"[A-Za-z][A-Za-z'-]*|\d+|[.,;:!?]")


@dataclass(frozen=True)
class NounPhrase:
    """A noun phrase.

    Attributes:
        words: its content words, as written.
        head: the head noun, singular, lower case.
        compound: the last two words, singular head ("tennis ball"), or None.
        start: index of its first word among the utterance's words.
        plural: the head was plural.
        count: a number before it ("two boxes" -> 2), or None.
        presented: it follows a presentative ("this is ...").

    """

    words: tuple[str, ...]
    head: str
    compound: str | None
    start: int
    plural: bool
    count: int | None
    presented: bool


def words_of(utterance: str) -> list[str]:
    """The utterance's tokens: words, numbers and punctuation."""
    return _TOKEN.findall(utterance)


def noun_phrases(utterance: str) -> list[NounPhrase]:
    """Every noun phrase of an utterance, the presented one(s) first, then in order.

    Args:
        utterance: the text.

    Returns:
        The phrases; none when it has no noun ("Hmm, well, yes.").

    """
    toks = words_of(utterance)
    low = ["hmm" if FILLER.fullmatch(t.lower()) else t.lower() for t in toks]
    presented_at = _after_presentatives(low)
    phrases: list[NounPhrase] = []
    i = 0
    while i < len(toks):
        if not _is_content(low, i):
            i += 1
            continue
        k = _phrase_end(low, i)
        phrases.append(_phrase(toks, low, i, k, presented_at))
        i = k
    return sorted(phrases, key=lambda p: (not p.presented, p.start))


def _after_presentatives(low: list[str]) -> set[int]:
    """The word indices right after a presentative ("this is" ... -> the index of "...")."""
    presented_at = set()
    for j in range(len(low)):
        for pat in PRESENTATIVES:
            if tuple(low[j : j + len(pat)]) == pat:
                presented_at.add(j + len(pat))
    return presented_at


def _is_content(low: list[str], j: int) -> bool:
    """Word ``j`` (of the lower-case tokens) can start a noun phrase."""
    if not low[j][0].isalpha():
        return False
    if j > 0 and low[j - 1] in SUBJECTS:  # "we played ...": a verb follows its subject
        return False
    if low[j] not in FUNCTION:
        return True
    after_det = j > 0 and (low[j - 1] in DETERMINERS or low[j - 1] in NUMBERS)
    return low[j] in AMBIGUOUS and after_det


def _phrase_end(low: list[str], i: int) -> int:
    """One past the last word of the phrase that starts at word ``i``."""
    k = i + 1
    while k < len(low) and low[k][0].isalpha():
        if low[k] in FUNCTION:
            # "a soda can." : an ambiguous word ends a phrase when no content word follows
            nxt = low[k + 1] if k + 1 < len(low) else "."
            if not (low[k] in AMBIGUOUS and (not nxt[0].isalpha() or nxt in FUNCTION)):
                break
        k += 1
    return k


def _phrase(toks: list[str], low: list[str], i: int, k: int, presented_at: set[int]) -> NounPhrase:
    """The phrase of words ``i`` to ``k`` (excluded), with its count and whether presented."""
    run = toks[i:k]
    # what came before: determiners and numbers up to a presentative
    b = i
    count = None
    while b > 0 and (low[b - 1] in DETERMINERS or low[b - 1] in NUMBERS or low[b - 1].isdigit()):
        b -= 1
        w = low[b]
        count = int(w) if w.isdigit() else COUNTS.get(w, count)
    head_raw = run[-1].lower()
    head = singular(head_raw)
    return NounPhrase(
        words=tuple(run),
        head=head,
        compound=f"{run[-2].lower()} {head}" if len(run) > 1 else None,
        start=i,
        plural=head != head_raw,
        count=count,
        presented=b in presented_at or i in presented_at,
    )
