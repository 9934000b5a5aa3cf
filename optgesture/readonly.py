"""Read-only NumPy arrays for the objects a process shares through its caches.

A loaded :class:`~optgesture.robot.model.Robot`, a collision model or a table of references is
built once and handed to every later caller (``functools.lru_cache``): an in-place change to
one of its arrays (``robot.velocity_limits[0] = 0``) would change every later solve in the
process. :func:`read_only` makes such a change raise ``ValueError`` instead.
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")


def read_only(value: T) -> T:
    """Make every NumPy array in ``value`` read-only, in place; return ``value``.

    Arrays are found in ``value`` itself, in tuples, lists and dict values, and in the fields
    of dataclasses (frozen or not), at any depth. Other objects (Pinocchio and Coal models,
    trimesh meshes) are left as they are.
    """
    _freeze(value, set())
    return value


def _freeze(value: Any, seen: set[int]) -> None:
    if id(value) in seen:
        return
    seen.add(id(value))
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif isinstance(value, tuple | list):
        for item in value:
            _freeze(item, seen)
    elif isinstance(value, dict):
        for item in value.values():
            _freeze(item, seen)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            _freeze(getattr(value, f.name), seen)
