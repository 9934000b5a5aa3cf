"""``collisions``: the sampled trajectory checked with Coal, arms against arms and the body."""

from __future__ import annotations

import numpy as np

from optgesture.collision import check_trajectory
from optgesture.collision.check import subsample
from optgesture.robot.model import Robot
from optgesture.verify.names import CheckName
from optgesture.verify.report import Check, Metrics

#: What the collision check's ``level`` judges, as its detail names it.
GEOMETRY = {"mesh": "meshes", "hull": "hulls"}


def verify_collisions(
    robot: Robot, times: np.ndarray, positions: np.ndarray, level: str, rate: float = 100.0
) -> tuple[Check, Metrics]:
    """Collision check of the sampled trajectory with Coal (arms against arms and the body).

    Penetration is judged on ``level`` ("mesh": the original collision meshes; "hull": their
    convex proxies, conservative). The metrics carry the minimum distance per pair group [m]
    and when it occurs [s]; on meshes, also the proxies' minima and penetration count (the
    mesh check queries the proxies first).

    Returns:
        The ``collisions`` check and its metrics.

    """
    times, positions = subsample(times, positions, rate)
    rep = check_trajectory(robot, times, positions, rate=rate, level=level)
    metrics: Metrics = {
        f"min_distance_{g.replace('-', '_')}_m": m.distance for g, m in rep.minima.items()
    }
    metrics.update({f"min_time_{g.replace('-', '_')}_s": m.time for g, m in rep.minima.items()})
    if level == "mesh":  # the convex proxies, checked on the way (reported, not judged)
        metrics.update(
            {
                f"hull_min_distance_{g.replace('-', '_')}_m": m.distance
                for g, m in rep.hull_minima.items()
            }
        )
        metrics["hull_penetrations"] = float(len(rep.hull_penetrations))
    if rep.passed:
        closest = min(rep.minima.values(), key=lambda m: m.distance, default=None)
        detail = f"no penetration on {GEOMETRY[level]} at >= {rep.rate:.0f} Hz" + (
            f"; closest {1e3 * closest.distance:.1f} mm ({closest.pair[0]}, {closest.pair[1]})"
            f" at t = {closest.time:.2f} s"
            if closest
            else ""
        )
    else:
        worst = min(rep.penetrations, key=lambda i: i.distance)
        detail = (
            f"{len(rep.penetrations)} penetrating pair interval(s) on {GEOMETRY[level]}; deepest "
            f"{worst.pair[0]} / {worst.pair[1]} ({worst.group}) from {worst.start:.2f} to "
            f"{worst.end:.2f} s"
        )
    if not robot.meshes:  # the config's capsules stood in for meshes that are not installed
        detail += " (capsule proxies: the robot's meshes are not installed)"
    metrics["collision_geometry"] = "mesh" if robot.meshes else "proxies"
    value = rep.min_distance if np.isfinite(rep.min_distance) else 0.0
    return Check(CheckName.COLLISIONS, rep.passed, float(value), 0.0, detail), metrics
