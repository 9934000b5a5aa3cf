"""Legibility metrics of a timed gesture, per viewer and combined (reported, not judged)."""

from __future__ import annotations

import numpy as np

from optgesture.legibility.fidelity import audience_fidelity, thin
from optgesture.legibility.viewers import Audience
from optgesture.legibility.visibility import hand_visibility
from optgesture.robot.model import Robot

VISIBILITY_RATE = 50.0  # [Hz] samples of the stroke that are ray-tested


def legibility_metrics(
    robot: Robot,
    audience: Audience,
    times: np.ndarray,
    angles: np.ndarray,
    stroke: tuple[float, float],
    shape: np.ndarray,
) -> dict[str, float]:
    """Shape fidelity and hand visibility over the stroke.

    Args:
        robot: the robot.
        audience: the viewers.
        times: (T,) sample times [s].
        angles: (T, nv) joint angles [rad].
        stroke: ``(start, end)`` of the stroke [s].
        shape: (S, 3) dense samples of the shape, base frame [m].

    Returns:
        ``fidelity`` (combined; lower is better, see
        :mod:`optgesture.legibility.fidelity`), ``fidelity_viewer_<i>``, and per hand
        ``visible_<name>`` (the fraction of the stroke in sight, combined over viewers) and
        ``visible_<name>_viewer_<i>``.

    """
    t = np.asarray(times, float)
    inside = (t >= stroke[0] - 1e-9) & (t <= stroke[1] + 1e-9)
    A = np.asarray(angles, float)[inside]
    hands = robot.effector_positions(thin(A))
    combined, per = audience_fidelity(audience, hands, shape)
    out = {"fidelity": combined}
    out.update({f"fidelity_viewer_{i}": f for i, f in enumerate(per)})
    span = max(stroke[1] - stroke[0], 1e-9)
    step = max(1, int(round(len(A) / (span * VISIBILITY_RATE))))
    Av = A[::step]
    Hv = robot.effector_positions(Av)
    seen = np.array([hand_visibility(robot, Av, v.eye, Hv).mean(axis=0) for v in audience.viewers])
    for e, name in enumerate(robot.effector_names):
        out[f"visible_{name}"] = audience.reduce(seen[:, e], worst="min")
        for i in range(len(audience.viewers)):
            out[f"visible_{name}_viewer_{i}"] = float(seen[i, e])
    return out
