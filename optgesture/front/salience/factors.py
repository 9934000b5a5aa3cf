"""The four salience factors, each a score in [0, 1] for one representation of one object.

- :func:`interaction`: several viewers or a public space favour 3D forms (seen from many
  sides); one-to-one favours a flat outline (quick and clear up close); no context: 1.
- :func:`strategy`: ``form`` (trace the shape) or ``use`` (mime using it, for entries that
  define a use gesture). Under ``use``, shapes score :data:`USE_FALLBACK`; under ``form``, use
  gestures score :data:`FORM_FALLBACK`; with no strategy, both 1.
- :func:`speech`: importance in [0, 1] -> a time budget ``1 + 5 importance`` [s] -> a cap on
  complexity ``budget / 6``; a shape within the cap scores 1, above it ``cap / complexity``.
- :func:`kinematic`: the object at its traced size (its real size, within what the robot's arms
  can draw: :func:`traced_size`) in the robot's gesture space: the fraction of its sample
  points within an arm's reach, times ``0.5 + 0.5 s`` with ``s`` the traced size over the
  real size (or its inverse, whichever is <= 1).
"""

from __future__ import annotations

import functools

import numpy as np

from optgesture.front.catalog.entry import Kind
from optgesture.front.salience.context import Setting, Strategy
from optgesture.readonly import read_only
from optgesture.robot.model import Robot
from optgesture.robot.reach import arm_reach

USE_FALLBACK = 0.0
FORM_FALLBACK = 0.0
BUDGET_BASE, BUDGET_SPAN = 1.0, 5.0  # [s]
BUDGET_PER_COMPLEXITY = 6.0  # [s] of stroke per unit of complexity
TRACED = (0.6,)  # the smallest traced size, in units of the robot's gesture-space size


@functools.lru_cache(maxsize=16)
def _reach(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """The arms' shoulders and reach (cached per robot, so read-only)."""
    return read_only(arm_reach(robot))  # cached: shared by every caller


def interaction(representation: Kind, viewers: int | None, setting: Setting | None) -> float:
    """Interaction context: 3D forms for audiences and public spaces, outlines up close.

    Args:
        representation: ``form``, ``outline`` or ``use``.
        viewers: how many people watch, or None.
        setting: ``public``, ``one_to_one`` or None.

    Returns:
        1 when nothing is known; 1 for forms and 0.4 for the others before an audience or in
        public; 1 for outlines (and use gestures) and 0.8 for forms one to one.

    """
    if setting == "public" or (viewers is not None and viewers >= 2):
        return 1.0 if representation == "form" else 0.4
    if setting == "one_to_one" or viewers == 1:
        return 0.8 if representation == "form" else 1.0
    return 1.0


def strategy(is_use: bool, wanted: Strategy | None) -> float:
    """Gesture strategy: how well a representation (a shape or a use gesture) fits it.

    Args:
        is_use: the representation is a use gesture (else a shape).
        wanted: ``form``, ``use`` or None (no strategy: everything fits).

    Returns:
        1 when it fits, else :data:`USE_FALLBACK` or :data:`FORM_FALLBACK`.

    """
    if wanted == "use":
        return 1.0 if is_use else USE_FALLBACK
    if wanted == "form":
        return FORM_FALLBACK if is_use else 1.0
    return 1.0


def budget(importance: float) -> float:
    """The stroke's time budget for a word of given importance [s].

    Args:
        importance: in [0, 1] (clipped).

    Returns:
        ``1 + 5 importance`` [s].

    """
    return BUDGET_BASE + BUDGET_SPAN * float(np.clip(importance, 0.0, 1.0))


def speech(complexity: float, importance: float | None) -> float:
    """Speech context: the importance's time budget caps the shape's complexity.

    Args:
        complexity: the representation's complexity, in [0, 1].
        importance: the word's importance in [0, 1], or None (then 1).

    Returns:
        1 within the cap ``budget / 6``, else ``cap / complexity``.

    """
    if importance is None:
        return 1.0
    cap = budget(importance) / BUDGET_PER_COMPLEXITY
    return 1.0 if complexity <= cap else float(cap / complexity)


def largest_size(robot: Robot) -> float:
    """The largest object the arms can draw around the gesture space's centre [m].

    Twice the smallest margin between an arm's reach and its shoulder's distance to the centre,
    times 0.9; at least the gesture space's size.
    """
    shoulders, reach = _reach(robot)
    centre = np.asarray(robot.config.gesture_space.centre)
    margin = float(np.min(reach - np.linalg.norm(shoulders - centre, axis=1)))
    return max(robot.config.gesture_space.size, 1.8 * margin)


def traced_size(real: float, robot: Robot) -> float:
    """The size a gesture draws an object at [m].

    Its real size, within what the robot can draw: from :data:`TRACED` [0] of the gesture
    space's size to :func:`largest_size`.
    """
    g = robot.config.gesture_space.size
    return float(np.clip(real, TRACED[0] * g, largest_size(robot)))


def kinematic(samples: np.ndarray, real: float, robot: Robot) -> float:
    """Kinematic configuration: reachable fraction of the traced object, times its scale fit.

    Args:
        samples: (N, 3) surface points of the unit-size shape.
        real: the object's real-world size [m].
        robot: the robot.

    Returns:
        The fraction of the points within an arm's reach at the traced size, times
        ``0.5 + 0.5 s`` (``s``: traced over real size, or its inverse, at most 1).

    """
    size = traced_size(real, robot)
    pts = np.asarray(robot.config.gesture_space.centre) + size * samples
    shoulders, reach = _reach(robot)
    d = np.linalg.norm(pts[:, None, :] - shoulders[None], axis=2)  # (N, arms)
    reachable = float(np.mean((d <= reach[None]).any(axis=1)))
    s = min(size / real, real / size)
    return reachable * (0.5 + 0.5 * s)
