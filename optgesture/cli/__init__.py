"""The ``optgesture`` command line: solve, validate, schema.

Exit codes: 0 success; 1 the solve failed or the trajectory failed verification; 2 bad input
(the message names the file and the YAML key).
"""

from __future__ import annotations

import json
import logging
import math
import signal
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.console import Console
from rich.logging import RichHandler
from rich.markup import escape
from rich.table import Table

from optgesture import __version__
from optgesture.errors import (
    OptGestureError,
    RetimingError,
    SolveError,
    SpecError,
    TrajectoryFormatError,
)
from optgesture.io.atomic import write_atomic

if TYPE_CHECKING:
    from optgesture.shapes import Samples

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


def _setup_logging(verbose: int) -> None:
    level = logging.WARNING if verbose == 0 else logging.INFO if verbose == 1 else logging.DEBUG
    handler = RichHandler(console=err, show_path=False)
    handler.setLevel(level)  # also for records of libraries that set their loggers' levels
    logging.basicConfig(level=level, format="%(message)s", handlers=[handler])
    # optgesture handles TOPP-RA's failures itself (another grid, or a RetimingError that says
    # why): toppra's own warnings about them are noise unless debugging
    logging.getLogger("toppra").setLevel(logging.WARNING if verbose >= 2 else logging.ERROR)


def _bad_input(exc: Exception) -> typer.Exit:
    # escape: messages quote user input, which must not be read as rich markup ("[/x]")
    err.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
    return typer.Exit(EXIT_BAD_INPUT)


def _output_dir(path: Path) -> Path:
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _bad_input(f"{path}: cannot create output folder ({exc.strerror})") from None
    if not path.is_dir():
        raise _bad_input(f"{path}: not a folder")
    return path


Verbose = Annotated[int, typer.Option("--verbose", "-v", count=True, help="More log output.")]
Plots = Annotated[bool, typer.Option("--plots", help="Also write joints/paths/viewer PNGs.")]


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
    from optgesture.io.result_files import trajectory_name, write_result
    from optgesture.pipeline import solve as solve_spec
    from optgesture.spec import load_spec

    _setup_logging(verbose)
    try:
        loaded = load_spec(spec)
        folder = _output_dir(output)
        with err.status(f"solving {loaded.name} ..."):
            result = solve_spec(loaded)
    except (SolveError, RetimingError) as exc:  # the problem was valid; solving it failed
        err.print(
            f"[bold red]failed:[/] {escape(f'{spec}: {exc}')}", highlight=False, soft_wrap=True
        )
        raise typer.Exit(EXIT_FAILED) from None
    except OptGestureError as exc:
        raise _bad_input(exc) from None
    _print_result(result)
    target = folder / trajectory_name(result.verified)
    try:
        target, notes = write_result(result, folder)
    except OSError as exc:
        raise _bad_input(f"{target}: cannot write ({exc.strerror})") from None
    for note in notes:
        err.print(escape(f"{folder}: {note}"), highlight=False, soft_wrap=True)
    if plots:
        from optgesture.cli.outputs import write_plot_files
        from optgesture.io.trajectory import read_trajectory

        for p in write_plot_files(read_trajectory(target), folder):
            out.print(f"wrote {escape(str(p))}")
    if not result.verified:
        err.print(
            f"[bold red]not verified:[/] {escape(result.report.summary())}\n"
            f"wrote {escape(str(target))} for inspection only; it is not a valid trajectory",
            highlight=False,
            soft_wrap=True,
        )
        raise typer.Exit(EXIT_FAILED)
    out.print(f"[green]verified[/]: wrote {escape(str(target))}")


def _reading_line(m: dict, suffix: str) -> str:
    """One viewer's boundary and identification figures, as a line of the summary."""
    rank = m[f"true_rank{suffix}"]
    return (
        f"boundary F {m[f'boundary_f{suffix}']:.2f} (precision "
        f"{m[f'boundary_precision{suffix}']:.2f}, recall {m[f'boundary_recall{suffix}']:.2f}), "
        f"stroke {m[f'stroke_length_ratio{suffix}']:.2f}x the contour; reads as "
        f"{escape(str(m[f'identified_as{suffix}']))} (the object ranks {rank}, margin "
        f"{m[f'identification_margin{suffix}']:+.2f})"
    )


def _motion_line(m: dict) -> str:
    """The stroke's motion figures (the worst hand's), as a line of the summary."""
    peaks = m["stroke_speed_peaks"]
    law = (
        f"power law exponent {m['power_law_exponent']:+.2f} (r {m['power_law_r']:+.2f}; "
        "humans -0.33)"
        if math.isfinite(m["power_law_exponent"])
        else "power law not fitted"
    )
    if m.get("power_law_note"):
        law += f" [{escape(str(m['power_law_note']))}]"
    return (
        f"SPARC {m['stroke_sparc']:.2f}, {peaks} speed peak{'s' if peaks != 1 else ''}; {law}; "
        f"stroke at {100 * m['stroke_velocity_ratio']:.0f}% / "
        f"{100 * m['stroke_acceleration_ratio']:.0f}% of the velocity / acceleration limits"
    )


