"""Re-solves while what failed between the knots can be tightened, each attempt recorded.

Through :func:`optgesture.solve`: the retries are the pipeline's, not a function to call.
"""

import numpy as np

import optgesture
from optgesture.pipeline.document import to_dict
from optgesture.spec import spec_from_dict

from .utils import baseline_problem


def test_separation_attempts_are_recorded(box):
    attempts = box.path.stats.attempts
    assert 1 <= len(attempts) <= 3
    assert box.path.stats.total_iterations == sum(a.iterations for a in attempts)
    assert to_dict(box)["solver"]["total_iterations"] == box.path.stats.total_iterations
    # the last attempt is the one that produced the trajectory
    assert attempts[-1].iterations == box.path.stats.iterations


def test_no_limit_margin_overshoots_between_knots_then_is_widened():
    """Knots on the limits: the spline between them passes one, the re-solve keeps a margin
    of twice the overshoot plus 10 mrad (measured: 0 -> 0.022 rad), and verifies."""
    data = baseline_problem("pr2_box_outline")
    data["optimization"] = dict(data.get("optimization") or {}, limit_margin=0.0)
    r = optgesture.solve(spec_from_dict(data, source="box.yaml"))
    first, *rest = r.path.stats.attempts
    assert first.limit_margin == 0.0 and first.failed == ("position_limits",)
    assert rest and rest[-1].failed == () and r.verified
    assert 0.01 < rest[0].limit_margin <= 0.5
    assert rest[0].separation_margin == first.separation_margin  # only what failed widens
    assert r.path.stats.total_iterations == sum(a.iterations for a in r.path.stats.attempts)
    q = r.timed.positions  # within the limits, on every sample
    assert np.all(q >= r.robot.lower - 1e-9) and np.all(q <= r.robot.upper + 1e-9)
