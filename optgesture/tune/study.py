"""Tuning cost weights with Optuna: a study over the weights of one spec.

Each trial sets the weights it draws in the spec, solves it (every trial has the NLP's
structure, so the built solver is reused: weights are parameters of the NLP) and scores the
verified result (:mod:`optgesture.tune.objective`). A trial whose trajectory fails
verification, or that had to be degraded, is pruned: it never becomes the best. The first
trial runs the spec's own weights, the reference of the score.

Studies live in an Optuna storage (``sqlite:///tune.db``): running the same command again
resumes the study until it holds the asked number of trials; several processes on one
storage tune in parallel.
"""

from __future__ import annotations

import copy
import io
import logging
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from optgesture.atomic import write_atomic
from optgesture.errors import MissingExtraError, OptGestureError, first_line
from optgesture.pipeline import solve
from optgesture.spec import spec_from_dict
from optgesture.spec.load import read_yaml, set_key
from optgesture.tune.objective import DEFAULT_PRIORITIES, score, terms_of
from optgesture.tune.space import Param, current, search_space, snippet

log = logging.getLogger(__name__)

INSTALL = 'pip install "optgesture[batch]"  (or: pip install optuna)'


@dataclass(frozen=True)
class TuneResult:
    """A study's outcome: best trial, its weights and terms, and the snippet."""

    study_name: str
    trials: int
    pruned: int
    best_number: int
    best_value: float
    best_params: dict[str, float]
    best_terms: dict[str, float]
    reference: dict[str, float]
    snippet: str
    study: Any


def _optuna() -> Any:
    try:
        import optuna
    except ImportError:
        raise MissingExtraError(f"Optuna is not installed; install it with: {INSTALL}") from None
    return optuna


def open_study(storage: str | None, name: str, seed: int) -> Any:
    """Create or load a study (minimize) with a seeded TPE sampler.

    Raises:
        OptGestureError: the storage cannot be opened (one line, the URL named).

    """
    optuna = _optuna()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        return optuna.create_study(
            study_name=name,
            storage=storage,
            direction="minimize",
            sampler=optuna.samplers.TPESampler(seed=seed),
            load_if_exists=True,
        )
    except Exception as exc:  # SQLAlchemy's errors, a bad URL
        raise OptGestureError(
            f"cannot open the Optuna storage {storage}: {first_line(exc)}"
        ) from None


def tune(  # 9 parameters: the CLI's tune arguments, passed by position
    spec: str | Path,
    trials: int,
    storage: str | None = None,
    study_name: str | None = None,
    priorities: dict[str, float] | None = None,
    overrides: list[str] | None = None,
    seed: int = 0,
    on_trial: Callable[[Any], None] | None = None,
    on_start: Callable[[int, float | None], None] | None = None,
) -> TuneResult:
    """Tune a spec's cost weights until the study holds ``trials`` finished trials.

    Args:
        spec: the spec file.
        trials: finished trials the study should hold (earlier runs' count).
        storage: an Optuna storage URL (``sqlite:///tune.db``), or None for memory.
        study_name: default: the spec's name.
        priorities: each term's priority (:func:`optgesture.tune.objective.parse_priorities`).
        overrides: search-space overrides (:func:`optgesture.tune.space.search_space`).
        seed: the sampler's seed.
        on_trial: called after each trial (progress).
        on_start: called once the spec, the ranges and the storage are checked, before the
            first trial, with the number of finished trials the study already holds and its
            best objective so far (None without a complete trial).

    Raises:
        SpecError: the spec is invalid.
        OptGestureError: a bad range or storage, or no trial verified.

    """
    optuna = _optuna()
    path = Path(spec)
    data = read_yaml(path)
    base = spec_from_dict(data, str(path), path.resolve().parent)
    space = search_space(base, overrides)
    prios = priorities or dict(DEFAULT_PRIORITIES)
    name = study_name or base.name
    study = open_study(storage, name, seed)
    finished = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.PRUNED)
    if not study.trials:
        study.enqueue_trial({p.name: current(base, p.key) for p in space})
    done = sum(t.state in finished for t in study.trials)
    if on_start is not None:
        values = [t.value for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
        on_start(done, min(values) if values else None)
    if trials > done:
        callbacks = [optuna.study.MaxTrialsCallback(trials, states=finished)]
        if on_trial is not None:
            callbacks.append(lambda _s, t: on_trial(t))
        objective = _Objective(data, path, space, study, prios, optuna)
        study.optimize(objective, n_trials=trials - done, callbacks=callbacks)
    return _result(study, name, path, optuna)


@dataclass(frozen=True, eq=False)
class _Objective:
    """One trial: the weights it draws set in the spec, solved, scored against the reference.

    The first verified trial's terms are the reference (normally the spec's own weights).
    """

    data: dict[str, Any]  # the spec file's mapping
    path: Path
    space: list[Param]
    study: Any
    priorities: dict[str, float]
    optuna: Any

    def __call__(self, trial: Any) -> float:
        """The trial's score; pruned when the spec fails, or verifies only degraded or not."""
        path, space, study = self.path, self.space, self.study
        values = {p.name: trial.suggest_float(p.name, p.low, p.high, log=p.log) for p in space}
        doc = copy.deepcopy(self.data)
        for p in space:
            set_key(doc, p.key, values[p.name])
        try:
            result = solve(spec_from_dict(doc, str(path), path.resolve().parent))
        except OptGestureError as exc:
            trial.set_user_attr("failed", str(exc).splitlines()[0])
            raise self.optuna.TrialPruned() from None
        if not result.verified or result.degradation:
            why = "degraded" if result.degradation else result.report.summary().splitlines()[0]
            trial.set_user_attr("failed", why)
            raise self.optuna.TrialPruned()
        terms = terms_of(result)
        trial.set_user_attr("terms", terms)
        ref = study.user_attrs.get("reference")
        if ref is None:  # the first verified trial: normally the spec's own weights
            study.set_user_attr("reference", terms)
            ref = terms
        return score(terms, ref, self.priorities)


def _result(study: Any, name: str, path: Path, optuna: Any) -> TuneResult:
    """The study's best trial, its weights, terms and snippet.

    Raises:
        OptGestureError: no trial of the study verified.

    """
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if not complete:
        raise OptGestureError(
            f"{path}: no trial of study '{name}' verified; widen or move the ranges (--param)"
        )
    best = study.best_trial
    pruned = sum(t.state == optuna.trial.TrialState.PRUNED for t in study.trials)
    header = (
        f"best of study '{name}' on {path.name}: trial {best.number} of {len(study.trials)}, "
        f"objective {best.value:.4f}\n(1.0 scores like the spec's own weights; lower is better)"
    )
    return TuneResult(
        name,
        len(study.trials),
        pruned,
        best.number,
        float(best.value),
        dict(best.params),
        dict(best.user_attrs.get("terms", {})),
        dict(study.user_attrs.get("reference", {})),
        snippet(dict(best.params), header),
        study,
    )


def plot_study(study: Any, path: Path) -> Path:
    """Write the study's optimization history as a PNG (atomically)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    optuna = _optuna()
    with warnings.catch_warnings():  # "experimental" since optuna 2.2
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        ax = optuna.visualization.matplotlib.plot_optimization_history(study)
    fig = ax.figure
    fig.set_size_inches(8, 4.5)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return write_atomic(path, buf.getvalue())
