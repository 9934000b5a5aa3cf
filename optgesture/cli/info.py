"""``optgesture schema`` and ``optgesture info``: the spec's JSON Schema, a trajectory's summary."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape

from optgesture.atomic import write_atomic
from optgesture.cli import common
from optgesture.cli.common import app, bad_input, warn_all
from optgesture.errors import TrajectoryFormatError


@app.command()
def schema(
    output: Annotated[Path | None, typer.Option("--output", "-o", help="Write to a file.")] = None,
) -> None:
    """Print (or write) the JSON Schema of gesture problem specs."""
    from optgesture.spec import json_schema  # here for start-up time: pydantic

    text = json.dumps(json_schema(), indent=2) + "\n"
    if output is None and common.out.is_terminal:
        common.out.print_json(text)
        return
    if output is None:  # a pipe: rich would print the same text, 65 ms later (its highlighter)
        common.out.file.write(text)
        return
    try:
        write_atomic(output, text)
    except OSError as exc:
        raise bad_input(f"{output}: cannot write ({exc.strerror})") from None


@app.command()
def info(
    trajectory: Annotated[Path, typer.Argument(help="A trajectory.json file.")],
) -> None:
    """Summarize a trajectory file; warn when its robot config or URDF differs here."""
    # here for start-up time: the reader loads NumPy and the robot configs' models
    from optgesture.io.provenance import resolve
    from optgesture.io.trajectory import read_trajectory

    try:
        doc = read_trajectory(trajectory)
    except TrajectoryFormatError as exc:
        raise bad_input(exc) from None
    v = doc.get("verification", {})
    common.out.print(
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
        common.out.print(escape(f"URDF {found.urdf_ref}: {found.urdf} ({how})"), soft_wrap=True)
    warn_all(found.warnings)
