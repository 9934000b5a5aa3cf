"""``optgesture robot check``: a robot config against its URDF, and a gesture space for it."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Annotated

import typer
from rich.markup import escape
from rich.table import Table

from optgesture.cli import common
from optgesture.cli.common import EXIT_FAILED, Verbose, app, bad_input, setup_logging
from optgesture.errors import OptGestureError

if TYPE_CHECKING:
    from optgesture.collision.robot_check import RobotCheck

robot_app = typer.Typer(help="Robot configs: check one against its URDF.", no_args_is_help=True)
app.add_typer(robot_app, name="robot")


SHOWN_PAIRS = 12  # excluded pairs listed per reason without -v


def _v(x: Iterable[float]) -> str:
    """A vector as ``[x, y, z]`` with 3 decimals."""
    return "[" + ", ".join(f"{float(c):.3f}" for c in x) + "]"


@robot_app.command("check")
def check(
    config: Annotated[str, typer.Argument(help="A robot config file or a bundled name (pr2).")],
    samples: Annotated[
        int, typer.Option("--samples", help="Random configurations per arm.", min=1000)
    ] = 100000,
    margin: Annotated[
        float, typer.Option("--margin", help="Reach margin of the gesture space [m].", min=0)
    ] = 0.02,
    verbose: Verbose = 0,
) -> None:
    """Validate a robot config, sample its arms' workspaces, and propose a gesture space.

    Exit 0 when the config is ready to gesture, 1 when the check found problems (listed), 2
    when the config does not load.
    """
    # here for start-up time: the check loads Pinocchio and Coal
    from optgesture.collision.robot_check import check_robot

    setup_logging(verbose)
    try:
        with common.err.status(
            f"checking {config} (sampling {samples} configurations per arm) ..."
        ):
            res = check_robot(config, samples, margin)
    except OptGestureError as exc:
        raise bad_input(exc) from None
    common.out.print(_summary(res, margin))
    _list_excluded(res.excluded, verbose)
    for note in res.notes:
        common.out.print(f"note: {escape(note)}", highlight=False)
    for problem in res.problems:
        common.out.print(f"[red]problem:[/] {escape(problem)}", highlight=False)
    if not res.passed:
        raise typer.Exit(EXIT_FAILED)
    common.out.print(f"[green]ok[/]: {escape(res.robot.name)} is ready to gesture")


def _summary(res: RobotCheck, margin: float) -> Table:
    """The config's URDF, arms, collision geometry, workspaces and gesture space."""
    from optgesture.collision.robot_check import hands  # here for start-up time

    r = res.robot
    table = Table(title=f"robot {r.name} ({r.config_path})", show_header=False)
    table.add_row("URDF", escape(str(r.urdf_path)))
    table.add_row(
        "arms",
        "; ".join(
            f"{ee.name}: {len(ee.joints)} joints to {ee.frame}" for ee in r.config.end_effectors
        ),
    )
    table.add_row("collision geometry", f"{res.geometry}; {res.active_pairs} link pairs checked")
    for (lo, hi), ee in zip(res.workspace, r.config.end_effectors, strict=True):
        table.add_row(f"workspace {ee.name}", f"{_v(lo)} to {_v(hi)} m")
    gs = r.config.gesture_space
    mark = "[green]reached[/]" if res.configured_reached else "[red]not reached[/]"
    table.add_row("gesture space", f"centre {list(gs.centre)}, size {gs.size:g} m: {mark}")
    if res.proposed is not None:
        table.add_row(
            "proposed",
            f"centre {_v(res.proposed.centre)}, size {res.proposed.size:.3f} m "
            f"(the largest ball {hands(r)} trace{'s' * (r.n_effectors == 1)} with "
            f"{1e3 * margin:.0f} mm to spare)",
        )
    return table


def _list_excluded(excluded: list[tuple[str, str, str]], verbose: int) -> None:
    """The collision pairs left out, grouped by reason (the first few of each without -v)."""
    groups: dict[str, list[str]] = {}
    for a, b, why in excluded:
        groups.setdefault(why.split(":")[0], []).append(f"{a}/{b}")
    counts = ", ".join(f"{k} {len(v)}" for k, v in groups.items())
    common.out.print(f"excluded collision pairs: {len(excluded)} ({counts})", highlight=False)
    for reason, pairs in groups.items():
        shown = pairs if verbose or len(pairs) <= SHOWN_PAIRS else pairs[:SHOWN_PAIRS]
        left = len(pairs) - len(shown)
        more = f" and {left} more (-v lists them)" if left else ""
        common.out.print(
            f"  {reason}: {escape(', '.join(shown))}{more}", highlight=False, soft_wrap=True
        )
