"""Gesture phases in one trajectory: preparation, stroke, retraction; and their schedule.

The stroke (the traced shape, through the optimized knots) is retimed by TOPP-RA as before.
The preparation runs from the rest posture to the stroke's first knot and the retraction from
its last knot back to rest, each a cubic through its phase knots (placed by the optimizer
along a short way round the object: :mod:`optgesture.nlp.transitions`), time-optimal
under the same limits, starting and ending at rest. The three are sampled together on one
uniform grid.

With speech (:mod:`optgesture.timing.speech`), the stroke starts at the keyword's onset: the
trajectory's time 0 is the start of the preparation, and the utterance starts at
``speech_start`` in trajectory time (negative: the robot starts speaking first). The sync
points follow BML 1.0: start, ready (end of the preparation), stroke_start, stroke (the middle
target), stroke_end, relax (start of the retraction), end.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from optgesture.errors import RetimingError
from optgesture.stopwatch import timed
from optgesture.timing.joined import joined, sampled, worst_ratios
from optgesture.timing.retime import retime
from optgesture.timing.speech import Speech
from optgesture.timing.timed import TimedPath, frozen

SYNC_TOLERANCE = 0.02  # [s] the stroke starts this close to the keyword's onset
MAX_RESCALES = 4  # re-timings of a piece whose samples on the shared grid pass a limit


@dataclass(frozen=True)
class Schedule:
    """When each phase happens, in trajectory time [s].

    Attributes:
        sync_points: BML sync point name -> time [s].
        stroke: ``(start, end)`` of the stroke [s].
        speech: the speech timing, or None.
        speech_start: when the utterance starts [s] (None without speech).
        budget: the longest the stroke may take [s], or None.
        phases: durations of ``preparation``, ``stroke``, ``retraction`` [s].

    """

    sync_points: dict[str, float]
    stroke: tuple[float, float]
    speech: Speech | None = None
    speech_start: float | None = None
    budget: float | None = None
    phases: dict[str, float] = field(default_factory=dict)

    def words(self) -> list[dict[str, float | str]]:
        """The words with their times in trajectory time."""
        if self.speech is None or self.speech_start is None:
            return []
        o = self.speech_start
        return [{"word": w.text, "start": w.start + o, "end": w.end + o} for w in self.speech.words]


def reversals(X: np.ndarray, first: int, last: int) -> list[int]:
    """Stroke knots where the joint path turns back (consecutive steps at > 90 degrees).

    A smooth path through such a knot nearly stops in every joint at once, which TOPP-RA
    cannot time ("not controllable"); the stroke is split there and each part stops at it,
    as a hammer stops at the top and the bottom of its swing.
    """
    out = []
    for k in range(first + 1, last):
        d0, d1 = X[k] - X[k - 1], X[k + 1] - X[k]
        if d0 @ d1 < 0:
            out.append(k)
    return out


def _shares(paths, stroke_ids, v, a, rate, memo) -> dict[int, float]:
    """Each stroke part's share of a requested stroke duration: its share of the optimum."""
    t = {i: retime(paths[i], v, a, rate=rate, memo=memo).duration for i in stroke_ids}
    total = sum(t.values()) or 1.0
    return {i: t[i] / total for i in stroke_ids}


@timed("retime")
def with_phases(  # 9 parameters: the knots, the stroke's bounds, the limits, the timing keys
    knots: np.ndarray,
    first: int,
    last: int,
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    duration: float | None,
    rate: float,
    interpolation: str = "cubic",
    stops: tuple[int, ...] = (),
) -> tuple[TimedPath, tuple[float, float]]:
    """Preparation, stroke, retraction through ``knots``, sampled on one uniform grid.

    Each phase is retimed on its own, from rest to rest: the hands stop at the stroke's
    start ("ready") and end ("relax"), and at the stroke's ``stops`` (a traced box's corners:
    a spline through a corner swings past it). A stroke that TOPP-RA cannot time in those
    pieces (a path that turns back, as a hammer's swing) is also split at its turns
    (:func:`reversals`) and stops there.

    Args:
        knots: (K, nv) every knot: the preparation's (from the rest posture), the
            stroke's from ``first`` to ``last``, the retraction's (to rest) [rad].
        first: index of the stroke's first knot.
        last: index of the stroke's last knot.
        velocity_limits: (nv,) [rad/s].
        acceleration_limits: (nv,) [rad/s^2].
        duration: the stroke's duration [s], or None (time-optimal).
        rate: output rate [Hz].
        interpolation: the stroke's interpolation (``cubic`` or ``pchip``).
        stops: stroke knots (``first < k < last``) where the hands stop.

    Returns:
        The trajectory (``knot_times`` of every knot; ``minimal_duration``,
        ``requested_duration`` and ``duration_feasible`` of the stroke) and the stroke's
        ``(start, end)`` [s].

    """
    args = (velocity_limits, acceleration_limits, duration, rate, interpolation)
    held = sorted({int(k) for k in stops if first < k < last})
    try:
        return _with_phases(knots, first, last, held, *args)
    except RetimingError:
        turns = sorted(set(held) | set(reversals(np.asarray(knots, float), first, last)))
        if turns == held:
            raise
        return _with_phases(knots, first, last, turns, *args)


