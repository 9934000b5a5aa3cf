"""Speech timing: the utterance's words, when each is spoken, and the keyword.

Word timings come from the spec (as a TTS engine reports word boundaries) or, failing those,
are estimated from the text at a speaking rate: each word takes time in proportion to its
letters plus one (so short words still take time), scaled so that the utterance averages
``speaking_rate`` words per second, and a comma, semicolon or colon adds :data:`COMMA_PAUSE`
(a full stop, question or exclamation mark :data:`STOP_PAUSE`) after its word.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from optgesture.errors import SpecError

COMMA_PAUSE = 0.15  # [s]
STOP_PAUSE = 0.3  # [s]
_WORD = re.compile(r"[\w'-]+|[,;:.!?]")


@dataclass(frozen=True)
class Word:
    """One spoken word.

    Attributes:
        text: the word as written.
        start: its onset from the start of the utterance [s].
        end: its end [s].

    """

    text: str
    start: float
    end: float


@dataclass(frozen=True)
class Speech:
    """The utterance's word timings and its keyword.

    Attributes:
        words: every word, in order.
        keyword: index of the keyword in ``words``.
        estimated: True when the timings were estimated from the text.

    """

    words: tuple[Word, ...]
    keyword: int
    estimated: bool

    @property
    def onset(self) -> float:
        """When the keyword starts [s from the utterance's start]."""
        return self.words[self.keyword].start

    @property
    def end(self) -> float:
        """When the utterance ends [s]."""
        return self.words[-1].end


def normalize(word: str) -> str:
    """A word for matching: lower case, without surrounding punctuation."""
    return word.strip(".,;:!?\"'()[]").lower()


def estimate(text: str, rate: float) -> list[Word]:
    """Word timings estimated from the text at ``rate`` words per second."""
    tokens = _WORD.findall(text)
    words = [t for t in tokens if t not in ",;:.!?"]
    if not words:
        return []
    unit = len(words) / rate / sum(len(w) + 1 for w in words)  # [s per letter]
    out, t = [], 0.0
    for tok in tokens:
        if tok in ",;:":
            t += COMMA_PAUSE
        elif tok in ".!?":
            t += STOP_PAUSE
        else:
            d = unit * (len(tok) + 1)
            out.append(Word(tok, t, t + d))
            t += d
    return out


def speech_from_spec(timing, source: str) -> Speech | None:
    """The spec's speech timing (``timing.utterance``, ``timing.words``, ``timing.keyword``).

    Returns None when the spec gives no keyword.

    Raises:
        SpecError: words out of order or overlapping, a keyword that is not spoken, an
            utterance with no words, words and utterance that disagree.

    """
    if timing.keyword is None:
        for key in ("utterance", "words"):
            if getattr(timing, key) is not None:
                raise SpecError(source, "timing.keyword", f"timing.{key} needs a keyword")
        return None
    estimated = timing.words is None
    if timing.words is not None:
        words = [Word(w.word, w.start, w.end) for w in timing.words]
        for i, w in enumerate(words):
            if w.end < w.start:
                raise SpecError(
                    source,
                    f"timing.words[{i}].end",
                    f"'{w.text}' ends ({w.end} s) before it starts ({w.start} s)",
                )
            if i and w.start < words[i - 1].end - 1e-9:
                raise SpecError(
                    source,
                    f"timing.words[{i}].start",
                    f"word timings out of order: '{w.text}' starts at {w.start} s, before "
                    f"'{words[i - 1].text}' ends at {words[i - 1].end} s",
                )
        if timing.utterance is not None:
            said = [normalize(t) for t in _WORD.findall(timing.utterance) if normalize(t)]
            if said != [normalize(w.text) for w in words]:
                raise SpecError(source, "timing.words", "the words do not spell timing.utterance")
    else:
        if timing.utterance is None:
            raise SpecError(
                source, "timing.utterance", "a keyword needs timing.utterance or timing.words"
            )
        words = estimate(timing.utterance, timing.speaking_rate)
        if not words:
            raise SpecError(source, "timing.utterance", "the utterance has no words")
    names = [normalize(w.text) for w in words]
    key = normalize(timing.keyword)
    if key not in names:
        raise SpecError(
            source,
            "timing.keyword",
            f"keyword '{timing.keyword}' is not in the utterance; its words are: "
            f"{', '.join(names)}",
        )
    return Speech(tuple(words), names.index(key), estimated)
