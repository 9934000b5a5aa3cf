"""A batch's jobs on a Dask distributed cluster: a scheduler's address, or a LocalCluster.

Dask is an optional extra (``optgesture[batch]``), imported when a cluster is asked for.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Iterator
from typing import Any

from optgesture.batch.backend import Backend, Task, crashed
from optgesture.batch.sweep import Job
from optgesture.batch.worker import Outcome, describe, run_job
from optgesture.errors import MissingExtraError, SchedulerError, first_line

log = logging.getLogger(__name__)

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
        flight: dict[Any, tuple[Job, Any]] = {}  # by the futures' keys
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
                    outcome = crashed(job, f"the Dask task failed: {describe(exc)}")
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
