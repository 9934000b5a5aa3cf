"""The search space of a tuning study: which cost weights, within which ranges.

Each weight ranges within a factor 10 of the spec's value (legibility 0 to 0.9), unless
``--param NAME=LOW:HIGH`` sets its range or ``NAME=off`` leaves it as is; the best weights
come back as a YAML snippet (:func:`snippet`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import yaml

from optgesture.errors import OptGestureError
from optgesture.spec import LoadedSpec
from optgesture.spec.load import set_key

# name -> (dotted spec key, log scale)
PARAMS = {
    "orientation": ("optimization.weights.orientation", True),
    "velocity": ("optimization.weights.velocity", True),
    "acceleration": ("optimization.weights.acceleration", True),
    "rest": ("optimization.weights.rest", True),
    "legibility": ("legibility.weight", False),
}
# the position weight sets the scale of the cost: only the others' ratios to it matter


@dataclass(frozen=True)
class Param:
    """One tuned weight: its spec key and range."""

    name: str
    key: str
    low: float
    high: float
    log: bool


def current(loaded: LoadedSpec, key: str) -> float:
    """The validated spec's value at a dotted key (defaults filled in)."""
    value: Any = functools.reduce(getattr, key.split("."), loaded.spec)
    return float(value)


def search_space(loaded: LoadedSpec, overrides: list[str] | None = None) -> list[Param]:
    """The tuned weights: each within a factor 10 of the spec's value (legibility 0..0.9).

    Args:
        loaded: the spec.
        overrides: ``NAME=LOW:HIGH`` to set a range, ``NAME=off`` to leave a weight as is.

    Raises:
        OptGestureError: an unknown name or a malformed range (the valid names listed).

    """
    space: dict[str, Param] = {}
    for name, (key, log_scale) in PARAMS.items():
        if name == "legibility":
            space[name] = Param(name, key, 0.0, 0.9, False)
            continue
        v = current(loaded, key)
        lo, hi = (v / 10, v * 10) if v > 0 else (1e-3, 10.0)
        space[name] = Param(name, key, lo, hi, log_scale)
    for item in overrides or []:
        name, sep, rng = item.partition("=")
        if not sep or name not in PARAMS:
            raise OptGestureError(
                f"--param '{item}': expected NAME=LOW:HIGH or NAME=off with NAME one of: "
                f"{', '.join(PARAMS)}"
            )
        if rng == "off":
            space.pop(name, None)
            continue
        lo_s, sep, hi_s = rng.partition(":")
        try:
            lo, hi = float(lo_s), float(hi_s)
        except ValueError:
            raise OptGestureError(f"--param '{item}': LOW:HIGH must be two numbers") from None
        log_scale = PARAMS[name][1]
        if not (sep and math.isfinite(lo) and math.isfinite(hi) and lo < hi) or (
            log_scale and lo <= 0
        ):
            raise OptGestureError(
                f"--param '{item}': need LOW < HIGH" + (" and LOW > 0" if log_scale else "")
            )
        if name == "legibility" and not (0 <= lo and hi < 1):
            raise OptGestureError(f"--param '{item}': legibility lies in [0, 1)")
        space[name] = Param(name, PARAMS[name][0], lo, hi, log_scale)
    if not space:
        raise OptGestureError("--param: every weight is off; nothing to tune")
    return list(space.values())


def snippet(params: dict[str, float], header: str) -> str:
    """The best weights as a YAML snippet to paste into a spec."""
    doc: dict = {}
    for name, value in params.items():
        set_key(doc, PARAMS[name][0], float(f"{value:.6g}"))
    lines = [f"# {line}" for line in header.splitlines()]
    return "\n".join(lines) + "\n" + yaml.safe_dump(doc, sort_keys=True)
