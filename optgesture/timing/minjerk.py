"""Rest-to-rest envelopes: how far a motion has got at each share of its duration.

An envelope ``nu(tau)`` maps the share of a motion's duration ``tau = t / T`` in ``[0, 1]`` to
the share of its clock run (:mod:`optgesture.timing.clock`), from 0 to 1, at rest at both ends
(``nu' = nu'' = 0``), with continuous acceleration and bounded jerk.

- :func:`minimum_jerk`: ``nu = 10 tau^3 - 15 tau^4 + 6 tau^5``, the point-to-point motion of
  least squared jerk (Flash and Hogan, 1985): a symmetric bell of speed, peak 1.875 times the
  mean at mid-motion. The preparation and the retraction follow it.
- :func:`plateau`: the speed rises from rest as the quintic smoothstep over a share ``ramp`` of
  the duration, holds, and falls as it rose; its rate ``nu'`` is 1 / (1 - ramp) on the
  plateau. A stroke follows it, so that the two-thirds power law holds on the plateau at one
  gain, instead of being bent by a bell over the whole stroke.
"""

from __future__ import annotations

import numpy as np

#: Peak over mean speed of the minimum-jerk motion [-].
MINJERK_PEAK = 1.875


def minimum_jerk(tau: np.ndarray, order: int = 0) -> np.ndarray:
    """The minimum-jerk envelope and its derivatives.

    Args:
        tau: share of the duration, clipped to ``[0, 1]`` [-].
        order: 0 the share of the clock run, 1 its rate, 2 its second derivative (in tau).

    """
    t = np.clip(np.asarray(tau, float), 0.0, 1.0)
    if order == 0:
        return t**3 * (10.0 - 15.0 * t + 6.0 * t**2)
    if order == 1:
        return 30.0 * t**2 * (1.0 - t) ** 2
    if order == 2:
        return 60.0 * t * (1.0 - t) * (1.0 - 2.0 * t)
    raise ValueError(f"order must be 0, 1 or 2, got {order}")


def _rise(x: np.ndarray, order: int) -> np.ndarray:
    """The speed's rise over ``x`` in [0, 1]: order -1 its integral, 0 smoothstep, 1 slope."""
    if order == -1:
        return x**4 * (2.5 - 3.0 * x + x**2)
    if order == 0:
        return x**3 * (10.0 - 15.0 * x + 6.0 * x**2)
    return 30.0 * x**2 * (1.0 - x) ** 2


def plateau(tau: np.ndarray, ramp: float, order: int = 0) -> np.ndarray:
    """The plateau envelope and its derivatives.

    Args:
        tau: share of the duration, clipped to ``[0, 1]`` [-].
        ramp: share of the duration the speed takes to rise (and to fall), in (0, 0.5] [-].
        order: 0 the share of the clock run, 1 its rate, 2 its second derivative (in tau).

    """
    if not 0.0 < ramp <= 0.5:
        raise ValueError(f"ramp must be in (0, 0.5], got {ramp}")
    if order not in (0, 1, 2):
        raise ValueError(f"order must be 0, 1 or 2, got {order}")
    t = np.clip(np.asarray(tau, float), 0.0, 1.0)
    head, tail = t < ramp, t > 1.0 - ramp
    x = np.where(head, t / ramp, np.where(tail, (1.0 - t) / ramp, 1.0))
    area = 1.0 - ramp  # the integral of the gain over [0, 1]
    if order == 0:
        rise = ramp * _rise(x, -1)
        out = np.where(head, rise, np.where(tail, area - rise, t - 0.5 * ramp))
    elif order == 1:
        out = _rise(x, 0)
    else:
        out = np.where(head, 1.0, np.where(tail, -1.0, 0.0)) * _rise(x, 1) / ramp
    return out / area


def envelope(tau: np.ndarray, ramp: float | None, order: int = 0) -> np.ndarray:
    """:func:`minimum_jerk` (``ramp`` None) or :func:`plateau`."""
    return minimum_jerk(tau, order) if ramp is None else plateau(tau, ramp, order)


def inverse(share: np.ndarray, ramp: float | None) -> np.ndarray:
    """The share of the duration at which the envelope has run ``share`` of the clock [-].

    Args:
        share: shares of the clock run, in ``[0, 1]``.
        ramp: as in :func:`envelope`.

    """
    y = np.clip(np.asarray(share, float), 0.0, 1.0)
    grid = np.linspace(0.0, 1.0, 2049)
    tau = np.interp(y, envelope(grid, ramp), grid)
    for _ in range(4):  # Newton, guarded where the rate vanishes (the ends)
        rate = envelope(tau, ramp, 1)
        step = np.where(rate > 1e-9, (envelope(tau, ramp) - y) / np.maximum(rate, 1e-9), 0.0)
        tau = np.clip(tau - step, 0.0, 1.0)
    return tau
