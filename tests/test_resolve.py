"""From utterances to catalog categories and named objects; and the bad ones."""

import pytest

from optgesture.errors import LanguageError, NoIconicGesture
from optgesture.front.catalog.catalog import load_catalog
from optgesture.front.language.resolve import resolve

from .utils import ROOT


@pytest.fixture(scope="module")
def catalog():
    return load_catalog()


@pytest.mark.parametrize(
    ("utterance", "category", "named", "how"),
    [
        ("This is a ball", "ball", None, "category"),
        ("These are two boxes.", "box", None, "category"),
        ("Look at the big red tennis ball!", "ball", "tennis ball", "name"),
        ("I found an orb in the garden", "ball", None, "lexicon"),
        ("Here is my coffee mug and a bottle", "mug", "mug", "alias"),
        ("it's a donut", "ring", "donut", "name"),
        ("these are dice", "box", "cube", "alias"),
        ("Look at these stars", "star", "star", "name"),
        ("That is a traffic cone", "cone", "traffic cone", "name"),
        ("This crate is heavy", "box", None, "lexicon"),
        ("Here is a heart for you", "heart", "heart", "name"),
    ],
)
def test_utterance_to_category(catalog, utterance, category, named, how):
    r = resolve(utterance, catalog)
    assert (r.category, r.named.name if r.named else None, r.how) == (category, named, how)
    assert r.keyword.lower() in utterance.lower()  # the stroke goes with a spoken word


def test_caller_names_the_noun(catalog):
    r = resolve("Here is my coffee mug and a bottle", catalog, noun="bottle")
    assert r.category == "bottle" and r.named.name == "bottle"
    with pytest.raises(LanguageError, match="'vase' is not in the utterance"):
        resolve("Here is a bottle", catalog, noun="vase")


def test_unknown_noun_lists_the_nearest(catalog):
    with pytest.raises(LanguageError) as exc:
        resolve("This is a bal", catalog)
    msg = str(exc.value)
    assert "unknown object 'bal'" in msg and "ball" in msg and "\n" not in msg


@pytest.mark.parametrize("utterance", ["", "   ", None, 42])
def test_empty_or_not_text(catalog, utterance):
    with pytest.raises(LanguageError, match="empty"):
        resolve(utterance, catalog)


@pytest.mark.parametrize("utterance", ["Hello, how are you?", "Hmm, well, yes.", "Oh. Erm, sure."])
def test_no_noun_no_gesture(catalog, utterance):
    with pytest.raises(NoIconicGesture, match="^no iconic gesture: .* names no object"):
        resolve(utterance, catalog)


UTTERANCES = [
    tuple(row.split("\t"))
    for row in (ROOT / "benchmarks" / "utterances.tsv").read_text().splitlines()
    if row and not row.startswith("#")
]


def test_benchmark_utterances(catalog):
    """The benchmark's 100 utterances: each finds its noun's category (and the named object
    when the noun names one)."""
    assert len(UTTERANCES) == 100
    for text, noun in UTTERANCES:
        r = resolve(text, catalog)
        assert r.category == catalog.words[noun], text
        if noun in catalog.names:
            assert r.named is catalog.names[noun], text
