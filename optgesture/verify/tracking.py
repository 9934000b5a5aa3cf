"""Where the hands are: apart from each other, and at their targets when they should be.

Forward kinematics by Pinocchio (not the optimizer's CasADi model). A goal of a tuple whose
partner's is closer than the separation the trajectory was planned for cannot be reached by
both hands: each such goal's tolerance grows by the shortfall, the two hands' errors together
by the shortfall too (whichever hand gives way), and the goal is reported as ``constrained``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from optgesture.goals.goalset import GoalSet
from optgesture.robot.model import Robot
from optgesture.verify.names import CheckName
from optgesture.verify.report import Check, Metrics


@dataclass(frozen=True)
class Tolerances:
    """What verification allows.

    Attributes:
        position_mm: largest position error at a target [mm].
        orientation_deg: largest approach-axis error [deg], or None to report only.
        min_effector_distance: required distance between the hands [m] (1 mm tolerance).
        requested_duration: the whole trajectory's requested duration [s], or None.
        rate: rate of the dense re-sampling for distances and joint torques [Hz].
        separation_target: the hand separation the trajectory was planned for [m] (None:
            ``min_effector_distance``); goals closer together are constrained.

    """

    position_mm: float
    orientation_deg: float | None
    min_effector_distance: float
    requested_duration: float | None = None
    rate: float = 500.0
    separation_target: float | None = None


def distance_check(
    robot: Robot, dense_t: np.ndarray, dense_q: np.ndarray, tol: Tolerances
) -> tuple[Check | None, float]:
    """``effector_distance`` on the dense samples (None for one hand), and the closest [m]."""
    P = robot.effector_positions(dense_q)
    n = robot.n_effectors
    dmin, t_dmin = np.inf, 0.0
    for a in range(n):
        for b in range(a + 1, n):
            d = np.linalg.norm(P[:, a] - P[:, b], axis=1)
            if d.min() < dmin:
                dmin, t_dmin = float(d.min()), float(dense_t[int(np.argmin(d))])
    if n <= 1:
        return None, dmin
    need = tol.min_effector_distance
    check = Check(
        CheckName.EFFECTOR_DISTANCE,
        dmin >= need - 1e-3,
        dmin,
        need,
        f"closest end-effectors {1e3 * dmin:.1f} mm at t = {t_dmin:.3f} s "
        f"(minimum {1e3 * need:.0f} mm, 1 mm tolerance)",
    )
    return check, dmin


def allowances(goals: GoalSet, separation: float) -> np.ndarray:
    """(M, n) how far short of the separation each goal's partners are [m] (0: free)."""
    n = goals.positions.shape[1]
    out = np.zeros(goals.positions.shape[:2])
    for a in range(n):
        for b in range(a + 1, n):
            gap = np.linalg.norm(goals.positions[:, a] - goals.positions[:, b], axis=1)
            short = np.maximum(0.0, separation - gap)
            out[:, a] = np.maximum(out[:, a], short)
            out[:, b] = np.maximum(out[:, b], short)
    return out


