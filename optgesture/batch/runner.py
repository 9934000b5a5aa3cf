"""Running a batch: skip what is finished, run the rest, write every output atomically.

Output folder layout::

    DIR/index.csv               one row per problem, in the batch's order (rebuilt each run)
    DIR/<name>/trajectory.json  (or trajectory.unverified.json) the problem's trajectory
    DIR/<name>/knots.json       its joint angles at the knots (a warm start for others)
    DIR/<name>/row.json         its index row: written last, it marks the problem finished

Every file is written to a temporary file and renamed, and ``row.json`` only after the
trajectory: a batch killed at any moment leaves finished problems complete and nothing
half-written. ``row.json`` records its files' sizes, and a problem counts as finished only when
its trajectory (an anchor's knots too) is there, whole. A problem whose files cannot be written
(a full disk) is ``write_failed`` in the index, none of its files is left, and the batch goes
on; after :data:`WRITE_FAILURES_TO_STOP` such problems in a row, or when the index cannot be
written, it stops with an :class:`~optgesture.errors.OutputWriteError`. One batch at a time
writes into a folder (:class:`~optgesture.io.lock.FolderLock`). Running the same batch again
skips the problems whose ``row.json`` holds the same spec digest (``retry_failed`` also re-runs
those that did not verify); a problem whose spec changed is solved again. With
``warm_start="anchor"`` (:mod:`optgesture.batch.warm`), the groups' anchors run first and the
other problems start from their anchor's knots.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import logging
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from optgesture.atomic import write_atomic
from optgesture.batch.backend import Backend, Task
from optgesture.batch.index import write_index
from optgesture.batch.outputs import (
    ROW_FILE,
    WRITE_FAILED,
    reason,
    remove_partial,
    write_failed,
    write_outcome,
)
from optgesture.batch.sweep import Job
from optgesture.batch.warm import KNOTS_FILE, MODES, anchors, depend, parse_knots, read_knots
from optgesture.batch.worker import Outcome, run_job
from optgesture.errors import OptGestureError, OutputWriteError
from optgesture.io.lock import FolderLock

log = logging.getLogger(__name__)

INDEX_FILE = "index.csv"
#: problems in a row whose files cannot be written before a batch stops (nothing can be)
WRITE_FAILURES_TO_STOP = 3


@dataclass
class Summary:
    """What a batch did.

    Attributes:
        rows: every problem's row, in the batch's order (finished earlier or now).
        ran: names of the problems solved in this run.
        skipped: names of the problems already finished.
        index: the index file.
        wall_time: time this run took [s].

    """

    rows: list[dict[str, Any]]
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    index: Path | None = None
    wall_time: float = 0.0

    @property
    def counts(self) -> Counter:
        """Problems by status."""
        return Counter(r.get("status", "missing") for r in self.rows)

    @property
    def failures(self) -> list[dict[str, Any]]:
        """The rows of the problems that did not verify."""
        return [r for r in self.rows if r.get("status") != "verified"]


def check_writable(folder: Path) -> None:
    """Create the output folder and check that files can be written in it.

    Raises:
        OptGestureError: the folder cannot be created or written (one line, path named).

    """
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = write_atomic(folder / ".optgesture-write-test", "")
        with contextlib.suppress(FileNotFoundError):  # another batch's check removed it
            probe.unlink()
    except OSError as exc:
        raise OptGestureError(
            f"{folder}: output folder is not writable ({exc.strerror or exc})"
        ) from None


def finished_row(
    folder: Path, job: Job, retry_failed: bool = False, anchor: bool = False
) -> dict[str, Any] | None:
    """The row of a job finished in an earlier run, or None if it must run.

    An ``anchor`` (:mod:`optgesture.batch.warm`) that was solved also needs its knots file:
    its group's other problems start from it.
    """
    path = folder / job.name / ROW_FILE
    try:
        row = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(row, dict) or row.get("digest") != job.digest:
        return None  # another spec under this name: stale
    if retry_failed and row.get("status") != "verified":
        return None
    traj = row.get("trajectory")
    if traj and not (folder / job.name / str(traj)).is_file():
        return None
    needed = ([str(traj)] if traj else []) + ([KNOTS_FILE] if anchor else [])
    sizes = row.get("files") or {}  # as written (older rows have none)
    for name in needed:  # each whole
        try:
            if name in sizes and (folder / job.name / name).stat().st_size != sizes[name]:
                return None
        except OSError:
            return None
    if traj and anchor and read_knots(folder / job.name) is None:
        return None
    return row


def plan_warm_start(jobs: list[Job], warm_start: str) -> tuple[list[Job], set[str]]:
    """The jobs as they run (warm-started ones depend on their anchor), and the anchors' names.

    Raises:
        OptGestureError: an unknown ``warm_start`` (the valid ones listed).

    """
    if warm_start not in MODES:
        raise OptGestureError(
            f"unknown warm start '{warm_start}'; valid choices are: {', '.join(MODES)}"
        )
    if warm_start == "off":
        return list(jobs), set()
    anchor_of = anchors(jobs)
    planned = [
        job if anchor_of[job.name] is job else depend(job, anchor_of[job.name]) for job in jobs
    ]
    return planned, {a.name for a in anchor_of.values()}


def run_batch(  # 8 parameters: the batch, its folder and backend, and keyword options
    jobs: list[Job],
    folder: Path,
    backend: Backend,
    retry_failed: bool = False,
    on_start: Callable[[int, int], None] | None = None,
    on_outcome: Callable[[Job, Outcome], None] | None = None,
    task: Task = run_job,
    warm_start: str = "off",
) -> Summary:
    """Run a batch into a folder.

    Args:
        jobs: the problems, in the batch's order.
        folder: the output folder (created).
        backend: where the jobs run.
        retry_failed: also run again the problems that finished without verifying.
        on_start: called with (problems to run, problems skipped) before the first runs.
        on_outcome: called as each problem finishes (progress bars).
        task: what a worker does with a job (a module-level function, so that it pickles).
        warm_start: ``off``, or ``anchor``: each group's first problem runs first, the others
            start from its knots (:mod:`optgesture.batch.warm`).

    Returns:
        The summary; the index is written even when the run is interrupted.

    Raises:
        OptGestureError: an unknown ``warm_start``, or the folder is not writable.
        FolderLockedError: another process runs a batch into the folder.
        OutputWriteError: nothing can be written any more (a full disk): the index cannot be
            written, or :data:`WRITE_FAILURES_TO_STOP` problems in a row could not be; the
            message says how many problems are written.

    """
    jobs, is_anchor = plan_warm_start(jobs, warm_start)
    check_writable(folder)
    with FolderLock(folder):
        return _Run(jobs, is_anchor, folder, backend, task, on_outcome).all(retry_failed, on_start)


def _stop(
    folder: Path, what: str, exc: OSError, rows: dict[str, dict[str, Any]], total: int
) -> str:
    written = sum(r.get("status") != WRITE_FAILED for r in rows.values())
    return (
        f"{folder}: {what}{reason(exc)}; {written} of {total} problems written, "
        "run the batch again to resume"
    )


@dataclass
class _Run:
    """One run of a batch in its locked folder: the rows so far, the anchors' knots."""

    jobs: list[Job]
    is_anchor: set[str]
    folder: Path
    backend: Backend
    task: Task
    on_outcome: Callable[[Job, Outcome], None] | None
    rows: dict[str, dict[str, Any]] = field(default_factory=dict)
    knots: dict[str, Any] = field(default_factory=dict)
    summary: Summary = field(default_factory=lambda: Summary([]))
    unwritten: int = 0  # problems in a row whose files could not be written

    def all(self, retry_failed: bool, on_start: Callable[[int, int], None] | None) -> Summary:
        """Run the jobs not finished earlier, the anchors first; write the index at the end."""
        jobs, folder, rows = self.jobs, self.folder, self.rows
        t0 = time.perf_counter()
        if remove_partial(folder):
            log.info("removed the temporary files of an interrupted run")
        todo: list[Job] = []
        for job in jobs:
            row = finished_row(folder, job, retry_failed, job.name in self.is_anchor)
            if row is None:
                todo.append(job)
            else:
                rows[job.name] = row
        summary = self.summary = Summary([], skipped=list(rows))
        if on_start is not None:
            on_start(len(todo), len(rows))
        log.info("%d problems to run, %d finished earlier", len(todo), len(rows))
        stopped: BaseException | None = None
        try:
            self.run([j for j in todo if j.name in self.is_anchor])
            self.run([self.warmed(j) for j in todo if j.name not in self.is_anchor])
        except BaseException as exc:  # an interrupt, or nothing can be written
            stopped = exc
            raise
        finally:
            summary.rows = [rows[j.name] for j in jobs if j.name in rows]
            summary.wall_time = time.perf_counter() - t0
            try:
                summary.index = write_index(folder / INDEX_FILE, summary.rows)
            except OSError as exc:
                if stopped is None:
                    msg = _stop(folder, f"cannot write {INDEX_FILE}: ", exc, rows, len(jobs))
                    raise OutputWriteError(msg) from None  # nothing else in flight
                log.warning("cannot write %s: %s", INDEX_FILE, reason(exc))
        return summary

    def run(self, part: list[Job]) -> None:
        """Run some jobs on the backend and write each one's files as it finishes."""
        if not part:
            return
        for job, outcome in self.backend.run(part, self.task):
            files = outcome.files
            try:
                write_outcome(self.folder, outcome)
                self.unwritten = 0
            except OSError as exc:
                log.warning("%s: cannot write its files: %s", job.name, reason(exc))
                outcome = write_failed(outcome, exc)
                self.rows[job.name] = outcome.row
                self.unwritten += 1
                if self.unwritten >= WRITE_FAILURES_TO_STOP:
                    msg = _stop(self.folder, "", exc, self.rows, len(self.jobs))
                    raise OutputWriteError(msg) from None
            self.rows[job.name] = outcome.row
            self.summary.ran.append(job.name)
            if job.name in self.is_anchor:
                self.knots[job.name] = parse_knots(files.get(KNOTS_FILE, ""))
            if self.on_outcome is not None:
                self.on_outcome(job, outcome)

    def warmed(self, job: Job) -> Job:
        """The job starting from its anchor's knots (read back if it finished earlier)."""
        if job.warm_from is None:
            return job
        if job.warm_from not in self.knots:  # finished in an earlier run
            self.knots[job.warm_from] = read_knots(self.folder / job.warm_from)
        return dataclasses.replace(job, initial=self.knots[job.warm_from])
