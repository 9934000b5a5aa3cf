"""Joint samples taken from a trajectory document, checked, for the exporters.

A trajectory document is what :func:`optgesture.io.trajectory.read_trajectory` returns (numpy
arrays) or what :func:`optgesture.io.trajectory.to_dict` builds (nested lists): both are
accepted. :func:`from_document` checks the parts an exporter needs and raises a one-line
:class:`~optgesture.errors.TrajectoryFormatError` when they are missing or inconsistent.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from optgesture.errors import TrajectoryFormatError, UnknownNameError
from optgesture.io.trajectory import ARRAYS, FORMAT, REQUIRED, VERSION

logger = logging.getLogger(__name__)

SOURCE = "trajectory document"


@dataclass(frozen=True)
class Samples:
    """Joint trajectory samples.

    Attributes:
        joint_names: the nv joint names, in column order.
        continuous: per joint, True for a continuous (unbounded revolute) joint.
        times: (T,) strictly increasing sample times [s].
        positions: (T, nv) joint positions [rad]; continuous joints unwrapped (may exceed pi).
        velocities: (T, nv) joint velocities [rad/s].
        accelerations: (T, nv) joint accelerations [rad/s^2].
        base_frame: the robot's base frame (``""`` when unknown).

    """

    joint_names: list[str]
    continuous: list[bool]
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    base_frame: str = ""


def _fail(reason: str) -> TrajectoryFormatError:
    return TrajectoryFormatError(f"{SOURCE}: {reason}")


def from_document(doc: Mapping[str, Any], joints: Sequence[str] | None = None) -> Samples:
    """Check a trajectory document and take its joint samples.

    Args:
        doc: a trajectory document (format ``optgesture.trajectory``, the current version).
        joints: keep only these joints, in this order; None keeps every joint.

    Returns:
        The samples (copies: the document is not modified).

    Raises:
        TrajectoryFormatError: not a trajectory document of the supported format and version,
            missing keys, arrays of inconsistent shapes, non-finite values, or times not
            strictly increasing from t >= 0.
        UnknownNameError: a name in ``joints`` is not a joint of the trajectory.

    """
    names = _joint_names(doc)
    nv = len(names)
    continuous = doc.get("continuous", [False] * nv)
    if not isinstance(continuous, Sequence) or len(continuous) != nv:
        raise _fail(f"continuous must be a list of {nv} booleans")
    robot = doc["robot"]
    frame = robot.get("base_frame", "") if isinstance(robot, Mapping) else None
    if not isinstance(frame, str):
        raise _fail("robot must be an object whose base_frame is a string")
    arrays = _arrays(doc, nv)
    t = arrays["times"]
    samples = Samples(
        names, [bool(c) for c in continuous], t, *(arrays[k] for k in ARRAYS), base_frame=frame
    )
    return samples if joints is None else select(samples, joints)


def _joint_names(doc: Mapping[str, Any]) -> list[str]:
    """The document's joint names, once its format, version and keys are checked."""
    if not isinstance(doc, Mapping):
        raise _fail(f"expected a mapping, got {type(doc).__name__}")
    if doc.get("format") != FORMAT:
        raise _fail(f"not an {FORMAT} document (format: {doc.get('format')!r})")
    if doc.get("version") != VERSION:
        raise _fail(
            f"format version {doc.get('version')!r} is not supported (need {VERSION}; "
            "read_trajectory reads and migrates older files)"
        )
    missing = [k for k in REQUIRED if k not in doc]
    if missing:
        raise _fail(f"missing keys {missing}")
    names = doc["joint_names"]
    if (
        not isinstance(names, Sequence)
        or isinstance(names, str)
        or not names
        or not all(isinstance(n, str) and n for n in names)
    ):
        raise _fail("joint_names must be a non-empty list of joint names")
    names = list(names)
    if len(set(names)) != len(names):
        raise _fail("joint_names has duplicates")
    return names


