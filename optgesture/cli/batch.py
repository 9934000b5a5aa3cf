"""``optgesture batch``: many problems, on a local pool or a Dask cluster, resumable."""

from __future__ import annotations

import os
import signal
import threading
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer
from rich.markup import escape
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.table import Table

from optgesture.cli import common
from optgesture.cli.common import EXIT_FAILED, Verbose, app, bad_input, setup_logging
from optgesture.errors import OptGestureError

if TYPE_CHECKING:
    from collections.abc import Callable

    from optgesture.batch.backend import Backend
    from optgesture.batch.runner import Summary
    from optgesture.batch.sweep import Job
    from optgesture.batch.worker import Outcome
    from optgesture.io.lock import FolderLock

Jobs = Annotated[
    int | None,
    typer.Option("--jobs", "-j", help="Worker processes (default: one per core).", min=1),
]


def _default_jobs() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


@app.command()
def batch(  # 12 parameters: typer reads the verb's flags from its signature
    specs: Annotated[
        list[str], typer.Argument(help="Spec or sweep files, folders or glob patterns.")
    ],
    output: Annotated[Path, typer.Option("--output", "-o", help="Output folder.")] = Path("out"),
    jobs: Jobs = None,
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler (tcp://HOST:8786).")
    ] = None,
    cluster: Annotated[
        str | None, typer.Option("--cluster", help="'local': start a Dask LocalCluster.")
    ] = None,
    max_problems: Annotated[
        int, typer.Option("--max-problems", help="Refuse batches larger than this.", min=1)
    ] = 10_000,
    dry_run: Annotated[bool, typer.Option("--dry-run", help="List the problems and exit.")] = False,
    retry_failed: Annotated[
        bool, typer.Option("--retry-failed", help="Run again the problems that did not verify.")
    ] = False,
    timeout: Annotated[
        float, typer.Option("--connect-timeout", help="Seconds to reach the scheduler.")
    ] = 10.0,
    jit: Annotated[
        bool, typer.Option("--jit", help="Compile each NLP structure to C (cached on disk).")
    ] = False,
    warm_start: Annotated[
        str,
        typer.Option(
            "--warm-start",
            help="'anchor': each group's first problem runs first; the others of its group "
            "(same robot, object, targets, knots) start from its solution. 'off': each "
            "starts from its spec's warm_start.",
        ),
    ] = "off",
    verbose: Verbose = 0,
) -> None:
    """Solve many problems; write OUTPUT/<name>/trajectory.json and OUTPUT/index.csv.

    Finished problems are skipped when the batch runs again; a failing problem never stops
    the batch. Exit 0 when every problem verified, 1 when some did not or when nothing more
    can be written (a full disk), 2 on bad input or when another batch writes into OUTPUT.
    """
    # here for start-up time: the batch's modules load what a solve needs
    from optgesture.batch import collect
    from optgesture.batch.jobs import with_jit
    from optgesture.batch.runner import plan_warm_start

    setup_logging(verbose)
    try:
        todo = collect(specs, max_problems)
        if jit:
            todo = with_jit(todo)
        planned, anchors = plan_warm_start(todo, warm_start)
    except OptGestureError as exc:
        raise bad_input(exc) from None
    if dry_run:
        _list_planned(planned, anchors, output, retry_failed)
        common.out.print(f"{len(todo)} problems")
        return
    backend, lock = _backend_locked(output, jobs or _default_jobs(), scheduler, cluster, timeout)
    try:
        summary = _run(todo, output, backend, retry_failed, warm_start)
    finally:
        lock.release()
    _print_summary(summary)
    if summary.failures:
        raise typer.Exit(EXIT_FAILED)


