"""Exception hierarchy of optgesture.

Every error the library raises on purpose derives from :class:`OptGestureError`, so a caller
can catch one type. Messages are one line and, where the problem is a choice among names, list
the valid choices.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any, Protocol


class SolverStatistics(Protocol):
    """What a failed solve's statistics tell (:class:`optgesture.nlp.stats.SolveStats` does)."""

    @property
    def total_iterations(self) -> int:
        """Every attempt's Ipopt iterations."""

    @property
    def total_solve_time(self) -> float:
        """Every attempt's Ipopt time [s]."""


def _choices(valid: Iterable[str], limit: int = 12) -> str:
    names = sorted(valid)
    shown = ", ".join(names[:limit])
    return shown + (f", ... ({len(names)} in all)" if len(names) > limit else "")


def short_repr(value: Any, limit: int = 80) -> str:
    """``repr(value)`` cut at ``limit`` characters, without ever building the whole of it.

    User values go into messages through this. ``repr`` of a nested structure that shares its
    parts (a YAML alias bomb: nine levels of nine aliases, 400 bytes of YAML) renders every
    shared part again, 9^9 times; here containers are walked item by item and the walk stops
    once ``limit`` characters are out. A structure that contains itself shows ``[...]``.

    Args:
        value: anything.
        limit: the most characters returned (``...`` marks a cut).

    """
    out: list[str] = []
    room = [limit + 1]  # one past the limit: a cut is then always seen

    def put(text: str) -> bool:
        out.append(text[: room[0]])
        room[0] -= len(text)
        return room[0] > 0

    def walk(v: Any, active: set[int]) -> bool:
        if isinstance(v, dict | list | tuple | set | frozenset) and v:
            if id(v) in active:
                return put("[...]" if isinstance(v, list) else "{...}")
            active.add(id(v))
            if isinstance(v, dict):
                opening, closing = "{", "}"
            elif isinstance(v, list):
                opening, closing = "[", "]"
            elif isinstance(v, tuple):
                opening, closing = "(", ",)" if len(v) == 1 else ")"
            else:
                opening, closing = "{", "}"
            if not put(opening):
                return False
            for i, item in enumerate(v.items() if isinstance(v, dict) else v):
                if i and not put(", "):
                    return False
                if isinstance(v, dict):
                    if not (walk(item[0], active) and put(": ") and walk(item[1], active)):
                        return False
                elif not walk(item, active):
                    return False
            active.discard(id(v))
            return put(closing)
        if isinstance(v, str) and len(v) > limit:
            v = v[: limit + 1]  # its repr is cut anyway
        return put(repr(v))

    walk(value, set())
    text = "".join(out)
    return text if len(text) <= limit else text[: max(limit - 3, 0)] + "..."


def first_line(exc: BaseException) -> str:
    """The first line of an exception's message, or its type's name when it has none."""
    text = str(exc)
    return text.splitlines()[0] if text else type(exc).__name__


class OptGestureError(Exception):
    """Root of every error raised by optgesture."""


class SpecError(OptGestureError):
    """A gesture problem (YAML spec) is malformed or inconsistent.

    Attributes:
        source: the file the spec came from, or ``"<spec>"`` for an in-memory spec.
        key: dotted YAML key path the error is about (``"sampling.n"``), or ``""``.
        reason: what is wrong, without the location.

    """

    def __init__(self, source: str, key: str, reason: str) -> None:
        self.source = source
        self.key = key
        self.reason = reason
        where = f"{source}: {key}: " if key else f"{source}: "
        super().__init__(where + reason)


class RobotConfigError(SpecError):
    """A robot config (YAML file) is malformed or does not match its URDF."""


class CatalogError(SpecError):
    """An object catalog file (YAML) is malformed: duplicate names, missing files, bad sizes."""


class LanguageError(OptGestureError):
    """An utterance names nothing the robot can gesture (the message says why)."""


class NoIconicGesture(LanguageError):
    """An utterance with no noun ("Hmm, well, yes."): no iconic gesture goes with it.

    Not a mistake in the input: ``optgesture say`` says so and exits 0.
    """


class UnknownNameError(OptGestureError):
    """A name (robot, frame, joint, primitive...) is not among the valid ones."""

    def __init__(
        self, kind: str, name: str, owner: str, valid: Iterable[str], verb: str = "has"
    ) -> None:
        self.kind = kind
        self.name = name
        self.valid = sorted(valid)
        lead = f"{owner} {verb}".strip()
        super().__init__(f"unknown {kind} '{name}'; {lead}: {_choices(self.valid)}")


class MeshError(OptGestureError):
    """A mesh file is missing, unreadable, empty or degenerate."""


class UnreachableTargetsError(SpecError):
    """Some goal poses lie outside the robot's reach (reported per target).

    Attributes:
        targets: one entry per unreachable target: tuple, end_effector, position, excess [m].

    """

    def __init__(self, source: str, key: str, reason: str, targets: list[dict[str, Any]]) -> None:
        self.targets = targets
        super().__init__(source, key, reason)


class SolveError(OptGestureError):
    """The trajectory optimization did not converge. Keeps the solver statistics.

    Attributes:
        stats: the failed solve's statistics (an :class:`optgesture.nlp.stats.SolveStats`),
            or None (it did not start).

    """

    def __init__(self, message: str, stats: SolverStatistics | None) -> None:
        self.stats = stats
        super().__init__(message)


class RetimingError(OptGestureError):
    """Time-optimal retiming (TOPP-RA) failed on a joint path."""


class VerificationError(OptGestureError):
    """A trajectory failed its own verification; ``report`` holds the failed checks."""

    def __init__(self, message: str, report: Any) -> None:
        self.report = report
        super().__init__(message)


class IntegrityError(VerificationError):
    """A verified trajectory no longer matches: export re-checked it and refused it.

    Attributes:
        report: the names of the failed re-checks (``content_hash``, ``urdf``, ``joints``,
            ``position_limits``, ``velocity_limits``).
        reason: what failed, one line, without the way around it.
        override: the export option that lets it through (``allow_unverified``, or
            ``allow_urdf_mismatch`` when only the URDF differs).

    """

    def __init__(self, message: str, report: list[str], reason: str, override: str) -> None:
        self.reason = reason
        self.override = override
        super().__init__(message, report)


class TrajectoryFormatError(OptGestureError):
    """A trajectory file is not of the documented format or version, or is truncated."""


class SweepError(SpecError):
    """A batch's input is unusable (the file and the key named).

    An empty glob, a sweep that expands to nothing or past the limit, a sweep file with a
    malformed ``sweep`` block.
    """


class SchedulerError(OptGestureError):
    """The Dask scheduler cannot be reached, or the cluster cannot be started."""


class MissingExtraError(OptGestureError):
    """An optional dependency is not installed; the message names the install command."""


class FolderLockedError(OptGestureError):
    """Another process is writing a batch into the output folder; ``holder`` is its pid."""

    def __init__(self, message: str, holder: int | None) -> None:
        self.holder = holder
        super().__init__(message)


class OutputWriteError(OptGestureError):
    """A batch's outputs cannot be written (a full disk); the finished problems are kept."""


class DurationError(SpecError):
    """A requested duration is shorter than the timing profile can do within its limits.

    Attributes:
        shortest: the shortest duration the profile can do [s].

    """

    def __init__(self, source: str, key: str, reason: str, shortest: float) -> None:
        self.shortest = shortest
        super().__init__(source, key, reason)
