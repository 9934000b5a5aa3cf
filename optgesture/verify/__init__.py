"""Verification: a timed trajectory re-checked on its own samples, never on the optimizer's.

- :mod:`~optgesture.verify.names`: :class:`CheckName`, every check's name (one enum);
- :mod:`~optgesture.verify.report`: :class:`Check` and :class:`Report`, what verification says;
- :mod:`~optgesture.verify.limits`: the samples (finite, time grid, joint limits, consistency);
- :mod:`~optgesture.verify.dynamics`: the joints' torques against their effort limits;
- :mod:`~optgesture.verify.tracking`: the hands apart, and at their targets;
- :mod:`~optgesture.verify.trajectory`: :func:`verify`, those checks in order;
- :mod:`~optgesture.verify.collisions`: Coal's distances between the links;
- :mod:`~optgesture.verify.timing`: the stroke's duration, budget and keyword sync.

It may import the robot, goals, collision and timing packages; nothing below it imports it.
The names below are imported on first use (names, report and limits need neither Pinocchio
nor Coal: the file readers use them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from optgesture.lazy import lazy_names

_EXPORTS = {
    "LIMIT_RTOL": "optgesture.verify.limits",
    "POSITION_ATOL": "optgesture.verify.limits",
    "Check": "optgesture.verify.report",
    "CheckName": "optgesture.verify.names",
    "Report": "optgesture.verify.report",
    "Tolerances": "optgesture.verify.tracking",
    "stroke_interval": "optgesture.verify.timing",
    "timing_checks": "optgesture.verify.timing",
    "verify": "optgesture.verify.trajectory",
    "verify_collisions": "optgesture.verify.collisions",
}
__all__ = [
    "LIMIT_RTOL",
    "POSITION_ATOL",
    "Check",
    "CheckName",
    "Report",
    "Tolerances",
    "stroke_interval",
    "timing_checks",
    "verify",
    "verify_collisions",
]

if TYPE_CHECKING:
    from optgesture.verify.collisions import verify_collisions
    from optgesture.verify.limits import LIMIT_RTOL, POSITION_ATOL
    from optgesture.verify.names import CheckName
    from optgesture.verify.report import Check, Report
    from optgesture.verify.timing import stroke_interval, timing_checks
    from optgesture.verify.tracking import Tolerances
    from optgesture.verify.trajectory import verify


__getattr__, __dir__ = lazy_names(__name__, _EXPORTS, __all__)
