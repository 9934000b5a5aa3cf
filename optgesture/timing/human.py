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
  :data:`SMOOTHING` of a knot interval. The hands that draw set the pace (a hand holding still
  while the other draws does not); mirrored hands draw alike. Where the arm's joints would
  race to keep that pace (:data:`JOINT_PACE`), they set it. The gain ``k`` rises from rest
  and falls back to it over :data:`RAMP` of each piece (:func:`optgesture.timing.minjerk.
  plateau`), and varies slowly along the piece, as high as the limits allow locally
  (:mod:`optgesture.timing.gain`: the PR2's ball 6.41 -> 4.73 s at comfort 0.5 of the
  former 3 / 4 rad/s^2, TOPP-RA's 3.65 s; 3.80 s at today's, TOPP-RA's 3.04 s), unless
  that would roughen the hands' speed; each piece at its own limits
  (:data:`GAIN` False: one tempo, ``k`` set by the tightest spot). The hands hold still for
  :data:`HOLD` at each corner stop. A stroke that turns back in joint space (a hammer's
  swing, :func:`optgesture.timing.phases.reversals`) also stops at its turns, without a hold,
  where that takes at most :data:`TURN_GAIN` of the time in one piece (a use gesture's
  strikes, timed in one piece, took 78 s to round their turns; stopping there, 6.4 s).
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

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d

from optgesture.errors import DurationError
from optgesture.stopwatch import timed
from optgesture.timing.clock import ClockedPath, clocked, dense_parameters
from optgesture.timing.gain import hands_smoothness, soft_maximum, varying_gain
from optgesture.timing.minjerk import inverse
from optgesture.timing.path import joint_spline, knot_parameters
from optgesture.timing.phases import reversals
from optgesture.timing.timed import TimedPath, frozen, sample_times

#: Hold at a corner stop [s]: long enough to read as a stop (20 samples at 200 Hz), short
#: against a piece of a traced outline (0.4 to 1 s).
HOLD = 0.1
#: Share of a stroke piece over which the speed rises from rest (and falls back) [-].
RAMP = 0.3
#: Exponent of the curvature in the hands' pace: v = k kappa^(-1/3) [-].
POWER_LAW = 1.0 / 3.0
#: The curvature is clipped to this range, times 1 / the stroke's size [-].
CURVATURE_RANGE = (1.0, 20.0)
#: Where the joints move faster than this share of their mean pace over the piece (against
#: the hands' power-law pace), the joints' pace sets the time (a smooth maximum, exponent
#: SOFT_MAX): along the PR2's traced box, whose forearms roll unevenly (0.35 rad on the first
#: of five equal steps of an edge, 0.03 on the third), the stroke 8.7 -> 8.1 s at comfort 0.5;
#: the ball's 6.3 -> 6.4 s, the ellipse's exponent -0.325 -> -0.304.
JOINT_PACE = 0.7
SOFT_MAX = 8.0
#: The varying gain's piece may take at most this many times the one tempo's [-].
GAIN_WORST = 2.0
#: Gaussian smoothing of the log curvature (a cubic spline's has kinks at the knots), its
#: sigma a share of a knot interval [-].
SMOOTHING = 0.3
#: A stroke that turns back stops at its turns when that takes at most this share of the
#: time in one piece (each piece is a spline of its own, off the path the collision avoidance
#: saw: Talos's points baseline, split at its turns, met fingertip with fingertip) [-].
TURN_GAIN = 0.5
#: Whether the gain varies along the stroke, as high as the limits allow locally
#: (:mod:`optgesture.timing.gain`), or is one tempo for the whole stroke.
GAIN = True
#: Relative margin on the shortest duration, so the output's samples keep the limits [-].
MARGIN = 1e-4
#: Relative tolerance on a requested duration below the shortest [-].
DURATION_TOLERANCE = 1e-6

Hands = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class _Piece:
    """One rest-to-rest motion (``path``) or a stillness at ``still``, for ``duration`` [s]."""

    duration: float
    path: ClockedPath | None = None
    still: np.ndarray | None = None
    params: np.ndarray | None = None  # the knots' path parameters (None: a hold)


class _Timeline:
    """Consecutive pieces as one trajectory ``traj(t, order)``."""

    def __init__(self, pieces: list[_Piece], offsets: np.ndarray, nv: int) -> None:
        self.pieces, self.offsets, self.nv = pieces, offsets, nv
        self.duration = float(offsets[-1] + pieces[-1].duration)

    def __call__(self, t: np.ndarray, order: int = 0) -> np.ndarray:
        t = np.clip(np.atleast_1d(np.asarray(t, float)), 0.0, self.duration)
        which = np.searchsorted(self.offsets, t, side="right") - 1
        which = np.clip(which, 0, len(self.pieces) - 1)
        out = np.zeros((len(t), self.nv))
        for i, p in enumerate(self.pieces):
            mask = which == i
            if not mask.any():
                continue
            if p.path is None or p.duration <= 0.0:
                out[mask] = p.still if order == 0 else 0.0
                continue
            tau = np.clip((t[mask] - self.offsets[i]) / p.duration, 0.0, 1.0)
            out[mask] = p.path.state(tau, p.duration)[order]
        return out


def _rate(
    spline, params: np.ndarray, knots_s: np.ndarray, hands: Hands, drawing: np.ndarray, size: float
) -> np.ndarray | None:
    """The power-law clock's rate at ``params``: mean over the drawing hands of |p'| kappa^(1/3).

    None when the hands do not move (the joints alone do: a wrist turning in place).
    """
    P = hands(spline(params))
    d1 = np.gradient(P, params, axis=0, edge_order=2)
    d2 = np.gradient(d1, params, axis=0, edge_order=2)
    speed = np.linalg.norm(d1, axis=2)
    if float(speed.max()) <= 1e-9:
        return None
    kappa = np.linalg.norm(np.cross(d1, d2), axis=2) / np.maximum(speed, 1e-12) ** 3
    lo, hi = CURVATURE_RANGE
    kappa = np.clip(np.nan_to_num(kappa, nan=hi / size), lo / size, hi / size)
    sigma = SMOOTHING * (len(params) - 1) / (len(knots_s) - 1)
    kappa = np.exp(gaussian_filter1d(np.log(kappa), sigma, axis=0, mode="nearest"))
    j = np.clip(np.searchsorted(knots_s, params, side="right") - 1, 0, len(knots_s) - 2)
    draws = drawing[j] & drawing[j + 1]  # a hand draws between two knots it draws at
    draws[~draws.any(axis=1)] = True
    return (speed * kappa**POWER_LAW * draws).sum(axis=1) / draws.sum(axis=1)


def _path(
    X: np.ndarray,
    interpolation: str,
    hands: Hands,
    drawing: np.ndarray | None,
    size: float,
    ramp: float | None,
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
) -> tuple[ClockedPath | None, np.ndarray]:
    """A piece's clocked path and its knots' parameters; (None, zeros) if it does not move."""
    params = knot_parameters(X, None)
    if params is None:
        return None, np.zeros(len(X))
    distinct = np.concatenate(([True], np.diff(params) > 0.0))
    ss = params[distinct]
    spline = joint_spline(ss, X[distinct], interpolation)
    grid = dense_parameters(ss)
    joints = np.linalg.norm(spline(grid, 1) / velocity_limits, axis=1)  # in their limits
    w = None
    if drawing is not None:  # a stroke piece: the power law, unless the joints would race
        w = _rate(spline, grid, ss, hands, drawing[distinct], size)
        if w is not None:
            mean = float(np.trapezoid(w, grid)) / max(float(np.trapezoid(joints, grid)), 1e-300)
            w = soft_maximum(w, JOINT_PACE * mean * joints, SOFT_MAX)
            if GAIN:
                score = hands_smoothness(hands, drawing[distinct])
                path = varying_gain(
                    spline, grid, w, ramp, ss, velocity_limits, acceleration_limits, score
                )
                tempo = clocked(spline, grid, w, ramp, ss)
                # the varying gain saves time; where it costs far more (a clock all but
                # stopped on a stretch: the hoop's piece of 1e34 s), the one tempo is kept, at
                # its own limits as the varying gain's pieces are
                one = tempo.shortest(velocity_limits, acceleration_limits)
                if np.isfinite(path.length) and path.length <= GAIN_WORST * one:
                    return path, params
                return clocked(spline, grid, w * one / tempo.length, ramp, ss), params
    if w is None:  # a phase, or hands that stay (to 1 nm): the joints' arc length
        w = joints
    return clocked(spline, grid, w, ramp, ss), params


def _extent(hands: Hands, X: np.ndarray) -> float:
    """The largest extent of a hand's positions at the knots ``X`` [m] (1 m if none)."""
    P = hands(X)
    size = float(np.linalg.norm(np.ptp(P, axis=0), axis=1).max())
    return size if size > 1e-6 else 1.0


@timed("retime")
def human_timing(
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
    size = _extent(hands, X[first : last + 1])

    def stroke(cuts: list[int]) -> tuple[list, np.ndarray, float]:
        """The pieces between ``cuts``, their clocks' lengths, and the slowest one's pace."""
        pieces = [
            _path(X[i : j + 1], interpolation, hands, draw[i : j + 1], size, RAMP, v, a)
            for i, j in zip(cuts[:-1], cuts[1:], strict=True)
        ]
        lengths = np.array([0.0 if p is None else p.length for p, _ in pieces])
        pace = max(
            (p.shortest(v, a) / p.length for p, _ in pieces if p is not None and p.length > 0),
            default=0.0,
        )
        return pieces, lengths, pace

    # each piece's duration in proportion to its clock, the slowest piece's pace (one tempo;
    # with the varying gain each clock is its piece's shortest duration)
    cuts = [first, *held, last]
    strokes, lengths, pace = stroke(cuts)
    turns = sorted({first, last, *held, *reversals(X, first, last)})
    if len(turns) > len(cuts):  # stopping at the turns too: only if it saves most of the time
        split = stroke(turns)
        if split[2] * split[1].sum() < TURN_GAIN * pace * lengths.sum():
            cuts, (strokes, lengths, pace) = turns, split
    phases = [_path(X[: first + 1], "cubic", hands, None, size, None, v, a)]
    phases.append(_path(X[last:], "cubic", hands, None, size, None, v, a))
    holds = HOLD * len(held)
    moving = pace * float(lengths.sum())
    shortest = moving + holds
    if duration is not None:
        if duration < shortest * (1.0 - DURATION_TOLERANCE):
            raise DurationError(
                "<spec>",
                "timing.duration",
                f"the human timing profile needs at least {shortest:.3f} s for this stroke "
                f"within its comfort limits (timing.comfort), {duration:.3f} s was requested",
                shortest,
            )
        pace = (duration - holds) / float(lengths.sum()) if lengths.sum() > 0.0 else 0.0
    else:
        pace *= 1.0 + MARGIN
    pieces = [_piece(*phases[0], X[0], lambda p: p.shortest(v, a) * (1.0 + MARGIN))]
    for k, (p, params) in enumerate(strokes):
        pieces.append(_piece(p, params, X[cuts[k]], lambda p: pace * p.length))
        if cuts[k + 1] in held:
            pieces.append(_Piece(HOLD, still=X[cuts[k + 1]]))
    pieces.append(_piece(*phases[1], X[last], lambda p: p.shortest(v, a) * (1.0 + MARGIN)))
    offsets = np.cumsum([0.0] + [p.duration for p in pieces[:-1]])
    traj = _Timeline(pieces, offsets, X.shape[1])
    times = sample_times(traj.duration, rate)
    with_knots = [(p, o) for p, o in zip(pieces, offsets, strict=True) if p.params is not None]
    # each piece's first knot is the one before's last
    knot_times = np.concatenate(
        [_knot_times(*with_knots[0])] + [_knot_times(p, o)[1:] for p, o in with_knots[1:]]
    )
    out = TimedPath(
        times=frozen(times),
        positions=frozen(traj(times, 0)),
        velocities=frozen(traj(times, 1)),
        accelerations=frozen(traj(times, 2)),
        knot_times=frozen(knot_times),
        duration=traj.duration,
        minimal_duration=float(shortest),
        requested_duration=None if duration is None else float(duration),
        duration_feasible=True,
        limit_scale=1.0,
        trajectory=traj,
    )
    stroke_start = float(offsets[1])
    return out, (stroke_start, float(offsets[-1]))


def _piece(
    path: ClockedPath | None, params: np.ndarray, start: np.ndarray, length: Callable
) -> _Piece:
    """A motion along ``path`` lasting ``length(path)`` [s], or a stillness at ``start``."""
    if path is None:
        return _Piece(0.0, still=start, params=params)
    return _Piece(float(length(path)), path=path, params=params)


def _knot_times(piece: _Piece, offset: float) -> np.ndarray:
    """When a piece passes its knots [s]."""
    assert piece.params is not None
    if piece.path is None:
        return offset + piece.duration * piece.params
    tau = inverse(piece.path.knot_shares(piece.params), piece.path.ramp)
    return offset + piece.duration * tau
