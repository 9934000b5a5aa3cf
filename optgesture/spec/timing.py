"""The spec's timing: retiming, the phases, comfort limits, fitting the budget, speech."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from optgesture.spec.strict import NO_BOOL, Onset, Seconds, Strict


class WordSpec(Strict):
    """One word of the utterance, as a TTS engine reports its boundaries.

    Attributes:
        word: the word.
        start: its onset from the start of the utterance [s].
        end: its end [s].

    """

    word: str
    start: Onset
    end: Onset


Fraction = Annotated[float, Field(gt=0, le=1), NO_BOOL]  # a share of a limit, in (0, 1]


class ComfortSpec(Strict):
    """The share of the hardware limits the human timing profile keeps within.

    Attributes:
        velocity: of every joint's velocity limit, (0, 1]; default: the robot config's
            ``comfort.velocity``.
        acceleration: of every joint's acceleration limit, (0, 1]; default: the robot
            config's ``comfort.acceleration``.

    """

    velocity: Fraction | None = None
    acceleration: Fraction | None = None


class FitSpec(Strict):
    """Fitting a stroke over its budget before degradation (``optgesture.timing.fit``).

    Attributes:
        enabled: make the stroke faster, then smaller, before degrading; off: degrade at once.
        max_comfort: ``faster`` raises ``timing.comfort`` up to this share of the hardware
            limits, (0, 1].
        min_size: ``smaller`` scales ``object.size`` down to this share of the original,
            (0, 1].
        attempts: re-solves the rule may take in all, [1, 8].

    """

    enabled: bool = True
    max_comfort: Fraction = 0.8
    min_size: Fraction = 0.7
    attempts: Annotated[int, Field(ge=1, le=8), NO_BOOL] = 4


class TimingSpec(Strict):
    """Retiming of the joint path, its phases, and their timing from speech.

    Attributes:
        duration: duration of the stroke (the traced shape), (0, 120] [s]; default: as fast
            as the limits allow (within the stroke budget).
        phases: add the preparation (rest posture to the first tuple) and the retraction
            (last tuple back to rest) around the stroke, in the same trajectory.
        utterance: the sentence the gesture goes with.
        words: word timings (every word of the utterance, in order); default: estimated
            from ``utterance`` at ``speaking_rate``.
        keyword: the word the stroke illustrates: the stroke starts at its onset.
        speaking_rate: for estimated word timings [words/s].
        stroke_budget: the longest the stroke may take, (0, 120] [s]; default: from the keyword's
            onset to the end of the utterance (with a keyword), else unbounded.
        rate: sample rate of the output trajectory [Hz].
        interpolation: the joint path between knots: ``cubic`` (C2 spline; it can swing a
            little past the knots, which the re-solves of ``optgesture.pipeline`` correct) or
            ``pchip`` (shape-preserving, C1: no joint leaves the range of its neighbouring
            knots, but gestures took 65% longer on 15 test problems).
        profile: how the path is timed: ``human`` (the stroke at the two-thirds power law,
            rest to rest between corner stops, the phases minimum-jerk, within the comfort
            limits: :mod:`optgesture.timing.human`) or ``optimal`` (time-optimal at the
            hardware limits, TOPP-RA: :mod:`optgesture.timing.retime`).
        comfort: the share of the hardware limits the ``human`` profile keeps within
            (default: the robot config's ``comfort``).
        fit: over its budget, the stroke is made faster (``comfort``), then smaller, before
            degradation drops points.

    """

    duration: Seconds | None = None
    phases: bool = True
    utterance: str | None = None
    words: list[WordSpec] | None = None
    keyword: str | None = None
    speaking_rate: Annotated[float, Field(gt=0, le=10), NO_BOOL] = 2.5
    stroke_budget: Seconds | None = None
    interpolation: Literal["cubic", "pchip"] = "cubic"
    rate: Annotated[float, Field(ge=100.0, le=2000.0), NO_BOOL] = 200.0
    profile: Literal["human", "optimal"] = "human"
    comfort: ComfortSpec = ComfortSpec()
    fit: FitSpec = FitSpec()
