"""What the CLI's verbs share: the typer app, the consoles, the exit codes and the error line.

The verbs print through ``common.out`` and ``common.err`` (read as module attributes, so that
a test can swap the consoles).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape

app = typer.Typer(
    name="optgesture",
    help="Object-based gestures for robots: solve gesture problems from YAML specs.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
out = Console()
err = Console(stderr=True)

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2

Verbose = Annotated[int, typer.Option("--verbose", "-v", count=True, help="More log output.")]
Plots = Annotated[bool, typer.Option("--plots", help="Also write joints/paths/viewer PNGs.")]


def setup_logging(verbose: int) -> None:
    """Log to stderr through rich: warnings, ``-v`` info, ``-vv`` debug."""
    from rich.logging import RichHandler  # here for start-up time: only the verbs that log

    level = logging.WARNING if verbose == 0 else logging.INFO if verbose == 1 else logging.DEBUG
    handler = RichHandler(console=err, show_path=False)
    handler.setLevel(level)  # also for records of libraries that set their loggers' levels
    logging.basicConfig(level=level, format="%(message)s", handlers=[handler])
    # optgesture handles TOPP-RA's failures itself (another grid, or a RetimingError that says
    # why): toppra's own warnings about them are noise unless debugging
    logging.getLogger("toppra").setLevel(logging.WARNING if verbose >= 2 else logging.ERROR)


def bad_input(exc: Exception | str) -> typer.Exit:
    """Print the one-line error on stderr; the exit (code 2) for the caller to raise."""
    # escape: messages quote user input, which must not be read as rich markup ("[/x]")
    err.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
    return typer.Exit(EXIT_BAD_INPUT)


def failed(message: str) -> typer.Exit:
    """Print ``failed: message`` on stderr; the exit (code 1) for the caller to raise."""
    err.print(f"[bold red]failed:[/] {escape(message)}", highlight=False, soft_wrap=True)
    return typer.Exit(EXIT_FAILED)


def output_dir(path: Path) -> Path:
    """``path``, created if needed; exit 2 when it cannot be or is not a folder."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise bad_input(f"{path}: cannot create output folder ({exc.strerror})") from None
    if not path.is_dir():
        raise bad_input(f"{path}: not a folder")
    return path


def write_plot_files(doc: dict, folder: Path) -> list[Path]:
    """Write the PNG plots of a trajectory into a folder (created if needed)."""
    from optgesture.viz.plots import write_plots  # here for start-up time: matplotlib

    try:
        return write_plots(doc, output_dir(folder))
    except OSError as exc:
        raise bad_input(f"{folder}: cannot write plots ({exc.strerror})") from None


def warn_all(warnings: list[str]) -> None:
    """Print one-line warnings on stderr."""
    for w in warnings:
        err.print(f"[bold yellow]warning:[/] {escape(w)}", highlight=False, soft_wrap=True)
