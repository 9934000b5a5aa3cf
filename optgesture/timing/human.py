"""The human timing profile: the stroke at the two-thirds power law, the phases minimum-jerk.

The joint path is the one TOPP-RA times (the spline through the knots,
:func:`optgesture.timing.path.joint_spline`); only its timing differs
(:mod:`optgesture.timing.clock`):

- the **stroke**, cut at its corner stops into pieces each from rest to rest, moves the hands
  at ``v = k kappa^(-1/3)`` along their paths (the two-thirds power law, Lacquaniti et al.
  1983): slow in the bends, faster on the straights. The hands' paths come from forward
  kinematics on dense samples of the joint path; their curvature ``kappa`` is clipped to
  ``[1, 20] / size`` (``size``: the largest extent of a hand's stroke, so a straight moves as
  a circle as wide as the stroke, and a corner does not stop the hand) and smoothed over
  :data:`~optgesture.timing.pace.SMOOTHING` of a knot interval. The hands that draw set the
  pace (a hand holding still while the other draws does not); mirrored hands draw alike.
  Where the arm's joints would race to keep that pace
  (:data:`~optgesture.timing.pace.JOINT_PACE`), they set it. The gain ``k`` rises from rest
  and falls back to it over :data:`RAMP` of each piece (:func:`optgesture.timing.minjerk.
  plateau`), and varies slowly along the piece, as high as the limits allow locally
  (:mod:`optgesture.timing.gain`: the PR2's ball 6.41 -> 4.73 s at comfort 0.5 of the
  former 3 / 4 rad/s^2, TOPP-RA's 3.65 s; 3.80 s at today's, TOPP-RA's 3.04 s), unless
  that would roughen the hands' speed; each piece at its own limits
  (:data:`~optgesture.timing.pace.GAIN` False: one tempo, ``k`` set by the tightest spot).
  The hands hold still for :data:`HOLD` at each corner stop. A stroke that turns back in
  joint space (a hammer's swing, :func:`optgesture.timing.phases.reversals`) also stops at
  its turns, without a hold, where that takes at most :data:`TURN_GAIN` of the time in one
  piece (a use gesture's strikes, timed in one piece, took 78 s to round their turns;
  stopping there, 6.4 s).
- the **preparation** and the **retraction** run minimum-jerk (Flash and Hogan, 1985) along
  the joint path's arc length, each joint measured in its velocity limit: a bell of speed.
  (Minimum jerk along the hands' arc length instead took the PR2's ball 3.6 s for its
  preparation at the hardware limits, 2.1 s in joint space, TOPP-RA 1.5 s: where a phase path
  bends in joint space near the stroke, the hands slow little while the wrists turn fast.)

Every phase takes the shortest duration within the (comfort) limits on dense samples, closed
form since velocities scale with ``1 / T`` and accelerations with ``1 / T^2``; a requested
stroke duration is met exactly by choosing ``k``, or is refused (:class:`DurationError`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optgesture.errors import DurationError
from optgesture.stopwatch import timed
from optgesture.timing.clock import ClockedPath
from optgesture.timing.pace import Hands, extent, piece_path
from optgesture.timing.phases import reversals
from optgesture.timing.timed import TimedPath, frozen, sample_times
from optgesture.timing.timeline import Piece, Timeline, knot_times, piece

#: Hold at a corner stop [s]: long enough to read as a stop (20 samples at 200 Hz), short
#: against a piece of a traced outline (0.4 to 1 s).
HOLD = 0.1
#: Share of a stroke piece over which the speed rises from rest (and falls back) [-].
RAMP = 0.3
#: A stroke that turns back stops at its turns when that takes at most this share of the
#: time in one piece (each piece is a spline of its own, off the path the collision avoidance
#: saw: Talos's points baseline, split at its turns, met fingertip with fingertip) [-].
TURN_GAIN = 0.5
#: Relative margin on the shortest duration, so the output's samples keep the limits [-].
MARGIN = 1e-4
#: Relative tolerance on a requested duration below the shortest [-].
DURATION_TOLERANCE = 1e-6


#: The pieces of a stroke (their clocked paths and knots' parameters), their clocks' lengths
#: and the slowest one's pace.
Stroke = tuple[list[tuple[ClockedPath | None, np.ndarray]], np.ndarray, float]


@dataclass(frozen=True, eq=False)
class _Knots:
    """The knots to time, the hands that set the stroke's pace, and the limits to keep."""

    X: np.ndarray  # (K, nv) [rad]
    hands: Hands
    draw: np.ndarray  # (K, n) whether each hand draws at each knot
    size: float  # the largest extent of a hand's stroke [m]
    v: np.ndarray  # (nv,) velocity limits [rad/s]
    a: np.ndarray  # (nv,) acceleration limits [rad/s^2]

    def stroke(self, cuts: list[int], interpolation: str) -> Stroke:
        """The pieces between ``cuts``, their clocks' lengths, and the slowest one's pace."""
        X, hands, draw, size, v, a = self.X, self.hands, self.draw, self.size, self.v, self.a
        pieces = [
            piece_path(X[i : j + 1], interpolation, hands, draw[i : j + 1], size, RAMP, v, a)
            for i, j in zip(cuts[:-1], cuts[1:], strict=True)
        ]
        lengths = np.array([0.0 if p is None else p.length for p, _ in pieces])
        pace = max(
            (p.shortest(v, a) / p.length for p, _ in pieces if p is not None and p.length > 0),
            default=0.0,
        )
        return pieces, lengths, pace

    def strokes(
        self, first: int, last: int, held: list[int], interpolation: str
    ) -> tuple[list[int], Stroke]:
        """The stroke's cuts and pieces: at its stops, and at its turns if that saves time.

        A stroke that turns back stops at its turns too when that takes at most
        :data:`TURN_GAIN` of the time in one piece. Each piece's duration is in proportion to
        its clock at the slowest piece's pace (one tempo; with the varying gain each clock is
        its piece's shortest duration).
        """
        cuts = [first, *held, last]
        stroke = self.stroke(cuts, interpolation)
        turns = sorted({first, last, *held, *reversals(self.X, first, last)})
        if len(turns) > len(cuts):
            split = self.stroke(turns, interpolation)
            if split[2] * split[1].sum() < TURN_GAIN * stroke[2] * stroke[1].sum():
                return turns, split
        return cuts, stroke

    def phase(self, X: np.ndarray) -> tuple[ClockedPath | None, np.ndarray]:
        """A preparation's or a retraction's clocked path (the joints' arc length)."""
        return piece_path(X, "cubic", self.hands, None, self.size, None, self.v, self.a)


