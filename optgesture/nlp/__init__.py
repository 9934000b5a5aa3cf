"""The gesture NLP: its named layout and terms, Ipopt's solve, and the loops around it.

- :mod:`~optgesture.nlp.layout`: named blocks of a flat vector, packed by name and checked
  by shape;
- :mod:`~optgesture.nlp.structure`: what fixes the NLP's shape, and its parameter layout;
- :mod:`~optgesture.nlp.terms`: the cost and constraint terms' contract and shared symbols;
  :mod:`~optgesture.nlp.costs` and :mod:`~optgesture.nlp.constraints`: the terms;
- :mod:`~optgesture.nlp.problem`: the NLP assembled from its terms, built once per structure;
  :mod:`~optgesture.nlp.compiled`: its C backend, cached on disk;
- :mod:`~optgesture.nlp.solve`: one solve (bounds, warm start, typed statistics);
- :mod:`~optgesture.nlp.avoid`, :mod:`~optgesture.nlp.sequential`: collision avoidance's
  re-solves and the sequential planner;
- :mod:`~optgesture.nlp.ik`: per-waypoint IK (warm start, baseline);
  :mod:`~optgesture.nlp.transitions`: the preparation's and retraction's guide.
"""
