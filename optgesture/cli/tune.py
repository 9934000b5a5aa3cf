"""``optgesture tune``: Optuna over a spec's cost weights, resumable from its storage."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

from optgesture.atomic import write_atomic
from optgesture.cli import common
from optgesture.cli.common import Verbose, app, bad_input, setup_logging
from optgesture.errors import OptGestureError

if TYPE_CHECKING:
    from collections.abc import Callable

    from optuna.trial import FrozenTrial

    from optgesture.tune import TuneResult


@app.command()
def tune(  # 10 parameters: typer reads the verb's flags from its signature
    spec: Annotated[Path, typer.Argument(help="Gesture problem (YAML).")],
    trials: Annotated[
        int, typer.Option("--trials", "-n", help="Trials the study should hold.", min=1)
    ] = 30,
    storage: Annotated[
        str | None,
        typer.Option("--storage", help="Optuna storage (sqlite:///tune.db); resumes a study."),
    ] = None,
    study: Annotated[
        str | None, typer.Option("--study", help="Study name (default: the spec's).")
    ] = None,
    priority: Annotated[
        list[str] | None,
        typer.Option(
            "--priority",
            help="TERM=VALUE: tracking, legibility, smoothness, duration (1 unless given); "
            "boundary, identification, sparc, power_law (0 unless given).",
        ),
    ] = None,
    param: Annotated[
        list[str] | None,
        typer.Option("--param", help="NAME=LOW:HIGH or NAME=off (orientation, velocity, ...)."),
    ] = None,
    seed: Annotated[int, typer.Option(help="Seed of the sampler.")] = 0,
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="YAML snippet of the best weights.")
    ] = None,
    plot: Annotated[Path | None, typer.Option("--plot", help="PNG of the study's history.")] = None,
    verbose: Verbose = 0,
) -> None:
    """Tune the cost weights of SPEC; write the best ones as a YAML snippet."""
    # here for start-up time: tuning loads Optuna and the solve's modules
    from optgesture.tune import parse_priorities, plot_study
    from optgesture.tune import tune as run_tune

    setup_logging(verbose)
    target = output or Path(f"{spec.stem}.tuned.yaml")
    try:
        prios = parse_priorities(priority)
        if not target.parent.is_dir():
            raise OptGestureError(f"{target}: its folder does not exist")
        progress, on_start, on_trial = _progress(trials)
        try:
            result = run_tune(spec, trials, storage, study, prios, param, seed, on_trial, on_start)
        finally:
            if progress.live.is_started:
                progress.stop()
    except OptGestureError as exc:
        raise bad_input(exc) from None
    _print_study(result)
    try:
        write_atomic(target, result.snippet)
        if plot is not None:
            plot_study(result.study, plot)
            common.out.print(f"wrote {escape(str(plot))}")
    except OSError as exc:
        raise bad_input(f"{target}: cannot write ({exc.strerror})") from None
    common.out.print(escape(result.snippet), highlight=False)
    common.out.print(f"wrote {escape(str(target))}")


def _progress(trials: int) -> tuple[Progress, Callable[..., None], Callable[..., None]]:
    """The progress bar (started once the input is checked), and the tuner's callbacks."""
    progress = Progress(
        TextColumn("[bold]tuning"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("best {task.fields[best]}"),
        TimeRemainingColumn(),
        console=common.err,
    )
    task = progress.add_task("tune", total=trials, best="-")
    best = [float("inf")]

    def show(completed: int, value: float | None) -> None:
        if value is not None:
            best[0] = min(best[0], value)
        shown = f"{best[0]:.4f}" if best[0] < float("inf") else "-"
        progress.update(task, completed=completed, best=shown)

    def on_start(done: int, so_far: float | None) -> None:  # the input is checked
        show(done, so_far)
        progress.start()

    def on_trial(trial: FrozenTrial) -> None:
        show(trial.number + 1, trial.value)

    return progress, on_start, on_trial


def _print_study(result: TuneResult) -> None:
    """The spec's weights against the best trial's, and the best trial's figures."""
    table = Table(title=f"study {result.study_name}", show_header=True)
    table.add_column("term")
    table.add_column("spec's weights")
    table.add_column("best")
    for t, ref in result.reference.items():
        table.add_row(t, f"{ref:.4g}", f"{result.best_terms.get(t, float('nan')):.4g}")
    common.out.print(table)
    common.out.print(
        f"best: trial {result.best_number}, objective {result.best_value:.4f} "
        f"({result.trials} trials, {result.pruned} pruned: unverified or degraded)"
    )
