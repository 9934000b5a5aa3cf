"""Legibility metrics of a timed gesture, per viewer and combined (reported, not judged)."""

from __future__ import annotations

import numpy as np

from optgesture.legibility.candidates import Candidates
from optgesture.legibility.drawn import drawn_mask
from optgesture.legibility.fidelity import audience_fidelity, thin_rows
from optgesture.legibility.reading import reading_metrics
from optgesture.legibility.viewers import Audience
from optgesture.legibility.visibility import views_visibility
from optgesture.robot.model import Robot

VISIBILITY_RATE = 50.0  # [Hz] samples of the stroke that are ray-tested


def legibility_metrics(  # 9 parameters: the trajectory and its stroke, the shape, its readers
    robot: Robot,
    audience: Audience,
    times: np.ndarray,
    angles: np.ndarray,
    stroke: tuple[float, float],
    shape: np.ndarray,
    obj=None,  # noqa: ANN001 - a PlacedObject (the pipeline's types import this module)
    candidates: Candidates | None = None,
    drawing: tuple[np.ndarray, np.ndarray] | None = None,
) -> dict[str, float | int | str]:
    """Shape fidelity, hand visibility, and how the stroke reads over the stroke.

    Args:
        robot: the robot.
        audience: the viewers.
        times: (T,) sample times [s].
        angles: (T, nv) joint angles [rad].
        stroke: ``(start, end)`` of the stroke [s].
        shape: (S, 3) dense samples of the shape, base frame [m].
        obj: the placed object; with ``candidates``, the figures of
            :func:`optgesture.legibility.reading.reading_metrics` are added.
        candidates: the shapes the stroke may read as.
        drawing: the targets' times (M,) [s] and whether each hand draws at each (M, n): the
            reading takes only the drawn pieces of the paths (:mod:`optgesture.legibility.drawn`);
            None reads them whole.

    Returns:
        ``fidelity`` (combined; lower is better, see
        :mod:`optgesture.legibility.fidelity`), ``fidelity_viewer_<i>``, and per hand
        ``visible_<name>`` (the fraction of the stroke in sight, combined over viewers) and
        ``visible_<name>_viewer_<i>``.

    """
    t = np.asarray(times, float)
    inside = (t >= stroke[0] - 1e-9) & (t <= stroke[1] + 1e-9)
    A = np.asarray(angles, float)[inside]
    span = max(stroke[1] - stroke[0], 1e-9)
    step = max(1, int(round(len(A) / (span * VISIBILITY_RATE))))
    # the hands once at the union of the fidelity's (thinned) and the ray tests' samples
    fid, vis = thin_rows(len(A)), np.arange(0, len(A), step)
    rows = np.union1d(fid, vis)
    H = robot.effector_positions(A[rows])
    hands, Hv = H[np.searchsorted(rows, fid)], H[np.searchsorted(rows, vis)]
    combined, per = audience_fidelity(audience, hands, shape)
    out: dict[str, float | int | str] = {"fidelity": combined}
    out.update({f"fidelity_viewer_{i}": f for i, f in enumerate(per)})
    eyes = [v.eye for v in audience.viewers]
    seen = views_visibility(robot, A[vis], eyes, Hv).mean(axis=1)  # (V, n)
    for e, name in enumerate(robot.effector_names):
        out[f"visible_{name}"] = audience.reduce(seen[:, e], worst="min")
        for i in range(len(audience.viewers)):
            out[f"visible_{name}_viewer_{i}"] = float(seen[i, e])
    if obj is not None and candidates is not None:
        drawn = None if drawing is None else drawn_mask(t[inside][fid], *drawing)
        out.update(reading_metrics(audience, hands, obj.mesh, obj.T_base_object, candidates, drawn))
    return out
