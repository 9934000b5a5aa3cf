"""The object catalog: what the robot knows how to gesture.

- :mod:`.schema`: the catalog file's YAML schema.
- :mod:`.entry`: one object, loaded: its representations (form, outline, use), their
  complexities and samples.
- :mod:`.complexity`: how complex a silhouette is to trace.
- :mod:`.lexicon`: the bundled lexicon's category words (synonyms, hypernyms).
- :mod:`.catalog`: loading and merging catalog files (:func:`~.catalog.load_catalog`).

The catalog imports neither the language front nor the salience ranking (both import it).
Imported by module: this package imports nothing itself.
"""
