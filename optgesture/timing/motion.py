"""How the hands move over the stroke: SPARC, speed peaks, the power law, the limits' shares.

Human movements are smooth (one bell of speed per stroke, a high spectral arc length) and
slow down where the path bends (speed ~ curvature^(-1/3), the two-thirds power law); these
figures measure that of the hands, whatever timing made the trajectory (reported, not judged):

- :func:`~optgesture.timing.smoothness.sparc`: the spectral arc length of the hand speed
  (Balasubramanian, Melendez-Calderon, Roby-Brami and Burdet 2015, J NeuroEng Rehabil
  12:112), with the paper's parameters: cutoff 10 Hz, amplitude threshold 0.05, zero-padding
  4 powers of two above the next one. Closer to 0 is smoother; a minimum-jerk bell scores
  -1.41, and every added sub-movement lowers it.
- :func:`~optgesture.timing.smoothness.speed_peaks`: local maxima of the hand speed, each
  standing out by :data:`~optgesture.timing.smoothness.PEAK_PROMINENCE` of the peak speed
  (``scipy.signal.find_peaks``).
- :func:`power_law`: the slope of log speed against log curvature of the hand's path (humans:
  -1/3) and its Pearson r, over the samples where the hand moves at :data:`REST_SPEED` of its
  peak speed or more. A path whose curvature hardly varies (a circle) leaves the slope
  undetermined: when the 10-90% range of log curvature is below :data:`MIN_LOG_SPREAD` (the
  curvature varies by less than a factor 2) the fit is NaN and :attr:`PowerLaw.note` says so.
- :func:`motion_metrics` adds the stroke's peak joint velocity and acceleration as shares of
  the limits (the trajectory's own samples; ``peak_*_ratio`` of verification are the whole
  trajectory's).

The hands are taken from forward kinematics of the trajectory at :data:`MOTION_RATE`, their
velocity and acceleration by central differences. A hand is measured only where it draws
(:func:`optgesture.legibility.drawn.drawn_mask`: a stroke technique's idle hand, holding still
while the other draws, is not drawing), each drawn run on its own: SPARC is their mean
weighted by duration, the peaks are summed, the power law is fitted to their pooled samples.
A hand that never draws is skipped (its figures NaN). The combined figures are the worst over
the measured hands (lowest SPARC, most peaks, the exponent farthest from -1/3, the smallest
|r|; an ill-posed hand is left out unless all are), so a target met by them is met by each.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.stats import linregress

from optgesture.legibility.drawn import drawn_mask
from optgesture.timing.smoothness import sparc, speed_peaks

if TYPE_CHECKING:
    from optgesture.robot.model import Robot
    from optgesture.timing.timed import TimedPath

#: Samples slower than this fraction of the peak speed are left out of the power law [-].
REST_SPEED = 0.15
#: Least 10-90% range of ln curvature for a power-law fit (ln 2: a factor 2) [-].
MIN_LOG_SPREAD = math.log(2.0)
#: The exponent of human drawing movements (speed ~ curvature^(-1/3)) [-].
HUMAN_EXPONENT = -1.0 / 3.0
#: [Hz] rate at which the hands are sampled over the stroke.
MOTION_RATE = 200.0
#: The figures given per hand (``<key>_<hand>``) and combined.
KEYS = ("stroke_sparc", "stroke_speed_peaks", "power_law_exponent", "power_law_r")


@dataclass(frozen=True)
class PowerLaw:
    """A fit of log speed against log curvature.

    Attributes:
        exponent: the slope [-] (humans: -1/3), or NaN when the fit is ill-posed.
        r: the Pearson correlation of the logs [-] (negative for a hand slowing in bends),
            or NaN.
        samples: how many samples the fit took.
        note: why the fit is NaN, or "".

    """

    exponent: float
    r: float
    samples: int
    note: str = ""


def power_law(
    speed: np.ndarray,
    curvature: np.ndarray,
    rest: float = REST_SPEED,
    min_spread: float = MIN_LOG_SPREAD,
) -> PowerLaw:
    """The power law of a hand: ``log speed = exponent * log curvature + c``.

    Args:
        speed: (T,) hand speed [m/s].
        curvature: (T,) curvature of its path [1/m].
        rest: samples slower than this fraction of the peak speed are left out [-].
        min_spread: least 10-90% range of ln curvature over the samples kept [-].

    Returns:
        The fit, NaN with a note when too few samples move, the curvature is undefined or
        it hardly varies.

    """
    v, k = np.asarray(speed, float), np.asarray(curvature, float)
    top = float(v.max()) if len(v) else 0.0
    keep = (v >= rest * top) & (v > 0) & np.isfinite(k) & (k > 0)
    n = int(keep.sum())
    if top <= 0:
        return PowerLaw(math.nan, math.nan, 0, "the hand does not move")
    if n < 3:
        return PowerLaw(math.nan, math.nan, n, "the path is straight (no curvature)")
    lk, lv = np.log(k[keep]), np.log(v[keep])
    lo, hi = np.percentile(lk, [10.0, 90.0])
    if hi - lo < min_spread:
        return PowerLaw(
            math.nan,
            math.nan,
            n,
            f"curvature varies by {math.exp(hi - lo):.2f}x (10-90%), under "
            f"{math.exp(min_spread):.2f}x: ill-posed (a circle)",
        )
    fit = linregress(lk, lv)
    return PowerLaw(float(fit.slope), float(fit.rvalue), n)


def hand_kinematics(times: np.ndarray, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Speed and path curvature of hands sampled uniformly in time.

    Args:
        times: (T,) uniform sample times [s], T >= 3.
        positions: (T, n, 3) hand positions [m].

    Returns:
        ``speed`` (T, n) [m/s] and ``curvature`` (T, n) ``|v x a| / |v|^3`` [1/m] (inf
        where the hand is at rest), by second-order central differences.

    """
    dt = float(times[1] - times[0])
    vel = np.gradient(positions, dt, axis=0, edge_order=2)
    acc = np.gradient(vel, dt, axis=0, edge_order=2)
    speed = np.linalg.norm(vel, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        curvature = np.linalg.norm(np.cross(vel, acc), axis=-1) / speed**3
    return speed, np.where(speed > 0, curvature, np.inf)


@dataclass(frozen=True)
class HandMotion:
    """One hand's figures over its drawn part of the stroke.

    Attributes:
        sparc: spectral arc length [-] (duration-weighted mean over the drawn runs).
        peaks: speed peaks, summed over the runs.
        law: the power-law fit over the runs' pooled samples.
        duration: the drawn time [s].

    """

    sparc: float
    peaks: int
    law: PowerLaw
    duration: float


def runs(mask: np.ndarray) -> list[slice]:
    """The runs of at least 3 consecutive true samples of a mask, as slices."""
    m = np.concatenate([[False], np.asarray(mask, bool), [False]])
    edges = np.flatnonzero(np.diff(m.astype(int)))
    return [slice(a, b) for a, b in zip(edges[::2], edges[1::2], strict=True) if b - a >= 3]


def measure_hand(
    times: np.ndarray, positions: np.ndarray, mask: np.ndarray | None = None
) -> HandMotion | None:
    """The figures of one hand where the mask says it draws.

    Args:
        times: (T,) uniform sample times [s].
        positions: (T, 3) the hand's positions [m].
        mask: (T,) whether it draws at each sample; None: everywhere.

    Returns:
        The figures, or None when the hand draws nowhere (3 samples at least) or the times
        span no duration.

    """
    t = np.asarray(times, float)
    pieces = runs(np.ones(len(t), bool) if mask is None else mask)
    if not pieces or t[-1] <= t[0]:  # (a stroke of one tuple has no duration)
        return None
    rate = 1.0 / float(t[1] - t[0])
    scores, spans, peaks, speeds, bends = [], [], 0, [], []
    for s in pieces:
        speed, curvature = hand_kinematics(t[s], np.asarray(positions)[s, None])
        scores.append(sparc(speed[:, 0], rate))
        spans.append(float(t[s][-1] - t[s][0]))
        peaks += speed_peaks(speed[:, 0])
        speeds.append(speed[:, 0])
        bends.append(curvature[:, 0])
    ok = [(x, w) for x, w in zip(scores, spans, strict=True) if math.isfinite(x)]
    total = sum(w for _, w in ok)
    mean = sum(x * w for x, w in ok) / total if total > 0 else math.nan
    law = power_law(np.concatenate(speeds), np.concatenate(bends))
    return HandMotion(mean, peaks, law, float(sum(spans)))


def combine(hands: Sequence[HandMotion]) -> dict[str, float | int | str]:
    """The worst over hands: lowest SPARC, most peaks, farthest exponent, smallest |r|."""
    fitted = [h.law for h in hands if math.isfinite(h.law.exponent)]
    sparcs = [h.sparc for h in hands if math.isfinite(h.sparc)]
    return {
        "stroke_sparc": min(sparcs, default=math.nan),
        "stroke_speed_peaks": max((h.peaks for h in hands), default=0),
        "power_law_exponent": max(
            (f.exponent for f in fitted), key=lambda x: abs(x - HUMAN_EXPONENT), default=math.nan
        ),
        "power_law_r": min((f.r for f in fitted), key=abs, default=math.nan),
    }


def motion_metrics(
    robot: Robot,
    timed: TimedPath,
    stroke: tuple[float, float],
    drawing: tuple[np.ndarray, np.ndarray] | None = None,
    rate: float = MOTION_RATE,
) -> dict[str, float | int | str]:
    """The stroke's motion figures, combined (see the module's docstring) and per hand.

    Args:
        robot: the robot.
        timed: the trajectory.
        stroke: ``(start, end)`` of the stroke [s].
        drawing: the targets' times (M,) [s] and whether each hand draws at each (M, n);
            None: every hand draws the whole stroke.
        rate: rate the hands are sampled at [Hz].

    Returns:
        ``stroke_sparc``, ``stroke_speed_peaks``, ``power_law_exponent``, ``power_law_r``
        and each per hand (``_<name>``, NaN for a hand that does not draw), ``power_law_note``
        (why a hand's fit is NaN, or ""), and ``stroke_velocity_ratio`` /
        ``stroke_acceleration_ratio``: the peak joint speed and acceleration over the stroke,
        as shares of the limits [-].

    """
    n = max(3, math.ceil((stroke[1] - stroke[0]) * rate) + 1)
    t = np.linspace(stroke[0], stroke[1], n)
    hands = robot.effector_positions(timed.evaluate(t))  # (n, hands, 3)
    mask = None if drawing is None else drawn_mask(t, *drawing)
    out: dict[str, float | int | str] = {}
    measured, notes = [], []
    for e, name in enumerate(robot.effector_names):
        h = measure_hand(t, hands[:, e], None if mask is None else mask[:, e])
        if h is None:
            notes.append(f"{name}: does not draw" if t[-1] > t[0] else "no stroke to measure")
            out.update({f"{k}_{name}": math.nan for k in KEYS})
            continue
        measured.append(h)
        if h.law.note:
            notes.append(f"{name}: {h.law.note}")
        out.update({f"{k}_{name}": v for k, v in combine([h]).items()})
    out.update(combine(measured))
    out["power_law_note"] = "; ".join(notes)
    inside = (timed.times >= stroke[0] - 1e-9) & (timed.times <= stroke[1] + 1e-9)
    for key, values, limits in (
        ("stroke_velocity_ratio", timed.velocities, robot.velocity_limits),
        ("stroke_acceleration_ratio", timed.accelerations, robot.acceleration_limits),
    ):
        share = np.abs(values[inside]) / limits
        out[key] = float(share.max()) if share.size else 0.0
    return out
