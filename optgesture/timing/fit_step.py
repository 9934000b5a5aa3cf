"""A fitting step's record (:class:`FitStep`), as the trajectory file keeps it and reads it back.

The steps themselves are chosen by :func:`optgesture.timing.fit.next_fit`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal

from optgesture.errors import TrajectoryFormatError

Lever = Literal["faster", "smaller"]
Bound = Literal["acceleration", "velocity"]


@dataclass(frozen=True)
class FitStep:
    """One re-solve of the fitting rule.

    Attributes:
        lever: ``faster`` (``timing.comfort``) or ``smaller`` (``object.size``).
        key: the spec key changed.
        before: its value before: ``(velocity, acceleration)`` fractions, or a size [m].
        after: its value after.
        bound: the prediction used: ``acceleration`` (duration ~ x^(-1/2)) or ``velocity``
            (~ x^(-1)).
        stroke_before: the stroke's duration that failed [s].
        predicted: the stroke's duration the bound predicts after the step [s].
        stroke_after: the re-solved stroke's duration [s] (None until it is measured).
        budget: the stroke budget [s].
        why: one line for people.
        kept: False when the re-solve gained less than
            :data:`optgesture.timing.fit.EFFECTIVE` of the predicted gain: the step is undone
            (a smaller object that is not faster is only smaller) and its lever not tried
            again.

    """

    lever: Lever
    key: str
    before: float | tuple[float, float]
    after: float | tuple[float, float]
    bound: Bound
    stroke_before: float
    predicted: float
    stroke_after: float | None
    budget: float
    why: str
    kept: bool = True

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (tuples as lists)."""
        out = dataclasses.asdict(self)
        for k in ("before", "after"):
            out[k] = list(out[k]) if isinstance(out[k], tuple) else out[k]
        return out


def steps_from(doc: dict[str, Any], source: str) -> tuple[FitStep, ...]:
    """The fitting steps of a trajectory document (none in files written before them).

    Raises:
        TrajectoryFormatError: the ``fit`` block is malformed.

    """
    block = doc.get("fit")
    if block is None:
        return ()
    names = {f.name for f in dataclasses.fields(FitStep)}
    try:
        out = []
        for rec in block["steps"]:
            if set(rec) != names:
                raise TypeError(rec)
            vals: dict[str, Any] = {
                k: tuple(v) if isinstance(v, list) else v for k, v in rec.items()
            }
            out.append(FitStep(**vals))
        return tuple(out)
    except (TypeError, KeyError):
        raise TrajectoryFormatError(
            f"{source}: fit.steps must be a list of fitting steps ({', '.join(sorted(names))})"
        ) from None
