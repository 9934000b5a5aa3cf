"""``optgesture validate``: a spec (or every problem of a sweep) checked without solving."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.markup import escape

from optgesture.cli import common
from optgesture.cli.common import Verbose, app, bad_input, setup_logging
from optgesture.errors import OptGestureError

if TYPE_CHECKING:
    from optgesture.goals import GoalSet
    from optgesture.robot.model import Robot
    from optgesture.shapes import Samples
    from optgesture.shapes.placed import PlacedObject
    from optgesture.spec import LoadedSpec


def _check_problem(loaded: LoadedSpec) -> tuple[Robot, PlacedObject, Samples, GoalSet]:
    """What ``validate`` checks of one problem: the scene ``solve`` would start from."""
    # here for start-up time: the scene loads Pinocchio, Coal and trimesh
    from optgesture.pipeline.scene import prepare_scene

    scene = prepare_scene(loaded)
    return scene.robot, scene.obj, scene.samples, scene.goals


def _what(samples: Samples) -> str:
    """What the targets are: ``trace targets`` (a stroke technique) or ``surface samples``."""
    if samples.depiction:
        return f"{samples.depiction.split(':', 1)[0]} targets"
    return f"{samples.mode} samples"


def _check_sweep(spec: Path) -> str:
    """Every problem of a sweep checked; the line that says so, with its robots."""
    from optgesture.batch import collect  # here for start-up time

    jobs = collect([str(spec)], limit=None)
    robots: dict[str, int] = {}
    for job in jobs:
        robot, _, _, _ = _check_problem(job.loaded())
        robots[robot.name] = robots.get(robot.name, 0) + 1
    what = ", ".join(f"{name} ({n})" for name, n in sorted(robots.items()))
    return f"{spec}: a sweep of {len(jobs)} problems, each valid; robots: {what}"


@app.command()
def validate(
    spec: Annotated[Path, typer.Argument(help="Gesture problem or sweep (YAML).")],
    verbose: Verbose = 0,
) -> None:
    """Check a spec without solving: schema, robot, object, sampling, goals and reach.

    A sweep file: every problem it expands to, each named in its error.
    """
    # here for start-up time: the spec's models load pydantic
    from optgesture.batch.sweep import is_sweep
    from optgesture.spec import load_spec
    from optgesture.spec.load import read_yaml

    setup_logging(verbose)
    try:
        if is_sweep(read_yaml(spec)):
            text = _check_sweep(spec)
        else:
            robot, obj, samples, goals = _check_problem(load_spec(spec))
            text = (
                f"{spec}: robot {robot.name} ({robot.nv} joints, "
                f"{robot.n_effectors} hands), {obj.source} of {obj.size:.3f} m, "
                f"{len(samples)} {_what(samples)} -> {goals.n_tuples} tuples"
            )
    except OptGestureError as exc:
        raise bad_input(exc) from None
    common.out.print(
        "[green]valid[/]: " + escape(text),
        highlight=False,
        soft_wrap=True,
    )
