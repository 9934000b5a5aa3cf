"""The language front: from an utterance to the object category it presents."""

from optgesture.language.nouns import NounPhrase, noun_phrases
from optgesture.language.resolve import Resolution, resolve

__all__ = ["NounPhrase", "Resolution", "noun_phrases", "resolve"]
