"""``optgesture solve``: one problem optimized, retimed and verified, written with its summary."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from optgesture.cli import common
from optgesture.cli.common import (
    Plots,
    Verbose,
    app,
    bad_input,
    output_dir,
    setup_logging,
    write_plot_files,
)
from optgesture.cli.summary import print_result
from optgesture.errors import OptGestureError, RetimingError, SolveError


@app.command()
def solve(
    spec: Annotated[Path, typer.Argument(help="Gesture problem (YAML).")],
    output: Annotated[Path, typer.Option("--output", "-o", help="Output folder.")] = Path("out"),
    plots: Plots = False,
    verbose: Verbose = 0,
) -> None:
    """Optimize, retime and verify a gesture; write OUTPUT/trajectory.json.

    A result that fails its verification is OUTPUT/trajectory.unverified.json, and an earlier
    OUTPUT/trajectory.json is then renamed trajectory.previous.json (exit 1).
    """
    # here, not at the top, for start-up time: the solve's modules load CasADi and Pinocchio
    from optgesture.io.result_files import trajectory_name, write_result
    from optgesture.pipeline import solve as solve_spec
    from optgesture.pipeline.document import to_dict_text
    from optgesture.spec import load_spec

    setup_logging(verbose)
    try:
        loaded = load_spec(spec)
        folder = output_dir(output)
        with common.err.status(f"solving {loaded.name} ..."):
            result = solve_spec(loaded)
    except (SolveError, RetimingError) as exc:  # the problem was valid; solving it failed
        raise common.failed(f"{spec}: {exc}") from None
    except OptGestureError as exc:
        raise bad_input(exc) from None
    print_result(result)
    target = folder / trajectory_name(result.verified)
    try:
        target, notes = write_result(
            lambda path: to_dict_text(result, path), result.verified, folder
        )
    except OSError as exc:
        raise bad_input(f"{target}: cannot write ({exc.strerror})") from None
    for note in notes:
        common.err.print(escape(f"{folder}: {note}"), highlight=False, soft_wrap=True)
    if plots:
        _write_plots(target, folder)
    if not result.verified:
        common.err.print(
            f"[bold red]not verified:[/] {escape(result.report.summary())}\n"
            f"wrote {escape(str(target))} for inspection only; it is not a valid trajectory",
            highlight=False,
            soft_wrap=True,
        )
        raise typer.Exit(common.EXIT_FAILED)
    common.out.print(f"[green]verified[/]: wrote {escape(str(target))}")


def _write_plots(trajectory: Path, folder: Path) -> None:
    """The PNG plots of the trajectory file just written, listed as written."""
    # here for start-up time (the reader loads NumPy and the spec's models)
    from optgesture.io.trajectory import read_trajectory

    for p in write_plot_files(read_trajectory(trajectory), folder):
        common.out.print(f"wrote {escape(str(p))}")