@timed("retime")
def human_timing(  # 11 parameters: the knots, the stroke's, the limits, the spec's timing keys
    knots: np.ndarray,
    first: int,
    last: int,
    stops: tuple[int, ...],
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    hands: Hands,
    drawing: np.ndarray | None = None,
    duration: float | None = None,
    rate: float = 200.0,
    interpolation: str = "cubic",
) -> tuple[TimedPath, tuple[float, float]]:
    """Preparation, stroke (stopping at ``stops``), retraction, timed by the human profile.

    Args:
        knots: (K, nv) every knot: the preparation's, the stroke's from ``first`` to ``last``,
            the retraction's [rad]. ``first = 0`` and ``last = K - 1``: a stroke alone.
        first: index of the stroke's first knot.
        last: index of the stroke's last knot.
        stops: stroke knots (``first < k < last``) where the hands stop and hold; the stroke
            also stops (without a hold) where it turns back.
        velocity_limits: (nv,) the limits to keep (comfort x hardware) [rad/s].
        acceleration_limits: (nv,) [rad/s^2].
        hands: the hands' positions (N, n, 3) [m] at joint angles (N, nv).
        drawing: (K, n) whether each hand draws at each knot (only the stroke's are read), or
            None: every hand draws.
        duration: the stroke's duration, holds included [s], or None (the shortest).
        rate: output rate [Hz].
        interpolation: the stroke's interpolation (``cubic`` or ``pchip``).

    Returns:
        The trajectory (``knot_times`` of every knot; ``minimal_duration`` the shortest stroke
        within the limits, ``requested_duration`` the stroke's) and the stroke's
        ``(start, end)`` [s].

    Raises:
        DurationError: ``duration`` is shorter than the profile can do within the limits.

    """
    X = np.asarray(knots, float)
    v, a = np.asarray(velocity_limits, float), np.asarray(acceleration_limits, float)
    n_hands = hands(X[:1]).shape[1]
    draw = np.ones((len(X), n_hands), bool) if drawing is None else np.asarray(drawing, bool)
    held = sorted({int(k) for k in stops if first < k < last})
    k = _Knots(X, hands, draw, extent(hands, X[first : last + 1]), v, a)
    cuts, (strokes, lengths, pace) = k.strokes(first, last, held, interpolation)
    phases = [k.phase(X[: first + 1]), k.phase(X[last:])]
    holds = HOLD * len(held)
    shortest = pace * float(lengths.sum()) + holds
    pace = _stroke_pace(pace, lengths, holds, shortest, duration)
    pieces = [piece(*phases[0], X[0], lambda p: p.shortest(v, a) * (1.0 + MARGIN))]
    for i, (p, params) in enumerate(strokes):
        pieces.append(piece(p, params, X[cuts[i]], lambda p: pace * p.length))
        if cuts[i + 1] in held:
            pieces.append(Piece(HOLD, still=X[cuts[i + 1]]))
    pieces.append(piece(*phases[1], X[last], lambda p: p.shortest(v, a) * (1.0 + MARGIN)))
    offsets = np.cumsum([0.0] + [p.duration for p in pieces[:-1]])
    out = _timed_path(Timeline(pieces, offsets, X.shape[1]), rate, shortest, duration)
    return out, (float(offsets[1]), float(offsets[-1]))


