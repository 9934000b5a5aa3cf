"""Public names a package imports on first use (PEP 562), so that importing it stays light.

A package lists where each of its names is defined and gets its ``__getattr__`` and
``__dir__`` from :func:`lazy_names`::

    _EXPORTS = {"solve": "optgesture.pipeline.solve", ...}
    __getattr__, __dir__ = lazy_names(__name__, _EXPORTS, __all__)

The first access imports the defining module and keeps the name in the package's namespace.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any


def lazy_names(
    package: str, exports: Mapping[str, str], names: Sequence[str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's ``__getattr__`` and ``__dir__`` for names defined in other modules.

    Args:
        package: the package's ``__name__``.
        exports: each public name and the module that defines it.
        names: the package's ``__all__``.

    """

    def __getattr__(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return list(names)

    return __getattr__, __dir__