def target_errors(
    robot: Robot,
    goals: GoalSet,
    target_times: np.ndarray,
    angles: np.ndarray,
    tol: Tolerances,
    image_projectors: np.ndarray | None,
) -> tuple[list[dict[str, Any]], np.ndarray]:
    """Per goal: its errors and tolerance (the report's ``targets``), and the allowances.

    Args:
        robot: the robot.
        goals: the goal tuples.
        target_times: (M,) when each tuple should be reached [s].
        angles: (M, nv) the joint angles then [rad].
        tol: the tolerances.
        image_projectors: (M, n, 3, 3) the viewers' across-the-line-of-sight projectors per
            goal, or None: a constrained goal is then judged on its image-plane error.

    """
    sep = tol.min_effector_distance if tol.separation_target is None else tol.separation_target
    allowance = allowances(goals, sep)
    model = robot.model
    data = model.createData()
    targets: list[dict[str, Any]] = []
    for m, (tm, a) in enumerate(zip(target_times, angles, strict=True)):
        pin.framesForwardKinematics(model, data, robot.q_from_angles(a))
        T_wb = data.oMf[robot.base_frame_id]
        for e, f in enumerate(robot.effector_frame_ids):
            T_be = T_wb.actInv(data.oMf[f])
            err = T_be.translation - goals.positions[m, e]
            perr = float(np.linalg.norm(err))
            axis = T_be.rotation @ robot.approach_axes[e]
            c = float(np.clip(axis @ -goals.normals[m, e], -1.0, 1.0))
            target: dict[str, Any] = {
                "tuple": m,
                "end_effector": robot.effector_names[e],
                "sample": int(goals.indices[m, e]),
                "time": float(tm),
                "position_error_mm": 1e3 * perr,
                "orientation_error_deg": float(np.degrees(np.arccos(c))),
                "constrained": bool(allowance[m, e] > 0),
                "tolerance_mm": tol.position_mm + 1e3 * float(allowance[m, e]),
            }
            judged = 1e3 * perr
            if image_projectors is not None:
                img = 1e3 * float(np.sqrt(max(err @ image_projectors[m, e] @ err, 0.0)))
                target["image_error_mm"] = img
                if allowance[m, e] > 0:
                    judged = img
            target["judged_error_mm"] = judged
            targets.append(target)
    return targets, allowance


def tracking_checks(
    targets: list[dict[str, Any]], allowance: np.ndarray, tol: Tolerances
) -> tuple[list[Check], Metrics]:
    """``position_tracking`` and (with a tolerance) ``orientation_tracking``, and figures."""
    n = allowance.shape[1]
    pe = np.array([t["position_error_mm"] for t in targets])
    oe = np.array([t["orientation_error_deg"] for t in targets])
    bad = [t for t in targets if t["judged_error_mm"] > t["tolerance_mm"]]
    # the hands of a constrained tuple share the shortfall: whichever gives way, their errors
    # together stay within it (plus each one's tolerance)
    if n == 2:
        for m in range(allowance.shape[0]):
            pair = targets[2 * m : 2 * m + 2]
            if pair[0]["constrained"]:
                total = pair[0]["judged_error_mm"] + pair[1]["judged_error_mm"]
                budget = 2 * tol.position_mm + 1e3 * float(allowance[m, 0])
                if total > budget:
                    bad += [t for t in pair if t not in bad]
    free = [t["position_error_mm"] for t in targets if not t["constrained"]]
    n_con = len(targets) - len(free)
    free_max = max(free) if free else float("nan")  # none free: no figure (not 0, "perfect")
    worst = max(targets, key=lambda t: t["judged_error_mm"] / t["tolerance_mm"])
    listed = ", ".join(f"{t['end_effector']} #{t['tuple']}" for t in bad[:6])
    checks = [
        Check(
            CheckName.POSITION_TRACKING,
            not bad,
            worst["judged_error_mm"],
            worst["tolerance_mm"],
            (
                f"max error {free_max:.3f} mm at the {len(free)} free targets"
                if free
                else "no free target"
            )
            + f" (tolerance {tol.position_mm:g} mm); {n_con} targets constrained by the hand "
            f"separation; {len(bad)} over tolerance" + (f" ({listed})" if bad else ""),
        )
    ]
    if tol.orientation_deg is not None:
        badang = int((oe > tol.orientation_deg).sum())
        checks.append(
            Check(
                CheckName.ORIENTATION_TRACKING,
                badang == 0,
                float(oe.max()),
                tol.orientation_deg,
                f"max error {oe.max():.1f} deg; {badang} of "
                f"{len(targets)} targets over {tol.orientation_deg:g} deg",
            )
        )
    figures: Metrics = {
        "position_error_max_mm": float(pe.max()),
        "position_error_mean_mm": float(pe.mean()),
        "position_error_max_free_mm": float(free_max),
        "constrained_targets": float(n_con),
        "orientation_error_max_deg": float(oe.max()),
        "orientation_error_mean_deg": float(oe.mean()),
    }
    return checks, figures
