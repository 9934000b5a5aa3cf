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

from optgesture.front.language.lexicon import singular

_TOKEN = re.compile(r"[A-Za-z][A-Za-z'-]*|\d+|[.,;:!?]")
DETERMINERS = {
    "a",
    "an",
    "the",
    "this",
    "that",
    "these",
    "those",
    "my",
    "your",
    "his",
    "her",
    "its",
    "our",
    "their",
    "some",
    "any",
    "each",
    "every",
    "another",
    "no",
    "such",
}
NUMBERS = {
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "several",
    "many",
    "few",
    "both",
    "all",
}
# subject pronouns: the word after one is its verb ("she brought the guitar")
SUBJECTS = {"i", "you", "we", "they", "he", "she", "it"}
# adverbs (of time, place, degree) that end a noun phrase: "a guitar yesterday" is a guitar
ADVERBS = {
    "yesterday",
    "today",
    "tomorrow",
    "tonight",
    "now",
    "then",
    "again",
    "soon",
    "later",
    "ago",
    "once",
    "twice",
    "always",
    "never",
    "often",
    "sometimes",
    "already",
    "still",
    "yet",
    "really",
    "quite",
    "almost",
    "together",
    "everywhere",
    "anyway",
    "home",
    "away",
    "back",
}
# interjections and discourse markers: "Hmm, well, yes." has no noun (hmmm, ummm: fillers)
INTERJECTIONS = set(
    "hmm hm mhm uh uhm um er erm ah aha oh ooh wow well okay ok yeah yep yup nope nah hey "
    "sure thanks thank sorry oops alright bye goodbye".split()
)
_FILLER = re.compile(r"h+m+|m+h*m+|u+h+m*|u+m+|e+r+m*|a+h+|o+h+")
FUNCTION = (
    {
        "is",
        "are",
        "was",
        "were",
        "be",
        "been",
        "am",
        "it",
        "it's",
        "this's",
        "here",
        "there",
        "and",
        "or",
        "but",
        "with",
        "of",
        "in",
        "on",
        "at",
        "to",
        "for",
        "from",
        "by",
        "like",
        "than",
        "as",
        "that's",
        "which",
        "who",
        "what",
        "where",
        "when",
        "how",
        "i",
        "you",
        "we",
        "they",
        "he",
        "she",
        "me",
        "him",
        "them",
        "us",
        "look",
        "see",
        "have",
        "has",
        "had",
        "do",
        "does",
        "did",
        "can",
        "could",
        "will",
        "would",
        "shall",
        "should",
        "may",
        "might",
        "must",
        "not",
        "very",
        "so",
        "too",
        "also",
        "just",
        "up",
        "down",
        "out",
        "about",
        "over",
        "under",
        "found",
        "got",
        "made",
        "bought",
        "want",
        "wants",
        "give",
        "show",
        "hold",
        "take",
        "let's",
        "let",
        "please",
        "yes",
        "hi",
        "hello",
    }
    | DETERMINERS
    | NUMBERS
    | ADVERBS
    | INTERJECTIONS
)
# function words that are nouns after a determiner ("a can", "the present", "a block")
AMBIGUOUS = {
    "well",
    "can",
    "will",
    "may",
    "might",
    "must",
    "found",
    "show",
    "hold",
    "look",
    "take",
    "give",
    "present",
    "made",
    "got",
}
PRESENTATIVES = (
    ("this", "is"),
    ("that", "is"),
    ("these", "are"),
    ("those", "are"),
    ("here", "is"),
    ("here", "are"),
    ("it", "is"),
    ("there", "is"),
    ("there", "are"),
    ("look", "at"),
    ("this's",),
    ("it's",),
    ("that's",),
    ("here's",),
    ("there's",),
)
COUNTS = {
    "one": 1,
    "two": 2,
    "three": 3,
    "four": 4,
    "five": 5,
    "six": 6,
    "seven": 7,
    "eight": 8,
    "nine": 9,
    "ten": 10,
}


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
    """Every noun phrase of an utterance, the presented one(s) first, then in order."""
    toks = words_of(utterance)
    low = ["hmm" if _FILLER.fullmatch(t.lower()) else t.lower() for t in toks]
    phrases: list[NounPhrase] = []
    i = 0
    presented_at = set()
    for j in range(len(low)):
        for pat in PRESENTATIVES:
            if tuple(low[j : j + len(pat)]) == pat:
                presented_at.add(j + len(pat))

    def content(j: int) -> bool:
        if not low[j][0].isalpha():
            return False
        if j > 0 and low[j - 1] in SUBJECTS:  # "we played ...": a verb follows its subject
            return False
        if low[j] not in FUNCTION:
            return True
        after_det = j > 0 and (low[j - 1] in DETERMINERS or low[j - 1] in NUMBERS)
        return low[j] in AMBIGUOUS and after_det

    while i < len(toks):
        if not content(i):
            i += 1
            continue
        k = i + 1
        while k < len(toks) and low[k][0].isalpha():
            if low[k] in FUNCTION:
                # "a soda can." : an ambiguous word ends a phrase when no content word follows
                nxt = low[k + 1] if k + 1 < len(toks) else "."
                if not (low[k] in AMBIGUOUS and (not nxt[0].isalpha() or nxt in FUNCTION)):
                    break
            k += 1
        run = toks[i:k]
        # what came before: determiners and numbers up to a presentative
        b = i
        count = None
        while b > 0 and (
            low[b - 1] in DETERMINERS or low[b - 1] in NUMBERS or low[b - 1].isdigit()
        ):
            b -= 1
            w = low[b]
            count = int(w) if w.isdigit() else COUNTS.get(w, count)
        head_raw = run[-1].lower()
        head = singular(head_raw)
        compound = f"{run[-2].lower()} {head}" if len(run) > 1 else None
        phrases.append(
            NounPhrase(
                words=tuple(run),
                head=head,
                compound=compound,
                start=i,
                plural=head != head_raw,
                count=count,
                presented=b in presented_at or i in presented_at,
            )
        )
        i = k
    return sorted(phrases, key=lambda p: (not p.presented, p.start))
