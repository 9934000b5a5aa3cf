"""What every depiction technique is: a function from the scene to the hands' strokes."""

from __future__ import annotations

from typing import Protocol

from .strokes import Canvas, Strokes


class Technique(Protocol):
    """A depiction technique: from the object, the viewer and the hands to strokes.

    ``hands`` is how two hands share a curve (``auto``, ``rotate``, ``mirror``,
    ``alternate``); a technique that places the hands itself ignores it.
    """

    def __call__(self, scene: Canvas, hands: str = "auto") -> Strokes:
        """The strokes that depict the object (see :class:`Strokes`)."""
        ...
