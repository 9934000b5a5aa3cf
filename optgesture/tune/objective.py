"""What a tuning trial scores: verified metrics, weighed by the user's priorities.

Eight terms, each a figure of the verified trajectory (smaller is better):

- ``tracking``: mean position error of the goals [mm];
- ``legibility``: the viewers' image-plane fidelity (symmetric Chamfer distance over the
  projected size [-], :mod:`optgesture.legibility.fidelity`);
- ``smoothness``: the dimensionless squared jerk of the trajectory [-]
  (:func:`optgesture.timing.smoothness.trajectory_jerk`);
- ``duration``: how far the stroke misses its requested duration, or overruns its budget,
  as a fraction of it [-] (0 when it fits);
- ``boundary``: 1 - the boundary F of the stroke against the viewers' silhouette contours
  [-] (:mod:`optgesture.legibility.contour`);
- ``identification``: (1 - the object's identification margin) / 2 [-]: 0 when the trace
  reads as the object and nothing else comes close, above 0.5 when another shape reads first
  (:mod:`optgesture.legibility.recognize`);
- ``sparc``: minus the stroke's spectral arc length (``stroke_sparc``, the worst hand's) [-]:
  1.41 for a minimum-jerk bell, more for every added sub-movement (maximizes SPARC);
- ``power_law``: how far the hands' power-law exponent (``power_law_exponent``) lies from
  the human -1/3 [-]; where the fit is ill-posed (a circle drawn as a circle) it counts 1/3,
  as a constant speed's exponent 0 would (:mod:`optgesture.timing.motion`).

The first four have priority 1 unless told, the last four 0 (ask for them with
``--priority boundary=1``). The terms have different units, so each is divided by its value
on a reference trial (the first verified one: the spec's own weights, which a study runs
first) and the objective is the priority-weighted mean of the ratios: 1.0 scores like the
spec's weights, 0.8 is 20% better on what the user asked for. Each ratio is
``(term + floor) / (reference + floor)``: the floors (0.1 mm, 0.001, 1, 1%, 0.01, 0.01, 0.01,
0.01) keep
a term that is zero on the reference (a duration that fits exactly) from dividing by zero,
and mark the differences too small to matter.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from optgesture.assignments import parse_assignments
from optgesture.errors import OptGestureError
from optgesture.timing.motion import HUMAN_EXPONENT

TERMS = (
    "tracking",
    "legibility",
    "smoothness",
    "duration",
    "boundary",
    "identification",
    "sparc",
    "power_law",
)
FLOORS = {
    "tracking": 0.1,
    "legibility": 1e-3,
    "smoothness": 1.0,
    "duration": 0.01,
    "boundary": 0.01,
    "identification": 0.01,
    "sparc": 0.01,
    "power_law": 0.01,
}
#: Each term's priority when the user gives none.
DEFAULT_PRIORITIES = dict.fromkeys(TERMS, 1.0) | dict.fromkeys(
    ("boundary", "identification", "sparc", "power_law"), 0.0
)


def terms_of(result: Any) -> dict[str, float]:
    """The terms of a solved result (see the module's docstring)."""
    m = result.report.metrics
    exponent = float(m["power_law_exponent"])
    timing = result.loaded.spec.timing
    plan = result.schedule
    stroke = plan.phases["stroke"] if plan is not None else result.timed.duration
    if timing.duration is not None:
        fit = abs(stroke - timing.duration) / timing.duration
    elif plan is not None and plan.budget:
        fit = max(0.0, stroke - plan.budget) / plan.budget
    else:
        fit = 0.0
    return {
        "tracking": float(m["position_error_mean_mm"]),
        "legibility": float(m.get("fidelity", 0.0)),
        "smoothness": float(m["dimensionless_jerk"]),
        "duration": float(fit),
        "boundary": 1.0 - float(m.get("boundary_f", 1.0)),
        "identification": 0.5 * (1.0 - float(m.get("identification_margin", 1.0))),
        "sparc": -float(m["stroke_sparc"]),
        "power_law": abs(exponent - HUMAN_EXPONENT) if math.isfinite(exponent) else 1 / 3,
    }


def parse_priorities(items: list[str] | None) -> dict[str, float]:
    """``["tracking=2", "boundary=1"]`` -> every term's priority (:data:`DEFAULT_PRIORITIES`).

    Raises:
        OptGestureError: an unknown term, a value that is not a number >= 0, or all zero.

    """
    out = dict(DEFAULT_PRIORITIES)
    out.update(parse_assignments(items, "--priority", TERMS, "term"))
    if sum(out.values()) <= 0:
        raise OptGestureError("--priority: at least one term needs a priority > 0")
    return out


def score(
    terms: Mapping[str, float], reference: Mapping[str, float], priorities: Mapping[str, float]
) -> float:
    """The objective: the priority-weighted mean of each term over its reference value."""
    total = sum(priorities.values())
    used = [t for t in TERMS if priorities.get(t, 0.0) > 0]
    ratios = ((terms[t] + FLOORS[t]) / (reference[t] + FLOORS[t]) for t in used)
    return sum(priorities[t] * r for t, r in zip(used, ratios, strict=True)) / total
