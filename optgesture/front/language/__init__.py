"""The language front: from an utterance to the object category it presents.

- :mod:`.words`: the closed word classes (determiners, function words, presentatives).
- :mod:`.plural`: plural to singular.
- :mod:`.nouns`: the utterance's noun phrases, the presented one first.
- :mod:`.resolve`: the phrase, then the word, that names a catalog category or object.

Imported by module (``from optgesture.front.language.resolve import resolve``): this package
imports nothing itself.
"""
