"""Comfort limits: the share of the hardware limits the human timing profile keeps within.

A social robot should not move at its limits: the ``human`` profile times a gesture within
``comfort x`` the joints' velocity and acceleration limits (the robot config's ``comfort``,
overridden by the spec's ``timing.comfort``); the ``optimal`` profile uses the hardware limits
(a comfort of 1). The verification checks the hardware limits either way.
"""

from __future__ import annotations

import numpy as np

from optgesture.robot.config import ComfortConfig
from optgesture.spec.timing import TimingSpec


def comfort_of(timing: TimingSpec, robot: ComfortConfig) -> tuple[float, float]:
    """The velocity and acceleration fractions a gesture is timed within [-].

    Args:
        timing: the spec's timing section (``profile``, ``comfort``).
        robot: the robot config's ``comfort``.

    Returns:
        ``(velocity, acceleration)``: the spec's, else the robot's; 1 for ``optimal``.

    """
    if timing.profile == "optimal":
        return 1.0, 1.0
    c = timing.comfort
    return (
        robot.velocity if c.velocity is None else c.velocity,
        robot.acceleration if c.acceleration is None else c.acceleration,
    )


def comfort_metrics(
    velocities: np.ndarray,
    accelerations: np.ndarray,
    velocity_limits: np.ndarray,
    acceleration_limits: np.ndarray,
    fractions: tuple[float, float],
) -> dict[str, float]:
    """The fractions used and the peaks as a share of the comfort limits [-].

    Args:
        velocities: (T, nv) [rad/s].
        accelerations: (T, nv) [rad/s^2].
        velocity_limits: (nv,) the hardware's [rad/s].
        acceleration_limits: (nv,) [rad/s^2].
        fractions: from :func:`comfort_of`.

    Returns:
        ``comfort_velocity``, ``comfort_acceleration``, ``peak_velocity_comfort`` and
        ``peak_acceleration_comfort`` (1 at the comfort limit).

    """
    cv, ca = fractions
    v = np.abs(np.asarray(velocities, float)) / (cv * np.asarray(velocity_limits, float))
    a = np.abs(np.asarray(accelerations, float)) / (ca * np.asarray(acceleration_limits, float))
    return {
        "comfort_velocity": float(cv),
        "comfort_acceleration": float(ca),
        "peak_velocity_comfort": float(v.max(initial=0.0)),
        "peak_acceleration_comfort": float(a.max(initial=0.0)),
    }