def stopping(
    knots: np.ndarray,
    stops: tuple[int, ...],
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    duration: float | None,
    rate: float,
    interpolation: str = "cubic",
) -> TimedPath:
    """A stroke alone (no preparation or retraction) through ``knots``, stopping at ``stops``.

    As :func:`with_phases` with preparation and retraction of zero length: each piece between
    stops is retimed from rest to rest, and a requested ``duration`` [s] is shared among them.
    """
    X = np.asarray(knots, float)
    padded = np.vstack([X[:1], X, X[-1:]])  # stationary preparation and retraction
    timed_path, _ = with_phases(
        padded,
        1,
        len(X),
        velocity_limits,
        acceleration_limits,
        duration,
        rate,
        interpolation,
        tuple(int(k) + 1 for k in stops),
    )
    return dataclasses.replace(timed_path, knot_times=frozen(timed_path.knot_times[1:-1]))


def _with_phases(  # 9 parameters: with_phases', the stroke's cuts for its stops
    knots: np.ndarray,
    first: int,
    last: int,
    turns: list[int],
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    duration: float | None,
    rate: float,
    interpolation: str = "cubic",
) -> tuple[TimedPath, tuple[float, float]]:
    """:func:`with_phases`, the stroke cut at the knots ``turns`` (see there for the rest)."""
    X = np.asarray(knots, float)
    v, a = np.asarray(velocity_limits, float), np.asarray(acceleration_limits, float)
    cuts = [first, *turns, last]
    paths = [X[: first + 1]] + [X[i : j + 1] for i, j in zip(cuts[:-1], cuts[1:], strict=True)]
    paths.append(X[last:])
    n = len(paths)
    stroke_ids = range(1, n - 1)
    memo: dict = {}  # TOPP-RA's results: the stroke is timed twice, pieces again after rescaling
    shares = _shares(paths, stroke_ids, v, a, rate, memo) if duration is not None else None
    scale = np.ones(n)
    for _ in range(MAX_RESCALES):
        pieces = [
            retime(
                q,
                v * scale[i],
                a * scale[i] ** 2,
                duration=None if shares is None or i not in stroke_ids else duration * shares[i],
                rate=rate,
                interpolation=interpolation if i in stroke_ids else "cubic",
                memo=memo,
            )
            for i, q in enumerate(paths)
        ]
        run = sampled(pieces, rate)
        worst = worst_ratios(run, v, a)
        if np.all(worst <= 1.0 + 1e-9):
            break
        scale = np.where(worst > 1.0 + 1e-9, scale / (worst * (1.0 + 1e-6)), scale)
    stroke = (float(run.offsets[1]), float(run.offsets[-1]))
    return joined(run, stroke_ids, duration, scale), stroke


def schedule(
    timed: TimedPath,
    stroke: tuple[float, float],
    target_times: np.ndarray,
    speech: Speech | None,
    budget: float | None,
) -> Schedule:
    """The sync points of a timed gesture, and when the utterance starts.

    Args:
        timed: the whole trajectory.
        stroke: ``(start, end)`` of the stroke [s].
        target_times: (M,) when each goal tuple is reached [s].
        speech: the speech timing, or None.
        budget: the stroke budget [s] given in the spec, or None (with speech: from the
            keyword's onset to the end of the utterance).

    """
    t = np.sort(np.asarray(target_times, float))
    sync = {
        "start": 0.0,
        "ready": stroke[0],
        "stroke_start": stroke[0],
        "stroke": float(t[len(t) // 2]) if len(t) else stroke[0],
        "stroke_end": stroke[1],
        "relax": stroke[1],
        "end": float(timed.duration),
    }
    speech_start = None
    if speech is not None:
        speech_start = stroke[0] - speech.onset
        if budget is None:
            budget = speech.end - speech.onset
    phases = {
        "preparation": stroke[0],
        "stroke": stroke[1] - stroke[0],
        "retraction": float(timed.duration) - stroke[1],
    }
    return Schedule(sync, stroke, speech, speech_start, budget, phases)
