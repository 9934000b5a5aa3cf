"""Smoothness: a joint trajectory's dimensionless squared jerk, a speed profile's SPARC and peaks.

:func:`dimensionless_jerk` and :func:`trajectory_jerk` measure the joints;
:func:`sparc` and :func:`speed_peaks` a hand's speed (:mod:`optgesture.timing.motion` says
how the hands are sampled and combined).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from scipy.signal import find_peaks

if TYPE_CHECKING:
    from optgesture.timing.timed import TimedPath

#: [Hz] cutoff of the speed spectrum taken by :func:`sparc`.
SPARC_CUTOFF = 10.0
#: Amplitude (of the normalized spectrum) below which its high end is cut [-].
SPARC_THRESHOLD = 0.05
#: Zero-padding: the FFT length is 2^(ceil(log2 T) + SPARC_PADDING).
SPARC_PADDING = 4
#: Prominence of a speed peak, as a fraction of the peak speed [-].
PEAK_PROMINENCE = 0.1
#: [Hz] rate at which :func:`trajectory_jerk` samples a trajectory, whatever its output rate.
JERK_RATE = 100.0


def dimensionless_jerk(times: np.ndarray, positions: np.ndarray) -> float:
    """Dimensionless squared jerk of a sampled joint trajectory [-].

    ``D^3 / v_peak^2 * integral ||q'''(t)||^2 dt``, with D the duration and v_peak the peak
    joint-space speed ``max ||q'(t)||`` (Hogan and Sternad, 2009): it does not change when the
    trajectory is scaled in amplitude or in time, so gestures of any size and speed compare.
    Smaller is smoother; a minimum-jerk point-to-point motion scores 720 / 1.875^2 = 204.8
    (the log of this measure is a common smoothness score, LDLJ).

    Args:
        times: (T,) uniform sample times [s].
        positions: (T, nv) joint positions [rad].

    Returns:
        The dimensionless jerk, or 0.0 for a trajectory that does not move.

    """
    t = np.asarray(times, float)
    q = np.asarray(positions, float)
    if len(t) < 4:
        return 0.0
    dt = float(t[1] - t[0])
    qd = np.gradient(q, dt, axis=0)
    jerk = np.gradient(np.gradient(qd, dt, axis=0), dt, axis=0)
    v_peak = float(np.max(np.linalg.norm(qd, axis=1)))
    if v_peak <= 1e-12:
        return 0.0
    duration = float(t[-1] - t[0])
    integral = float(np.sum(np.sum(jerk**2, axis=1)) * dt)
    return duration**3 / v_peak**2 * integral


def trajectory_jerk(timed: TimedPath, rate: float = JERK_RATE) -> float:
    """:func:`dimensionless_jerk` of a retimed trajectory, sampled at ``rate`` [Hz].

    TOPP-RA's trajectories hold the path acceleration constant between grid points, so the
    joint accelerations jump there and the jerk is a train of impulses: on samples ``h``
    apart, each jump adds about ``jump^2 / h`` to the integral. The measure therefore grows
    with the sampling rate (on the reference: 0.95e6, 1.6e6 and 2.9e6 at 100, 200 and 400 Hz).
    Sampling the continuous trajectory at one fixed rate makes the figure the same whatever
    ``timing.rate`` the output has, so problems compare.
    """
    n = max(4, math.ceil(timed.duration * rate - 1e-9) + 1)
    times = np.linspace(0.0, timed.duration, n)
    return dimensionless_jerk(times, timed.evaluate(times))


def sparc(
    speed: np.ndarray,
    rate: float,
    cutoff: float = SPARC_CUTOFF,
    threshold: float = SPARC_THRESHOLD,
    padding: int = SPARC_PADDING,
) -> float:
    """Spectral arc length of a speed profile [-] (closer to 0 is smoother).

    The arc length of the normalized magnitude spectrum ``|V(f)| / |V(0)|`` up to the last
    frequency below ``cutoff`` where it is still ``>= threshold``, the frequency axis scaled
    to [0, 1]; negative.

    Args:
        speed: (T,) speed samples, uniform in time [m/s] (any unit).
        rate: their sample rate [Hz].
        cutoff: highest frequency taken [Hz].
        threshold: amplitude that ends the spectrum taken [-].
        padding: zero-padding, in powers of two above the next one.

    Returns:
        The SPARC, or NaN for a profile that does not move.

    """
    v = np.asarray(speed, float)
    if len(v) < 2 or not np.any(v > 0):
        return math.nan
    nfft = 2 ** (math.ceil(math.log2(len(v))) + padding)
    freq = np.fft.rfftfreq(nfft, 1.0 / rate)
    mag = np.abs(np.fft.rfft(v, nfft))
    mag /= mag.max()
    keep = freq <= cutoff
    freq, mag = freq[keep], mag[keep]
    above = np.flatnonzero(mag >= threshold)
    freq, mag = freq[above[0] : above[-1] + 1], mag[above[0] : above[-1] + 1]
    if len(freq) < 2:
        return 0.0
    df = np.diff(freq) / (freq[-1] - freq[0])
    return -float(np.sum(np.hypot(df, np.diff(mag))))


def speed_peaks(speed: np.ndarray, prominence: float = PEAK_PROMINENCE) -> int:
    """Local maxima of a speed profile that stand out by ``prominence`` of its peak.

    Args:
        speed: (T,) speed samples [m/s].
        prominence: least prominence, as a fraction of the peak speed [-].

    Returns:
        The number of peaks (0 for a profile that does not move). A profile is taken as
        starting and ending at rest, so a maximum at either end counts.

    """
    v = np.asarray(speed, float)
    top = float(v.max()) if len(v) else 0.0
    if top <= 0:
        return 0
    found, _ = find_peaks(np.concatenate([[0.0], v, [0.0]]), prominence=prominence * top)
    return len(found)
