"""What the PNG plots share: the resolution, the hands' colours, a figure, its PNG and title.

Matplotlib is used through its object API with the Agg canvas only (no pyplot state, no
display). A PNG is rendered to bytes first, then written with
:func:`optgesture.atomic.write_atomic`, so a failed plot never leaves a partial file.
"""

from __future__ import annotations

import io
import logging
from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from optgesture.atomic import write_atomic
from optgesture.robot.model import Robot

logger = logging.getLogger(__name__)

DPI = 100
HAND_COLORS = ("#e4572e", "#2e86ab", "#76b041", "#f3a712")  # as the playback page


def effectors(doc: dict[str, Any], robot: Robot) -> list[dict[str, Any]]:
    """The document's end-effectors (or the robot's, if the document lists none)."""
    effs = doc.get("end_effectors") or [{"name": n, "targets": []} for n in robot.effector_names]
    return [e for e in effs if e["name"] in robot.effector_names]


def new_figure(width: float, height: float) -> Figure:
    """A figure of ``width`` x ``height`` [inch] on an Agg canvas."""
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def save_png(fig: Figure, path: str | Path, dpi: int = DPI) -> Path:
    """Render a figure to PNG bytes and write them atomically."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, pil_kwargs={"compress_level": 1})  # fast encoding
    out = write_atomic(path, buf.getvalue())
    logger.debug("wrote %s", out)
    return out


def heading(doc: dict[str, Any]) -> str:
    """The first line of a plot's title: the trajectory's name, duration and verification."""
    dur = float(doc["times"][-1] - doc["times"][0])
    ok = "verified" if doc.get("verified") else "NOT verified"
    return f"{doc.get('name', 'trajectory')}: {dur:.2f} s, {ok}"
