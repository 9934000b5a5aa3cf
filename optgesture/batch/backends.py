"""Where a batch's jobs run: in this process, on a local process pool, or on a Dask cluster.

Every backend has one method, :meth:`Backend.run`, which yields ``(job, outcome)`` as jobs
finish, in any order, keeping at most ``2 x workers`` jobs in flight (so thousands of
problems do not all sit in memory, and a broken pool costs few re-runs). Workers keep their
built solvers between jobs (:func:`optgesture.nlp.problem.get_transcription`), so a
worker builds each NLP structure once.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
from collections.abc import Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from optgesture.batch.backend import Backend, Task, crashed
from optgesture.batch.cluster import DaskBackend
from optgesture.batch.sweep import Job
from optgesture.batch.worker import Outcome, describe, run_job
from optgesture.errors import SchedulerError
from optgesture.lifeline import exit_with_parent

log = logging.getLogger(__name__)

# one thread per worker: the workers are the parallelism
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


class InProcess(Backend):
    """Jobs one after the other in this process (``--jobs 1``)."""

    name = "in-process"

    def run(self, jobs: Iterable[Job], fn: Task = run_job) -> Iterator[tuple[Job, Outcome]]:
        """Yield each job with its outcome, in order."""
        for job in jobs:
            try:
                outcome = fn(job)
            except Exception as exc:  # run_job never raises; another task might
                outcome = crashed(job, describe(exc))
            yield job, outcome


class LocalPool(Backend):
    """A pool of worker processes on this machine (started by ``spawn``).

    A worker that dies (a crash in native code) breaks the pool and every job in flight with
    it. Those jobs are then run one at a time on a fresh pool: the one that breaks it alone is
    recorded as an ``error`` ("the worker process died"), and the others finish normally.
    """

    name = "local pool"

    def __init__(self, workers: int) -> None:
        self.workers = max(1, int(workers))
        self._pool: ProcessPoolExecutor | None = None

    def _new_pool(self) -> ProcessPoolExecutor:
        for var in THREAD_VARS:
            os.environ.setdefault(var, "1")
        ctx = multiprocessing.get_context("spawn")
        return ProcessPoolExecutor(
            max_workers=self.workers,
            mp_context=ctx,
            initializer=exit_with_parent,
            initargs=(os.getpid(),),
        )

    def _restart(self) -> None:
        assert self._pool is not None
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new_pool()

    def run(self, jobs: Iterable[Job], fn: Task = run_job) -> Iterator[tuple[Job, Outcome]]:
        """Yield each job with its outcome as it finishes.

        The pool is started at the first call and kept for the next (a batch's warm-started
        problems run after their anchors, on the same workers and their built solvers) until
        :meth:`close`, or until a run is abandoned (interrupted).
        """
        queue = list(jobs)[::-1]
        if not queue:
            return
        if self._pool is None:
            self._pool = self._new_pool()
        done = False
        try:
            yield from self._drain(queue, fn)
            done = True
        finally:
            if not done:  # abandoned (interrupted): the problems in flight are not awaited
                self.abort()

    def _alone(self, job: Job, fn: Task) -> Outcome:
        """Run a suspect by itself: if the pool breaks now, this job broke it."""
        assert self._pool is not None
        try:
            return self._pool.submit(fn, job).result()
        except BrokenProcessPool:
            self._restart()
            log.warning("%s: the worker process died while solving it", job.name)
            return crashed(job, "the worker process died while solving it")
        except Exception as exc:  # the task raised, or its outcome did not pickle
            return crashed(job, describe(exc))

    def _drain(self, queue: list[Job], fn: Task) -> Iterator[tuple[Job, Outcome]]:
        assert self._pool is not None
        flight: dict[Future, Job] = {}
        while queue or flight:
            while queue and len(flight) < 2 * self.workers:
                job = queue.pop()
                flight[self._pool.submit(fn, job)] = job
            done, _ = wait(flight, return_when=FIRST_COMPLETED)
            broken = []
            for fut in done:
                job = flight.pop(fut)
                try:
                    outcome = fut.result()
                except BrokenProcessPool:
                    broken.append(job)
                    continue
                except Exception as exc:  # the task raised, or its outcome did not pickle
                    outcome = crashed(job, describe(exc))
                yield job, outcome
            if broken:
                suspects = broken + list(flight.values())
                flight.clear()
                self._restart()
                log.warning(
                    "a worker process died; %d jobs run again, one at a time", len(suspects)
                )
                for job in suspects:
                    yield job, self._alone(job, fn)

    def close(self) -> None:
        """Shut the pool down (pending jobs are cancelled)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def abort(self) -> None:
        """End the workers now, their running jobs with them (nothing of theirs is written)."""
        if self._pool is None:
            return
        # the executor has no public way to stop a running task before Python 3.14
        processes = list(getattr(self._pool, "_processes", {}).values())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for proc in processes:
            proc.terminate()
        for proc in processes:
            proc.join(timeout=2)
            if proc.is_alive():  # SIGTERM not yet acted on (a loaded machine): SIGKILL
                proc.kill()
                proc.join(timeout=5)
        self._pool = None


def make_backend(
    jobs: int, scheduler: str | None = None, cluster: str | None = None, timeout: float = 10.0
) -> Backend:
    """The backend the command line asks for.

    Args:
        jobs: workers of the local pool or of the LocalCluster.
        scheduler: a Dask scheduler's address (``tcp://host:8786``), or None.
        cluster: ``local`` for a Dask LocalCluster, or None.
        timeout: how long to try to reach a scheduler [s].

    """
    if scheduler and cluster:
        raise SchedulerError("give --scheduler or --cluster, not both")
    if cluster is not None:
        if cluster != "local":
            raise SchedulerError(f"unknown cluster '{cluster}'; valid clusters are: local")
        return DaskBackend(None, jobs, timeout)
    if scheduler is not None:
        return DaskBackend(scheduler, jobs, timeout)
    return InProcess() if jobs <= 1 else LocalPool(jobs)
