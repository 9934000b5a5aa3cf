"""``NAME=VALUE`` command-line assignments of non-negative numbers (weights, priorities)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from optgesture.errors import OptGestureError


def parse_assignments(
    items: Iterable[str] | None, option: str, names: Sequence[str], what: str
) -> dict[str, float]:
    """``["a=2", "b=0.5"]`` -> ``{"a": 2.0, "b": 0.5}``, each name among ``names``.

    Args:
        items: the option's values, as given.
        option: the option, for messages (``--priority``).
        names: the valid names.
        what: what a name is, for messages (``term``).

    Raises:
        OptGestureError: not NAME=VALUE, an unknown name (the valid ones listed), a value that
            is not a number, or one below 0.

    """
    out: dict[str, float] = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep:
            raise OptGestureError(f"{option} '{item}': expected {what.upper()}=VALUE")
        if name not in names:
            raise OptGestureError(
                f"{option} '{item}': unknown {what} '{name}'; {what}s are: {', '.join(names)}"
            )
        try:
            out[name] = float(value)
        except ValueError:
            raise OptGestureError(f"{option} '{item}': '{value}' is not a number") from None
        if not out[name] >= 0:
            raise OptGestureError(f"{option} '{item}': must be >= 0")
    return out
