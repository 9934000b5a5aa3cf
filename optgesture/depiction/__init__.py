"""Depiction techniques: how the hands show an object (trace its outline, enclose its size).

Each technique maps a :class:`Canvas` (object mesh, viewer, hands, separation) to
:class:`Strokes`: per hand, ordered strokes sampled by arc length, whose knots are the
hands' simultaneous targets. ``points`` and ``outline`` (the samplers of
:mod:`optgesture.shapes`) are not strokes and are not here.
"""

from .assign import ASSIGNMENTS
from .base import Technique
from .choose import auto, choose
from .enclose import enclose
from .mold import mold
from .strokes import Canvas, DepictionError, Stroke, Strokes
from .trace import trace

#: The techniques that draw strokes, by spec name (``depiction.technique``).
STROKE_TECHNIQUES: dict[str, Technique] = {
    "trace": trace,
    "enclose": enclose,
    "mold": mold,
    "auto": auto,
}

__all__ = [
    "ASSIGNMENTS",
    "STROKE_TECHNIQUES",
    "DepictionError",
    "Canvas",
    "Stroke",
    "Strokes",
    "Technique",
    "auto",
    "choose",
    "enclose",
    "mold",
    "trace",
]