def _print_result(result) -> None:  # noqa: ANN001 - Result, imported lazily
    from optgesture.pipeline.degrade import short_value

    st, tm, m = result.path.stats, result.timed, result.report.metrics
    table = Table(title=f"{result.loaded.name} ({result.robot.name})", show_header=False)
    attempts = st.attempts or ()
    tries = f" in {len(attempts)} solves" if len(attempts) > 1 else ""
    table.add_row(
        "solver",
        f"{st.status}, {st.total_iterations} iterations{tries}, "
        f"{1e3 * st.total_solve_time:.0f} ms (+{1e3 * st.build_time:.0f} ms build)",
    )
    dur = f"{tm.duration:.3f} s (shortest feasible {tm.minimal_duration:.3f} s)"
    if not tm.duration_feasible:
        dur += f" [red]- requested {tm.requested_duration:.3f} s is infeasible[/]"
    table.add_row("duration", dur)
    plan = getattr(result, "schedule", None)
    if plan is not None:
        ph = plan.phases
        table.add_row(
            "phases",
            f"preparation {ph['preparation']:.2f} s, stroke {ph['stroke']:.2f} s, "
            f"retraction {ph['retraction']:.2f} s",
        )
        if plan.speech_start is not None:
            table.add_row("speech", f"starts at {plan.speech_start:+.3f} s (trajectory time)")
    if "fidelity" in m:
        seen = ", ".join(
            f"{name} {100 * m[f'visible_{name}']:.0f}%" for name in result.robot.effector_names
        )
        table.add_row("legibility", f"fidelity {m['fidelity']:.4f}; in sight: {seen}")
    for i in range(len(result.audience.viewers) if "boundary_f" in m else 0):
        table.add_row(f"viewer {i}", _reading_line(m, f"_viewer_{i}"))
    from optgesture.timing.fit import summary

    for fit in getattr(result, "fit", ()):
        label, note = ("[yellow]fitted[/]", "") if fit.kept else ("undone", "; it gained little")
        table.add_row(label, escape(f"{fit.lever}: {fit.why}{note}"))
    line = summary(tuple(getattr(result, "fit", ())), plan)
    if line is not None:
        table.add_row("fit", escape(line))
    for step in getattr(result, "degradation", []):
        table.add_row(
            "[yellow]degraded[/]",
            escape(
                f"{step['step']}: {step['key']} {short_value(step['from'])} -> "
                f"{short_value(step['to'])} ({step['why']})"
            ),
        )
    table.add_row(
        "position error",
        f"max {m['position_error_max_mm']:.2f} mm, mean {m['position_error_mean_mm']:.2f} mm",
    )
    table.add_row(
        "orientation error",
        f"max {m['orientation_error_max_deg']:.1f} deg, "
        f"mean {m['orientation_error_mean_deg']:.1f} deg",
    )
    table.add_row(
        "peak velocity / acceleration / effort",
        f"{100 * m['peak_velocity_ratio']:.0f}% / "
        f"{100 * m['peak_acceleration_ratio']:.0f}% / "
        f"{100 * m['peak_effort_ratio']:.0f}% of the limits",
    )
    if "stroke_sparc" in m:
        table.add_row("motion", _motion_line(m))
    if result.robot.n_effectors > 1:
        table.add_row("closest hands", f"{1e3 * m['min_effector_distance_m']:.0f} mm")
    for c in result.report.checks:
        mark = "[green]ok[/]" if c.passed else "[red]FAILED[/]"
        table.add_row(f"check {c.name}", f"{mark} {c.detail}")
    out.print(table)


def _check_problem(loaded):  # noqa: ANN001, ANN202 - a LoadedSpec; pipeline types, lazily
    """What ``validate`` checks of one problem: the scene ``solve`` would start from."""
    from optgesture.pipeline.scene import prepare_scene

    scene = prepare_scene(loaded)
    return scene.robot, scene.obj, scene.samples, scene.goals