def _list_planned(planned: list[Job], anchors: set[str], output: Path, retry: bool) -> None:
    """``--dry-run``: each problem, whether it is finished, and where its warm start comes from."""
    from optgesture.batch.runner import finished_row  # here for start-up time

    for job in planned:
        done = finished_row(output, job, retry, job.name in anchors) is not None
        mark = " (finished)" if done else ""
        if job.warm_from is not None:
            mark += f" (from {job.warm_from})"
        elif job.name in anchors and len(anchors) < len(planned):
            mark += " (anchor)"
        where = job.source.split(" [")[0]
        common.out.print(
            f"{escape(job.name)}{mark}  [dim]({escape(where)})[/]",
            highlight=False,
            soft_wrap=True,
        )


def _backend_locked(
    output: Path, jobs: int, scheduler: str | None, cluster: str | None, timeout: float
) -> tuple[Backend, FolderLock]:
    """The output folder locked, then the backend started (exit 2 when either fails)."""
    # here for start-up time: the backends load Dask when asked for
    from optgesture.batch import make_backend
    from optgesture.batch.runner import check_writable
    from optgesture.io.lock import FolderLock

    lock = FolderLock(output)  # before a cluster starts: a second batch is refused at once
    try:
        check_writable(output)
        lock.acquire()
        return make_backend(jobs, scheduler, cluster, timeout), lock
    except OptGestureError as exc:
        lock.release()
        raise bad_input(exc) from None


def _progress(backend: Backend) -> tuple[Progress, Callable[..., None], Callable[..., None]]:
    """The progress bar, and the runner's callbacks that move it on."""
    progress = Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("[red]{task.fields[failed]} not verified"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=common.err,
        transient=False,
    )
    task = progress.add_task("batch", total=None, failed=0)
    failed = 0

    def on_start(to_run: int, skipped: int) -> None:
        progress.update(task, total=to_run, description=f"{backend.name}")
        if skipped:
            common.err.print(f"{skipped} problems finished earlier: skipped")

    def on_outcome(job: Job, outcome: Outcome) -> None:
        nonlocal failed
        failed += outcome.row.get("status") != "verified"
        progress.update(task, advance=1, failed=failed)

    return progress, on_start, on_outcome


def _run(todo: list[Job], output: Path, backend: Backend, retry: bool, warm: str) -> Summary:
    """Run the batch with its progress bar; SIGTERM stops it as Ctrl-C does."""
    from optgesture.batch import run_batch  # here for start-up time
    from optgesture.errors import OutputWriteError

    progress, on_start, on_outcome = _progress(backend)
    stopped = {"signal": signal.SIGINT}

    def on_term(signum: int, frame: object) -> None:
        stopped["signal"] = signal.Signals(signum)
        raise KeyboardInterrupt  # as Ctrl-C: a cluster's scheduler ends a job with SIGTERM

    main = threading.current_thread() is threading.main_thread()  # signals go to the main one
    previous = signal.signal(signal.SIGTERM, on_term) if main else None
    try:
        with backend, progress:
            return run_batch(todo, output, backend, retry, on_start, on_outcome, warm_start=warm)
    except KeyboardInterrupt:
        common.err.print(
            f"interrupted ({stopped['signal'].name}): finished problems are kept; run the batch "
            "again to go on"
        )
        raise typer.Exit(128 + stopped["signal"]) from None
    except OutputWriteError as exc:  # a full disk: not bad input, and nothing is lost
        common.err.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_FAILED) from None
    except OptGestureError as exc:
        raise bad_input(exc) from None
    finally:
        if main:
            signal.signal(signal.SIGTERM, previous)


def _print_summary(summary: Summary) -> None:
    counts = summary.counts
    line = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
    common.out.print(
        f"{len(summary.rows)} problems: {line}; ran {len(summary.ran)} in "
        f"{summary.wall_time:.1f} s, skipped {len(summary.skipped)}"
    )
    if summary.failures:
        table = Table(title="not verified", show_header=True)
        table.add_column("problem")
        table.add_column("status")
        table.add_column("why")
        for r in summary.failures:
            table.add_row(escape(r["name"]), r.get("status", ""), escape(r.get("message", "")))
        common.out.print(table)
    common.out.print(f"wrote {escape(str(summary.index))}")
