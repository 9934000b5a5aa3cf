"""Ranking a category's catalog objects by social salience (the seed's four factors).

- :mod:`.context`: what is known of the situation (:class:`~.context.Context`), from code or a
  YAML file; it loads no robot or mesh.
- :mod:`.factors`: the four factors, each a score in [0, 1].
- :mod:`.rank`: the candidates' scores, totals and order (:func:`~.rank.rank`).

Imported by module: this package imports nothing itself, so reading a context stays light.
"""