@app.command()
def validate(
    spec: Annotated[Path, typer.Argument(help="Gesture problem or sweep (YAML).")],
    verbose: Verbose = 0,
) -> None:
    """Check a spec without solving: schema, robot, object, sampling, goals and reach.

    A sweep file: every problem it expands to, each named in its error.
    """
    from optgesture.batch import collect
    from optgesture.batch.sweep import is_sweep
    from optgesture.spec import load_spec
    from optgesture.spec.load import read_yaml

    _setup_logging(verbose)
    try:
        if is_sweep(read_yaml(spec)):
            jobs = collect([str(spec)], limit=None)
            robots: dict[str, int] = {}
            for job in jobs:
                robot, _, _, _ = _check_problem(job.loaded())
                robots[robot.name] = robots.get(robot.name, 0) + 1
            what = ", ".join(f"{name} ({n})" for name, n in sorted(robots.items()))
            text = f"{spec}: a sweep of {len(jobs)} problems, each valid; robots: {what}"
        else:
            robot, obj, samples, goals = _check_problem(load_spec(spec))
            text = (
                f"{spec}: robot {robot.name} ({robot.nv} joints, "
                f"{robot.n_effectors} hands), {obj.source} of {obj.size:.3f} m, "
                f"{len(samples)} {_what(samples)} -> {goals.n_tuples} tuples"
            )
    except OptGestureError as exc:
        raise _bad_input(exc) from None
    out.print(
        "[green]valid[/]: " + escape(text),
        highlight=False,
        soft_wrap=True,
    )


@app.command()
def schema(
    output: Annotated[Path | None, typer.Option("--output", "-o", help="Write to a file.")] = None,
) -> None:
    """Print (or write) the JSON Schema of gesture problem specs."""
    from optgesture.spec import json_schema

    text = json.dumps(json_schema(), indent=2) + "\n"
    if output is None:
        out.print_json(text)
        return
    try:
        write_atomic(output, text)
    except OSError as exc:
        raise _bad_input(f"{output}: cannot write ({exc.strerror})") from None


@app.command()
def info(
    trajectory: Annotated[Path, typer.Argument(help="A trajectory.json file.")],
) -> None:
    """Summarize a trajectory file; warn when its robot config or URDF differs here."""
    from optgesture.io.provenance import resolve
    from optgesture.io.trajectory import read_trajectory

    try:
        doc = read_trajectory(trajectory)
    except TrajectoryFormatError as exc:
        raise _bad_input(exc) from None
    v = doc.get("verification", {})
    out.print(
        escape(
            f"{trajectory}: {doc.get('name')} on {doc['robot'].get('name')}, "
            f"{len(doc['joint_names'])} joints, {doc['times'][-1]:.3f} s at "
            f"{len(doc['times'])} samples, verified: {v.get('passed')}"
        ),
        highlight=False,
        soft_wrap=True,
    )
    found = resolve(doc)
    if found.urdf is not None and found.urdf_matches is not False:
        how = "sha256 matches" if found.urdf_matches else "no sha256 in the file"
        out.print(escape(f"URDF {found.urdf_ref}: {found.urdf} ({how})"), soft_wrap=True)
    warn_all(found.warnings)


def warn_all(warnings: list[str]) -> None:
    """Print one-line warnings on stderr."""
    for w in warnings:
        err.print(f"[bold yellow]warning:[/] {escape(w)}", highlight=False, soft_wrap=True)


def version_callback(value: bool) -> None:
    """Print the version and exit."""
    if value:
        out.print(f"optgesture {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=version_callback, is_eager=True)
    ] = False,
) -> None:
    """Object-based gestures for robots."""


class Terminated(BaseException):
    """SIGTERM, raised where the program is so that a write in progress removes its temp file.

    Not an ``Exception``: nothing on the way handles it.
    """


def _terminated(signum: int, frame: object) -> None:
    raise Terminated


def _what(samples: Samples) -> str:
    """What the targets are: ``trace targets`` (a stroke technique) or ``surface samples``."""
    if samples.depiction:
        return f"{samples.depiction.split(':', 1)[0]} targets"
    return f"{samples.mode} samples"


def main() -> None:
    """Entry point of the ``optgesture`` script.

    SIGTERM ends a command with one line and exit 143 once the writes in progress removed
    their temporary files (``batch`` handles it as Ctrl-C: it stops its workers first).
    """
    signal.signal(signal.SIGTERM, _terminated)
    try:
        app()
    except Terminated:
        err.print("interrupted (SIGTERM): nothing half-written is left", highlight=False)
        raise SystemExit(128 + signal.SIGTERM) from None
    except SpecError as exc:  # pragma: no cover - commands catch their own
        err.print(f"error: {exc}")
        raise SystemExit(EXIT_BAD_INPUT) from None


if __name__ == "__main__":
    main()


# the output commands register themselves on ``app``
from optgesture.cli import batch as _batch  # noqa: E402, F401
from optgesture.cli import outputs as _outputs  # noqa: E402, F401
from optgesture.cli import robot as _robot  # noqa: E402, F401
from optgesture.cli import say as _say  # noqa: E402, F401
from optgesture.cli import tune as _tune  # noqa: E402, F401
