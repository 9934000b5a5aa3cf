"""Where a solve's time goes: wall time per pipeline stage, summed over retries and degradation.

:func:`optgesture.solve` records into a fresh :class:`StageTimes` (``Result.stage_times``);
the stages mark themselves with :func:`stage`. Outside a recording, :func:`stage` costs a
context-variable lookup and records nothing. A stage inside another counts once: its time is
taken out of the outer one's, so the times add up to (at most) the solve's wall time.

Stages (see :data:`STAGES`): ``prepare`` (robot, object, viewers, sampling, goals),
``optimize`` (Ipopt, the NLP's parameters, and building a solver when none is reused),
``avoidance`` (linearized collision distances and lines of sight, with their re-solves'
setup; their Ipopt time is ``optimize``'s), ``retime`` (TOPP-RA), ``verify`` (limits,
tracking, separation on the dense grid), ``collisions`` (the independent Coal check),
``legibility`` (its metrics and the schedule).
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import ParamSpec, TypeVar

P = ParamSpec("P")
R = TypeVar("R")

STAGES = ("prepare", "optimize", "avoidance", "retime", "verify", "collisions", "legibility")


class StageTimes(dict[str, float]):
    """Wall time per stage [s], in :data:`STAGES` order (stages not run are 0)."""

    def __init__(self) -> None:
        super().__init__(dict.fromkeys(STAGES, 0.0))
        self._open: list[tuple[str, float, float]] = []  # (name, start, time of inner stages)


_CURRENT: ContextVar[StageTimes | None] = ContextVar("optgesture_stage_times", default=None)


@contextmanager
def recording() -> Iterator[StageTimes]:
    """Record the stages run inside the block into a new :class:`StageTimes`."""
    times = StageTimes()
    token = _CURRENT.set(times)
    try:
        yield times
    finally:
        _CURRENT.reset(token)


@contextmanager
def stage(name: str) -> Iterator[None]:
    """Count the block's wall time to stage ``name`` (one of :data:`STAGES`).

    Raises:
        KeyError: an unknown stage name (a programming error).

    """
    times = _CURRENT.get()
    if times is None:
        yield
        return
    if name not in times:
        raise KeyError(f"unknown stage '{name}'; stages are: {', '.join(STAGES)}")
    times._open.append((name, time.perf_counter(), 0.0))
    try:
        yield
    finally:
        _, start, inner = times._open.pop()
        spent = time.perf_counter() - start
        times[name] += spent - inner
        if times._open:  # the enclosing stage does not count this block again
            outer, ostart, oinner = times._open[-1]
            times._open[-1] = (outer, ostart, oinner + spent)


def timed(name: str) -> Callable[[Callable[P, R]], Callable[P, R]]:
    """Decorate a function whose calls count to stage ``name`` (see :func:`stage`)."""

    def wrap(fn: Callable[P, R]) -> Callable[P, R]:
        @functools.wraps(fn)
        def inner(*args: P.args, **kwargs: P.kwargs) -> R:
            with stage(name):
                return fn(*args, **kwargs)

        return inner

    return wrap
