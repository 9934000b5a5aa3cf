"""The outcome of verification: named checks, per-target errors and summary metrics."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from optgesture.verify.names import CheckName

#: Summary figures by name: numbers, and a few words (``collision_geometry``).
Metrics = dict[str, float | int | str]


@dataclass(frozen=True)
class Check:
    """One verification check.

    Attributes:
        name: which check (:class:`CheckName`; compares equal to its value,
            ``"velocity_limits"``).
        passed: whether it passed.
        value: the measured worst value.
        limit: the threshold it was compared against.
        detail: a one-line explanation.

    """

    name: CheckName
    passed: bool
    value: float
    limit: float
    detail: str

    def __post_init__(self) -> None:
        # a plain string is taken for the name it spells; one that names no check raises
        object.__setattr__(self, "name", CheckName(self.name))


@dataclass(frozen=True)
class Report:
    """The outcome of verification.

    Attributes:
        checks: every check run.
        targets: per goal: end-effector, sample index, time [s], position error [mm],
            orientation error [deg].
        metrics: summary figures (max/mean errors, min effector distance, duration...).

    """

    checks: tuple[Check, ...]
    targets: tuple[dict[str, Any], ...]
    metrics: Metrics = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        """True when every check passed."""
        return all(c.passed for c in self.checks)

    @property
    def failures(self) -> list[Check]:
        """The checks that failed."""
        return [c for c in self.checks if not c.passed]

    def failed(self) -> frozenset[CheckName]:
        """The names of the checks that failed."""
        return frozenset(c.name for c in self.checks if not c.passed)

    def check(self, name: CheckName) -> Check | None:
        """The check of that name, or None if it was not run."""
        return next((c for c in self.checks if c.name == name), None)

    def summary(self) -> str:
        """One line per failed check, or ``verified``."""
        if self.passed:
            return "verified"
        return "; ".join(f"{c.name}: {c.detail}" for c in self.failures)
