"""The front: from what the robot will say to the gesture problem that shows it.

The seed's first two modules and the step that joins them to the solver:

- :mod:`optgesture.front.language`: utterance -> noun phrases -> the presented noun -> an
  object category (or one named object) of the catalog.
- :mod:`optgesture.front.catalog`: the objects the robot knows how to gesture (bundled and user
  catalogs), their shapes, sizes, complexities and the lexicon's category words.
- :mod:`optgesture.front.salience`: the category's examples ranked by social salience (the four
  factors: interaction, strategy, speech, kinematic).
- :mod:`optgesture.front.say`: the chosen example written as a gesture spec (a dict
  :func:`optgesture.solve` takes), with every choice and why.

Layering: the front sits above ``robot``, ``shapes``, ``spec``, ``io`` and ``errors`` and below
the pipeline. It never imports the pipeline, the verifier, timing or the CLI: it ends at the
spec, and the caller (``optgesture say``, or :func:`optgesture.solve` in the library) solves it.
Inside it, ``salience`` may import ``catalog``, ``language`` may import ``catalog``, ``say`` all
three; ``catalog`` imports neither.
"""
