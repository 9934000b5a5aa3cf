"""Visualization of trajectory files; :mod:`optgesture.viz.plots` (``joints``, ``speed``) draw PNGs.

The plotting names below are imported lazily, so ``import optgesture.viz`` does not import
matplotlib (about 0.5 s); the first use of a plotting function does.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from optgesture.viz.joints import plot_joints
    from optgesture.viz.plots import (
        effector_paths,
        plot_paths,
        plot_viewer,
        project_to_viewer,
        write_plots,
    )
    from optgesture.viz.speed import plot_speed

__all__ = [
    "effector_paths",
    "plot_joints",
    "plot_paths",
    "plot_speed",
    "plot_viewer",
    "project_to_viewer",
    "write_plots",
]


def __getattr__(name: str) -> Any:
    """Import the plotting functions on first access."""
    if name in __all__:
        module = {"plot_speed": "speed", "plot_joints": "joints"}.get(name, "plots")
        return getattr(importlib.import_module(f"optgesture.viz.{module}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
