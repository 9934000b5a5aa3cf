"""Speech timing: estimated and given word timings, the keyword, and their errors."""

import numpy as np
import pytest

from optgesture.errors import SpecError
from optgesture.spec.timing import TimingSpec
from optgesture.timing.speech import COMMA_PAUSE, STOP_PAUSE, estimate, speech_from_spec

TEXT = "This is a ball, and it is round."


def test_estimate_at_the_speaking_rate():
    words = estimate(TEXT, 2.5)
    assert [w.text for w in words] == ["This", "is", "a", "ball", "and", "it", "is", "round"]
    starts = np.array([w.start for w in words])
    ends = np.array([w.end for w in words])
    assert np.all(ends > starts) and np.all(starts[1:] >= ends[:-1] - 1e-12)
    speaking = float(np.sum(ends - starts))
    assert np.isclose(speaking, len(words) / 2.5)  # 2.5 words per second of speech
    assert np.isclose(words[4].start - words[3].end, COMMA_PAUSE)  # the comma after "ball"
    # longer words take longer
    assert words[3].end - words[3].start > words[2].end - words[2].start
    assert np.isclose(ends[-1], speaking + COMMA_PAUSE)  # the final stop adds after the end
    assert STOP_PAUSE > 0


def test_keyword_onset_from_given_words():
    spec = TimingSpec(
        keyword="Ball",
        words=[
            {"word": "this", "start": 0.0, "end": 0.2},
            {"word": "is", "start": 0.25, "end": 0.4},
            {"word": "a", "start": 0.4, "end": 0.5},
            {"word": "ball!", "start": 0.55, "end": 0.9},
        ],
    )
    sp = speech_from_spec(spec, "s.yaml")
    assert sp.onset == 0.55 and sp.end == 0.9 and not sp.estimated and sp.keyword == 3


@pytest.mark.parametrize(
    ("timing", "key", "words"),
    [
        ({"utterance": TEXT, "keyword": "cube"}, "timing.keyword", ("cube", "ball, and")),
        (
            {
                "keyword": "ball",
                "words": [
                    {"word": "a", "start": 0.5, "end": 0.7},
                    {"word": "ball", "start": 0.6, "end": 0.9},
                ],
            },
            "timing.words[1].start",
            ("out of order",),
        ),
        (
            {"keyword": "ball", "words": [{"word": "ball", "start": 0.5, "end": 0.2}]},
            "timing.words[0].end",
            ("before",),
        ),
        ({"keyword": "ball"}, "timing.utterance", ("needs",)),
        ({"utterance": TEXT}, "timing.keyword", ("needs a keyword",)),
        (
            {
                "utterance": "a cube",
                "keyword": "ball",
                "words": [
                    {"word": "a", "start": 0, "end": 0.1},
                    {"word": "ball", "start": 0.1, "end": 0.5},
                ],
            },
            "timing.words",
            ("do not spell",),
        ),
    ],
)
def test_bad_speech_timing(timing, key, words):
    with pytest.raises(SpecError) as exc:
        speech_from_spec(TimingSpec(**timing), "s.yaml")
    assert exc.value.key == key
    for w in words:
        assert w in str(exc.value)
    assert "\n" not in str(exc.value)
