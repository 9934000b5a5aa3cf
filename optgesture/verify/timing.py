"""Timing checks of a scheduled gesture: the stroke's duration, its budget, the keyword sync.

Part of the verification: each is a :class:`~optgesture.verify.report.Check`, and a failed one keeps
the gesture from being presented as a success.
"""

from __future__ import annotations

import numpy as np

from optgesture.spec.timing import TimingSpec
from optgesture.timing.phases import SYNC_TOLERANCE, Schedule
from optgesture.timing.timed import TimedPath
from optgesture.verify.names import CheckName
from optgesture.verify.report import Check


def stroke_interval(timed: TimedPath, knot_of_tuple: np.ndarray) -> tuple[float, float]:
    """The stroke's start and end: its first and last tuples' times [s]."""
    kt = knot_of_tuple
    return float(timed.knot_times[kt[0]]), float(timed.knot_times[kt[-1]])


def timing_checks(
    s: TimingSpec, plan: Schedule, target_times: np.ndarray, timed: TimedPath
) -> list[Check]:
    """The stroke's duration (as requested, within its budget) and the keyword sync.

    Args:
        s: the spec's timing section.
        plan: the schedule.
        target_times: (M,) when each tuple is reached [s].
        timed: the trajectory.

    """
    out = []
    length = plan.stroke[1] - plan.stroke[0]
    if s.phases and s.duration is not None:
        out.append(
            Check(
                CheckName.STROKE_DURATION,
                abs(length - s.duration) <= 1e-6,
                length,
                s.duration,
                f"stroke {length:.3f} s (requested {s.duration:.3f} s; shortest feasible "
                f"{timed.minimal_duration:.3f} s)",
            )
        )
    if plan.budget is not None:
        fits = length <= plan.budget + 1e-6
        verb = "within" if fits else "exceeds"
        out.append(
            Check(
                CheckName.STROKE_BUDGET,
                fits,
                length,
                plan.budget,
                f"stroke {length:.3f} s {verb} its budget of {plan.budget:.3f} s",
            )
        )
    if plan.speech is not None and plan.speech_start is not None:
        onset = plan.speech_start + plan.speech.onset
        first = float(np.min(target_times))
        gap = abs(first - onset)
        word = plan.speech.words[plan.speech.keyword].text
        out.append(
            Check(
                CheckName.KEYWORD_SYNC,
                gap <= SYNC_TOLERANCE,
                gap,
                SYNC_TOLERANCE,
                f"first target at {first:.3f} s, '{word}' starts at {onset:.3f} s "
                f"({1e3 * gap:.1f} ms apart; tolerance {1e3 * SYNC_TOLERANCE:.0f} ms); the "
                f"utterance starts at {plan.speech_start:+.3f} s",
            )
        )
    return out
