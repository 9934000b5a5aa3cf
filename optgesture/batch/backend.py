"""What every backend offers: :class:`Backend`, whose one method runs jobs as they finish.

The backends themselves are in :mod:`optgesture.batch.backends` (in this process, a local
process pool) and :mod:`optgesture.batch.cluster` (Dask).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Iterator

from optgesture.batch.sweep import Job
from optgesture.batch.worker import Outcome, run_job

Task = Callable[[Job], Outcome]  # picklable: a module-level function


def crashed(job: Job, why: str) -> Outcome:
    """The outcome of a job whose worker failed: status ``error``, with why."""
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
