"""The output commands: ``view`` (browser playback and plots) and ``export`` (ROS, CSV, BML)."""

from __future__ import annotations

import webbrowser
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape

from optgesture.cli import common
from optgesture.cli.common import (
    EXIT_FAILED,
    Plots,
    Verbose,
    app,
    bad_input,
    output_dir,
    setup_logging,
    warn_all,
    write_plot_files,
)
from optgesture.errors import IntegrityError, OptGestureError, VerificationError

SUFFIXES = {"ros": ".yaml", "csv": ".csv", "bml": ".bml.xml"}


def _read(path: Path) -> dict:
    """A trajectory file read back (exit 2 when it is not one)."""
    # here for start-up time: the reader loads NumPy and the robot configs' models
    from optgesture.io.trajectory import read_trajectory

    try:
        return read_trajectory(path)
    except OptGestureError as exc:
        raise bad_input(exc) from None


@app.command()
def view(
    trajectory: Annotated[Path, typer.Argument(help="A trajectory.json file.")],
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="HTML file (default: next to it).")
    ] = None,
    open_: Annotated[bool, typer.Option("--open", help="Open the page in a browser.")] = False,
    plots: Plots = False,
    verbose: Verbose = 0,
) -> None:
    """Write a self-contained HTML page that plays the gesture back (works offline)."""
    # here for start-up time: the page's modules load trimesh
    from optgesture.io.provenance import resolve
    from optgesture.viz.objects import reported
    from optgesture.viz.playback import write_playback

    setup_logging(verbose)
    doc = _read(trajectory)
    warnings = resolve(doc).warnings
    warn_all(warnings)
    reported(doc, warnings)
    target = output or trajectory.with_name("gesture.html")
    output_dir(target.parent)
    try:
        with common.err.status("building the playback page ..."):
            write_playback(doc, target)
    except OSError as exc:
        raise bad_input(f"{target}: cannot write ({exc.strerror})") from None
    except OptGestureError as exc:
        raise bad_input(f"{trajectory}: {exc}") from None
    common.out.print(f"wrote {escape(str(target))} ({target.stat().st_size / 1e6:.1f} MB)")
    if plots:
        for p in write_plot_files(doc, target.parent):
            common.out.print(f"wrote {escape(str(p))}")
    if open_:
        webbrowser.open(target.resolve().as_uri())


@app.command()
def export(  # 9 parameters: typer reads the verb's flags from its signature
    trajectory: Annotated[Path, typer.Argument(help="A trajectory.json file.")],
    format_: Annotated[str, typer.Option("--format", "-f", help="ros, csv or bml.")] = "ros",
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="Output file (default: next to it).")
    ] = None,
    rate: Annotated[
        float | None, typer.Option("--rate", help="Resample to this rate [Hz] (ros, csv).")
    ] = None,
    allow_unverified: Annotated[
        bool,
        typer.Option(
            "--allow-unverified",
            help="Export a trajectory that failed verification or no longer matches it (to "
            "inspect; never for a robot).",
        ),
    ] = False,
    allow_urdf_mismatch: Annotated[
        bool,
        typer.Option(
            "--allow-urdf-mismatch",
            help="Export although the installed URDF differs from the trajectory's (its limits "
            "re-checked on the installed one).",
        ),
    ] = False,
    per_arm: Annotated[
        bool,
        typer.Option(
            "--per-arm",
            help="ros, csv: one file per arm controller, <stem>_<controller>.yaml (PR2, Baxter).",
        ),
    ] = False,
    controller: Annotated[
        str | None,
        typer.Option("--controller", help="ros, csv: only this arm controller's joints."),
    ] = None,
    ros: Annotated[
        int, typer.Option("--ros", help="ros: message conventions of ROS 1 or ROS 2.")
    ] = 2,
) -> None:
    """Export a trajectory for a robot or an animation tool (ROS YAML, CSV, BML).

    A trajectory that failed its verification is refused (exit 1) unless --allow-unverified;
    so is a verified one that no longer matches: its content hash, its URDF (as installed
    here), or that URDF's joint position and velocity limits.
    """
    # here for start-up time: the exporters load NumPy, Pinocchio and the file formats
    from optgesture.io.export import controller_path, export, export_per_controller

    _check_export_flags(format_, ros, per_arm, controller)
    doc = _read(trajectory)
    target = output or trajectory.with_name(trajectory.stem + SUFFIXES[format_])
    if controller is not None and output is None:
        target = controller_path(target, controller)
    output_dir(target.parent)
    options: dict[str, Any] = {
        "rate": rate,
        "trajectory": trajectory.resolve(),
        "allow_unverified": allow_unverified,
        "allow_urdf_mismatch": allow_urdf_mismatch,
        "ros": ros,
    }
    try:
        if per_arm:
            written = export_per_controller(doc, format_, target, **options)
        else:
            written = [export(doc, format_, target, controller=controller, **options)]
    except VerificationError as exc:
        raise _refused(trajectory, exc) from None
    except OSError as exc:
        raise bad_input(f"{target}: cannot write ({exc.strerror})") from None
    except (OptGestureError, ValueError) as exc:
        raise bad_input(f"{trajectory}: {exc}") from None
    _list_written(written, format_)


def _check_export_flags(format_: str, ros: int, per_arm: bool, controller: str | None) -> None:
    """Exit 2 on an unknown format or ROS version, or flags that do not go together."""
    from optgesture.io.export import EXPORT_FORMATS, ROS_VERSIONS  # here for start-up time

    if format_ not in EXPORT_FORMATS:
        raise bad_input(
            f"unknown export format '{format_}'; valid formats are: {', '.join(EXPORT_FORMATS)}"
        )
    if ros not in ROS_VERSIONS:
        raise bad_input(f"--ros {ros}: valid versions are: 1, 2")
    if (per_arm or controller is not None) and format_ == "bml":
        raise bad_input("--per-arm and --controller apply to --format ros or csv, not bml")
    if per_arm and controller is not None:
        raise bad_input("give --per-arm or --controller, not both")


def _refused(trajectory: Path, exc: VerificationError) -> typer.Exit:
    """Say why the export is refused and which flag overrides it; the exit (code 1)."""
    from optgesture.io.export import OVERRIDES  # here for start-up time

    if isinstance(exc, IntegrityError):
        why, flag = exc.reason, exc.override
    else:
        failed = f" (failed: {', '.join(exc.report)})" if exc.report else ""
        why, flag = f"the trajectory did not pass its verification{failed}", "allow_unverified"
    common.err.print(
        "[bold red]refused:[/] "
        + escape(f"{trajectory}: {why}; --{flag.replace('_', '-')} {OVERRIDES[flag]}"),
        highlight=False,
        soft_wrap=True,
    )
    return typer.Exit(EXIT_FAILED)


def _list_written(written: list[Path], format_: str) -> None:
    """The files written; for ROS also each goal file, with the action it is for."""
    from optgesture.io.export import goal_path  # here for start-up time

    if format_ == "ros":
        written = written + [goal_path(p) for p in written]
    for p in written:
        action = _action_of(p) if format_ == "ros" else None
        note = f" (for {escape(action)})" if action else ""
        common.out.print(f"wrote {escape(str(p))}{note}", soft_wrap=True)


def _action_of(path: Path) -> str | None:
    """The action a goal file names in its first line, or None."""
    from optgesture.io.ros import ACTION_COMMENT  # here for start-up time

    with path.open(encoding="utf-8") as f:
        named = ACTION_COMMENT.match(f.readline())
    return named.group(1) if named else None
