"""The cleaning that makes a trajectory document JSON-ready, and its solver and run blocks.

The format is described in :mod:`optgesture.io.trajectory`; the document is made from a
result by :func:`optgesture.pipeline.document.to_dict`. The solver's figures are split in two:
the deterministic ones in ``solver``, the run's (times, whether a solver was built) in ``run``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

#: The solver's figures that vary from run to run: in the ``run`` block, not ``solver``.
RUN_KEYS = (
    "solve_time",
    "build_time",
    "warm_start_time",
    "total_solve_time",
    "solver_built",
    "discarded_solve_time",
)


def clean(x: Any) -> Any:
    """JSON-ready copy: arrays to lists, numpy scalars to Python, NaN/inf to None."""
    if isinstance(x, dict):
        return {str(k): clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [clean(v) for v in x]
    if isinstance(x, np.ndarray):
        if x.dtype.kind == "f" and np.isfinite(x).all():
            return x.tolist()  # Python floats already: no per-element pass (2 MB files)
        return clean(x.tolist())
    if isinstance(x, np.bool_ | bool):
        return bool(x)
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        v = float(x)
        return v if math.isfinite(v) else None
    return x


def solver_block(stats: dict[str, Any]) -> dict[str, Any]:
    """The solver's statistics without the figures that vary from run to run."""
    return {
        k: v
        if k != "attempts"
        else [{a: b for a, b in att.items() if a not in RUN_KEYS} for att in v]
        for k, v in stats.items()
        if k not in RUN_KEYS
    }


def run_block(stats: dict[str, Any]) -> dict[str, Any]:
    """The solver's figures that vary from run to run (wall-clock times, solver reuse)."""
    return {k: stats[k] for k in RUN_KEYS if k in stats}
