"""The language front: from an utterance to the object category it presents."""

from optgesture.front.language.nouns import NounPhrase, noun_phrases
from optgesture.front.language.resolve import Resolution, resolve

__all__ = ["NounPhrase", "Resolution", "noun_phrases", "resolve"]
