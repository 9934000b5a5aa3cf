"""Tuning cost weights with Optuna.

The study (:mod:`~optgesture.tune.study`) scores verified metrics weighed by the user's
priorities (:mod:`~optgesture.tune.objective`).
"""

from optgesture.tune.objective import TERMS, parse_priorities, score, terms_of
from optgesture.tune.space import search_space
from optgesture.tune.study import TuneResult, plot_study, tune

__all__ = [
    "TERMS",
    "TuneResult",
    "parse_priorities",
    "plot_study",
    "score",
    "search_space",
    "terms_of",
    "tune",
]
