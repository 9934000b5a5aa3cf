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
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from optgesture.batch.sweep import Job
from optgesture.batch.worker import Outcome, describe, run_job
from optgesture.errors import MissingExtraError, SchedulerError, first_line
from optgesture.lifeline import exit_with_parent

log = logging.getLogger(__name__)

Task = Callable[[Job], Outcome]  # picklable: a module-level function

# one thread per worker: the workers are the parallelism
THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
DASK_INSTALL = 'pip install "optgesture[batch]"  (or: pip install "dask[distributed]")'
#: Dask settings of the LocalCluster's workers. Dask starts workers with
#: MALLOC_TRIM_THRESHOLD_=65536, which also fixes glibc's mmap threshold: every array over
#: 128 KiB is then mapped and unmapped anew, and a reference-class problem took 0.86 s in a
#: worker against 0.69 s in the local pool (0.75 s without it). The statistical profiler
#: (for the dashboard, which is off) samples the task's stack every 10 ms.
LOCAL_WORKER_CONFIG: dict[str, Any] = {
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,  # None: unset
    "distributed.worker.profile.enabled": False,
}


def _crashed(job: Job, why: str) -> Outcome:
    row = {"name": job.name, "digest": job.digest, "source": job.source}
    return Outcome({**row, "status": "error", "message": why})


class Backend(ABC):
    """Runs jobs; ``workers`` is how many run at once."""

    name: str = "backend"
    workers: int = 1

    @abstractmethod
    def run(self, jobs: Iterable[Job], fn: Task = run_job) -> Iterator[tuple[Job, Outcome]]:
        """Yield each job with its outcome (``fn(job)``) as it finishes."""

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release the workers."""

    def abort(self) -> None:
        """Release the workers without waiting for the jobs they run (default: :meth:`close`)."""
        self.close()

    def __enter__(self) -> Backend:
        return self

    def __exit__(self, exc_type: object, *exc: object) -> None:
        if exc_type is None:
            self.close()
        else:  # interrupted, or failed: the problems in flight are not awaited
            self.abort()


class InProcess(Backend):
    """Jobs one after the other in this process (``--jobs 1``)."""

    name = "in-process"

    def run(self, jobs: Iterable[Job], fn: Task = run_job) -> Iterator[tuple[Job, Outcome]]:
        """Yield each job with its outcome, in order."""
        for job in jobs:
            try:
                outcome = fn(job)
            except Exception as exc:  # run_job never raises; another task might
                outcome = _crashed(job, describe(exc))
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
            return _crashed(job, "the worker process died while solving it")
        except Exception as exc:  # the task raised, or its outcome did not pickle
            return _crashed(job, describe(exc))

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
                    outcome = _crashed(job, describe(exc))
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


class DaskBackend(Backend):
    """A Dask distributed cluster: a scheduler's address, or a LocalCluster started here.

    The workers return each outcome to this process, which writes the files: the cluster
    needs no shared disk for the outputs (the spec's own files, meshes and robot configs,
    must be at the same paths on the workers).
    """

    def __init__(
        self, scheduler: str | None = None, workers: int = 1, timeout: float = 10.0
    ) -> None:
        try:
            import dask
            from distributed import Client, LocalCluster
        except ImportError:
            raise MissingExtraError(
                f"Dask is not installed; install it with: {DASK_INSTALL}"
            ) from None
        self._cluster = None
        try:
            if scheduler is None:
                with dask.config.set(LOCAL_WORKER_CONFIG):
                    self._cluster = LocalCluster(
                        n_workers=max(1, int(workers)),
                        threads_per_worker=1,
                        processes=True,
                        dashboard_address=None,
                        scheduler_kwargs={"dashboard": False},
                        silence_logs=logging.ERROR,
                    )
                self._client = Client(self._cluster, timeout=timeout)
                self.name = f"Dask LocalCluster ({workers} workers)"
            else:
                self._client = Client(scheduler, timeout=timeout)
                self.name = f"Dask scheduler {scheduler}"
        except (OSError, TimeoutError) as exc:
            self.close()
            where = scheduler or "a LocalCluster"
            raise SchedulerError(
                f"cannot reach the Dask scheduler at {where}: {first_line(exc)}"
            ) from None
        info = self._client.scheduler_info()
        self.workers = max(1, len(info.get("workers", {})))

    def run(self, jobs: Iterable[Job], fn: Task = run_job) -> Iterator[tuple[Job, Outcome]]:
        """Yield each job with its outcome as it finishes."""
        from distributed import as_completed

        queue = list(jobs)[::-1]
        flight: dict[str, tuple[Job, Any]] = {}
        pending = as_completed()

        def submit() -> None:
            job = queue.pop()
            # pure=False: a fresh key each time (a reused key could return an earlier result)
            fut = self._client.submit(fn, job, pure=False)
            flight[fut.key] = (job, fut)
            pending.add(fut)

        done = False
        try:
            while queue and len(flight) < 2 * self.workers:
                submit()
            for fut in pending:
                job, _ = flight.pop(fut.key)
                try:
                    outcome = fut.result()
                except Exception as exc:  # KilledWorker, a lost connection, the task raised
                    outcome = _crashed(job, f"the Dask task failed: {describe(exc)}")
                fut.release()
                yield job, outcome
                if queue:
                    submit()
            done = True
        finally:
            if not done and flight:  # abandoned (interrupted): the cluster need not go on
                try:
                    self._client.cancel([f for _, f in flight.values()])
                except Exception as exc:  # the connection may be what failed
                    log.debug("cancelling %d Dask tasks failed: %s", len(flight), exc)

    def close(self) -> None:
        """Close the client, and the LocalCluster if this backend started one."""
        client = getattr(self, "_client", None)
        if client is not None:
            client.close()
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None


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
