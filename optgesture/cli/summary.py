"""The summary table of a solve, as ``solve`` and ``say`` print it.

Rows: the solver, the timing, the legibility, fitting and degradation, the errors, the limits
and the checks.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from rich.markup import escape
from rich.table import Table

from optgesture.cli import common

if TYPE_CHECKING:
    from optgesture.pipeline import Result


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


def _solver_rows(table: Table, result: Result) -> None:
    """The solver's status and effort, the duration, the phases and the speech's start."""
    st, tm = result.path.stats, result.timed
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


def _legibility_rows(table: Table, result: Result) -> None:
    """The fidelity and what each hand keeps in sight; each viewer's reading."""
    m = result.report.metrics
    if "fidelity" in m:
        seen = ", ".join(
            f"{name} {100 * m[f'visible_{name}']:.0f}%" for name in result.robot.effector_names
        )
        table.add_row("legibility", f"fidelity {m['fidelity']:.4f}; in sight: {seen}")
    if result.audience is not None and "boundary_f" in m:
        for i in range(len(result.audience.viewers)):
            table.add_row(f"viewer {i}", _reading_line(m, f"_viewer_{i}"))


def _changed_rows(table: Table, result: Result) -> None:
    """What fitting the stroke to its budget and degrading the shape changed, step by step."""
    from optgesture.pipeline.degrade import (
        short_value,  # here for start-up time: the solve's modules
    )
    from optgesture.timing.fit import summary

    for fit in getattr(result, "fit", ()):
        label, note = ("[yellow]fitted[/]", "") if fit.kept else ("undone", "; it gained little")
        table.add_row(label, escape(f"{fit.lever}: {fit.why}{note}"))
    line = summary(tuple(getattr(result, "fit", ())), getattr(result, "schedule", None))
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


def _accuracy_rows(table: Table, result: Result) -> None:
    """Position and orientation errors, the limits' peak shares, motion, the hands' distance."""
    m = result.report.metrics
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
        table.add_row("closest hands", f"{1e3 * float(m['min_effector_distance_m']):.0f} mm")


def print_result(result: Result) -> None:
    """Print a solve's summary table on ``common.out``."""
    table = Table(title=f"{result.loaded.name} ({result.robot.name})", show_header=False)
    _solver_rows(table, result)
    _legibility_rows(table, result)
    _changed_rows(table, result)
    _accuracy_rows(table, result)
    for c in result.report.checks:
        mark = "[green]ok[/]" if c.passed else "[red]FAILED[/]"
        table.add_row(f"check {c.name}", f"{mark} {c.detail}")
    common.out.print(table)