def _stroke_pace(
    pace: float, lengths: np.ndarray, holds: float, shortest: float, duration: float | None
) -> float:
    """The stroke's pace [s per clock unit]: the slowest piece's, or the requested duration's.

    Raises:
        DurationError: ``duration`` is shorter than ``shortest`` [s].

    """
    if duration is None:
        return pace * (1.0 + MARGIN)
    if duration < shortest * (1.0 - DURATION_TOLERANCE):
        raise DurationError(
            "<spec>",
            "timing.duration",
            f"the human timing profile needs at least {shortest:.3f} s for this stroke "
            f"within its comfort limits (timing.comfort), {duration:.3f} s was requested",
            shortest,
        )
    return (duration - holds) / float(lengths.sum()) if lengths.sum() > 0.0 else 0.0


def _timed_path(traj: Timeline, rate: float, shortest: float, duration: float | None) -> TimedPath:
    """The timeline sampled at ``rate`` [Hz], with the times of every piece's knots."""
    pieces, offsets = traj.pieces, traj.offsets
    times = sample_times(traj.duration, rate)
    with_knots = [(p, o) for p, o in zip(pieces, offsets, strict=True) if p.params is not None]
    # each piece's first knot is the one before's last
    knots = np.concatenate(
        [knot_times(*with_knots[0])] + [knot_times(p, o)[1:] for p, o in with_knots[1:]]
    )
    return TimedPath(
        times=frozen(times),
        positions=frozen(traj(times, 0)),
        velocities=frozen(traj(times, 1)),
        accelerations=frozen(traj(times, 2)),
        knot_times=frozen(knots),
        duration=traj.duration,
        minimal_duration=float(shortest),
        requested_duration=None if duration is None else float(duration),
        duration_feasible=True,
        limit_scale=1.0,
        trajectory=traj,
    )
