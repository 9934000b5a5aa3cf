"""Ranking a category's catalog objects by social salience (the seed's four factors)."""

from optgesture.front.salience.rank import Choice, Context, rank

__all__ = ["Choice", "Context", "rank"]
