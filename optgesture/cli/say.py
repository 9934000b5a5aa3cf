"""``optgesture say``: from what the robot will say to a verified gesture, with its reasons."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, cast

import typer
from rich.markup import escape
from rich.table import Table

from optgesture.assignments import parse_assignments
from optgesture.atomic import write_atomic
from optgesture.cli import common
from optgesture.cli.common import EXIT_FAILED, Verbose, app, bad_input, output_dir, setup_logging
from optgesture.cli.summary import print_result
from optgesture.errors import (
    NoIconicGesture,
    OptGestureError,
    RetimingError,
    SolveError,
)

if TYPE_CHECKING:
    from optgesture.front.salience.context import Context, Setting, Strategy
    from optgesture.front.say import Decision
    from optgesture.robot.model import Robot


@app.command()
def say(  # 13 parameters: typer reads the verb's flags from its signature
    utterance: Annotated[str, typer.Argument(help='What the robot says ("This is a ball").')],
    robot: Annotated[str, typer.Option("--robot", help="Robot name or config.")] = "pr2",
    output: Annotated[Path, typer.Option("--output", "-o", help="Output folder.")] = Path("out"),
    noun: Annotated[str | None, typer.Option(help="The noun to gesture.")] = None,
    viewers: Annotated[int | None, typer.Option(help="How many people watch.", min=1)] = None,
    setting: Annotated[str | None, typer.Option(help="public | one_to_one")] = None,
    importance: Annotated[
        float | None, typer.Option(help="How important the word is, 0..1.", min=0, max=1)
    ] = None,
    strategy: Annotated[str | None, typer.Option(help="form | use")] = None,
    catalog: Annotated[
        list[Path] | None, typer.Option("--catalog", help="Extra catalog YAML (repeatable).")
    ] = None,
    seed: Annotated[int, typer.Option(help="Breaks ties among equal candidates.")] = 0,
    weight: Annotated[
        list[str] | None,
        typer.Option("--weight", help="A factor's weight, FACTOR=VALUE (repeatable)."),
    ] = None,
    context_file: Annotated[
        Path | None,
        typer.Option(
            "--context",
            help="Context YAML: viewers, setting, importance, "
            "strategy, weights, seed (the options above override it).",
        ),
    ] = None,
    verbose: Verbose = 0,
) -> None:
    """Choose the object the utterance presents and gesture it.

    Writes OUTPUT/trajectory.json and OUTPUT/choices.json (every choice and why).
    """
    from optgesture.front.say import choose
    from optgesture.robot.model import load_robot  # here for start-up time: Pinocchio

    setup_logging(verbose)
    context = _context(viewers, setting, importance, strategy, weight, seed, context_file)
    extra: list[str | Path] = [*(catalog or [])]
    try:
        rob = load_robot(robot)
        decision = choose(utterance, rob, context, extra, noun)
    except NoIconicGesture as exc:  # not a mistake: nothing to gesture, nothing written
        common.out.print(escape(str(exc)))
        raise typer.Exit(0) from None
    except OptGestureError as exc:  # a LanguageError says why the utterance gives nothing
        raise bad_input(exc) from None
    _gesture(decision, rob, context, output_dir(output))


def _context(  # 7 parameters: say's flags that make its context
    viewers: int | None,
    setting: str | None,
    importance: float | None,
    strategy: str | None,
    weight: list[str] | None,
    seed: int,
    context_file: Path | None,
) -> Context:
    """The context: the flags given, over ``--context``'s file, over the defaults (exit 2)."""
    # here for start-up time: the context's model loads pydantic and the YAML reader
    from optgesture.front.salience.context import FACTORS, Context, context_from_file

    for name, value, valid in (
        ("--setting", setting, ("public", "one_to_one")),
        ("--strategy", strategy, ("form", "use")),
    ):
        if value is not None and value not in valid:
            raise bad_input(f"{name}: '{value}' is not one of {', '.join(valid)}")
    try:
        weights = parse_assignments(weight, "--weight", FACTORS, "factor")
        base = Context() if context_file is None else context_from_file(context_file)
    except OptGestureError as exc:
        raise bad_input(exc) from None
    return Context(
        viewers if viewers is not None else base.viewers,
        cast("Setting | None", setting if setting is not None else base.setting),
        importance if importance is not None else base.importance,
        cast("Strategy | None", strategy if strategy is not None else base.strategy),
        {**base.weights, **weights},
        seed if seed else base.seed,
    )


def _gesture(decision: Decision, rob: Robot, context: Context, folder: Path) -> None:
    """Print the choices, solve the gesture, write it and choices.json (exit 1: unverified)."""
    # here for start-up time: the solve's modules load CasADi and Pinocchio
    from optgesture.front.say import gesture_spec
    from optgesture.pipeline import solve as solve_spec
    from optgesture.pipeline.document import fit_block, write_trajectory
    from optgesture.spec import spec_from_dict

    report = decision.report()
    _print_choices(report)
    spec = gesture_spec(decision, rob, context, folder)
    try:
        with common.err.status(f"solving {spec['name']} ..."):
            result = solve_spec(spec_from_dict(spec, source="say", base_dir=folder))
    except (SolveError, RetimingError) as exc:
        raise common.failed(str(exc)) from None
    except OptGestureError as exc:
        raise bad_input(exc) from None
    print_result(result)
    report["verified"] = result.verified
    report["fit"] = fit_block(result)
    report["degradation"] = list(result.degradation)
    write_atomic(folder / "choices.json", json.dumps(report, indent=1) + "\n")
    name = "trajectory.json" if result.verified else "trajectory.unverified.json"
    write_trajectory(result, folder / name)
    common.out.print(
        f"wrote {escape(str(folder / 'choices.json'))} and {escape(str(folder / name))}"
    )
    if not result.verified:
        raise typer.Exit(EXIT_FAILED)


def _print_choices(report: dict) -> None:
    table = Table(title=f"'{report['utterance']}' -> {report['category']}")
    for col in ("object", "repr.", "interaction", "strategy", "speech", "kinematic", "total"):
        table.add_column(col)
    for c in report["candidates"]:
        s = c["scores"]
        table.add_row(
            c["object"],
            c["representation"],
            *(f"{s[f]:.2f}" for f in ("interaction", "strategy", "speech", "kinematic")),
            f"{c['total']:.3f}",
        )
    common.out.print(table)
    common.out.print(escape(report["why"]))
