"""Noun phrases: determiners, adjectives, plurals, counts, and the presented one."""

import pytest

from optgesture.front.language.nouns import noun_phrases
from optgesture.front.language.plural import singular


@pytest.mark.parametrize(
    ("word", "one"),
    [
        ("balls", "ball"),
        ("boxes", "box"),
        ("dice", "die"),
        ("cherries", "cherry"),
        ("knives", "knife"),
        ("glass", "glass"),
        ("torus", "torus"),
        ("ball", "ball"),
        ("dishes", "dish"),
        ("tori", "torus"),
        ("ss", "ss"),
    ],
)
def test_singular(word, one):
    assert singular(word) == one


def test_head_is_the_last_content_word():
    (p,) = noun_phrases("This is a big red ball.")
    assert p.words == ("big", "red", "ball") and p.head == "ball" and p.presented
    assert p.compound == "red ball" and not p.plural and p.count is None


def test_plural_and_count():
    (p,) = noun_phrases("These are two boxes")
    assert p.head == "box" and p.plural and p.count == 2 and p.presented


def test_the_presented_phrase_comes_first():
    ps = noun_phrases("My friend said that this is a tennis ball, not a cube")
    assert ps[0].head == "ball" and ps[0].presented and ps[0].compound == "tennis ball"
    assert "cube" in [p.head for p in ps[1:]] and not any(p.presented for p in ps[1:])


def test_no_nouns():
    assert noun_phrases("Hello, how are you?") == []


@pytest.mark.parametrize(
    "utterance", ["Hmm, well, yes.", "Hmmm... ummm, okay.", "Oh! Uh, yeah, sure.", "Well, well."]
)
def test_interjections_are_no_nouns(utterance):
    # "Hmm" was a noun phrase: 'unknown object' (exit 2) where the README promises no gesture
    assert noun_phrases(utterance) == []


def test_interjections_around_a_noun():
    assert [p.head for p in noun_phrases("Hmm, well, this is a ball.")] == ["ball"]
    assert [p.head for p in noun_phrases("Oh, look at this well!")] == ["well"]  # a well


@pytest.mark.parametrize(
    "utterance",
    [
        "I bought a guitar yesterday",
        "We played with a guitar again today!",
        "She brought the guitar back",
        "Look at this guitar now",
    ],
)
def test_an_adverb_after_the_noun_ends_the_phrase(utterance):
    heads = [p.head for p in noun_phrases(utterance)]
    assert heads[0] == "guitar", heads
    assert not {"yesterday", "today", "again", "back", "now"} & set(heads)