def _arrays(doc: Mapping[str, Any], nv: int) -> dict[str, np.ndarray]:
    """Copies of ``times`` (T,) and the sampled (T, nv) arrays, checked finite and in shape."""
    arrays: dict[str, np.ndarray] = {}
    for k in ("times", *ARRAYS):
        try:
            arrays[k] = np.array(doc[k], dtype=float)  # a copy
        except (TypeError, ValueError):
            raise _fail(f"{k} must be a (nested) list of numbers") from None
        if not np.all(np.isfinite(arrays[k])):
            raise _fail(f"{k} has non-finite values")
    t = arrays["times"]
    if t.ndim != 1 or len(t) == 0:
        raise _fail("times must be a non-empty list of numbers")
    if t[0] < 0 or np.any(np.diff(t) <= 0):
        raise _fail("times must increase strictly from t >= 0")
    for k in ARRAYS:
        if arrays[k].shape != (len(t), nv):
            raise _fail(f"{k} has shape {list(arrays[k].shape)}, expected [{len(t)}, {nv}]")
    return arrays


def select(samples: Samples, joints: Sequence[str]) -> Samples:
    """The samples of some joints only, in the given order.

    Raises:
        UnknownNameError: a joint is not in ``samples``.
        ValueError: ``joints`` is empty or has duplicates.

    """
    joints = list(joints)
    if not joints or len(set(joints)) != len(joints):
        raise ValueError(f"joints must be a non-empty list of distinct names, got {joints}")
    for j in joints:
        if j not in samples.joint_names:
            raise UnknownNameError("joint", j, "the trajectory", samples.joint_names)
    idx = [samples.joint_names.index(j) for j in joints]
    return replace(
        samples,
        joint_names=joints,
        continuous=[samples.continuous[i] for i in idx],
        positions=samples.positions[:, idx],
        velocities=samples.velocities[:, idx],
        accelerations=samples.accelerations[:, idx],
    )


def resample_times(t0: float, t1: float, rate: float) -> np.ndarray:
    """A uniform grid t0, t0 + 1/rate, ... whose last sample is exactly t1.

    A grid point closer than 1e-6 / rate to t1 is replaced by t1 (no near-duplicate times);
    otherwise t1 is appended, so the last interval is at most 1 / rate long.

    Args:
        t0: start time [s].
        t1: end time [s], >= t0.
        rate: sampling rate [Hz], > 0.

    Returns:
        The times [s], strictly increasing.

    """
    step = 1.0 / rate
    n = math.floor((t1 - t0) * rate + 1e-9)
    times = t0 + np.arange(n + 1) * step
    if t1 - times[-1] <= 1e-6 * step:
        times[-1] = t1
    else:
        times = np.append(times, t1)
    if len(times) > 1 and times[-1] <= times[-2]:  # t1 == t0 replaced the only sample
        times = times[:-1]
    return times


def resample(samples: Samples, rate: float) -> Samples:
    """Resample at a uniform rate by cubic Hermite interpolation.

    Positions and velocities come from the cubic Hermite spline through the positions with the
    stored velocities as slopes (its value and derivative); accelerations from the Hermite
    spline through the velocities with the stored accelerations as slopes (its derivative).
    Both are exact at the stored samples; where a new time coincides with a stored one (always
    the first and the last) the stored values are copied unchanged.

    Args:
        samples: the samples to resample.
        rate: the new sampling rate [Hz], finite and > 0.

    Returns:
        Samples at ``resample_times(t[0], t[-1], rate)``.

    Raises:
        ValueError: ``rate`` is not a finite positive number.

    """
    try:
        ok = math.isfinite(float(rate)) and float(rate) > 0
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"rate must be a finite positive number [Hz], got {rate!r}")
    t = samples.times
    new_t = resample_times(float(t[0]), float(t[-1]), float(rate))
    if len(t) == 1:
        return samples
    q_spline = CubicHermiteSpline(t, samples.positions, samples.velocities, axis=0)
    v_spline = CubicHermiteSpline(t, samples.velocities, samples.accelerations, axis=0)
    q, v, a = q_spline(new_t), q_spline(new_t, 1), v_spline(new_t, 1)
    idx = np.clip(np.searchsorted(t, new_t), 0, len(t) - 1)
    same = t[idx] == new_t
    q[same], v[same], a[same] = (
        samples.positions[idx[same]],
        samples.velocities[idx[same]],
        samples.accelerations[idx[same]],
    )
    logger.debug("resampled %d samples to %d at %g Hz", len(t), len(new_t), rate)
    return replace(samples, times=new_t, positions=q, velocities=v, accelerations=a)
