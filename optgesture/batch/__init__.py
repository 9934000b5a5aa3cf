"""Batches of gesture problems: sweeps, resumable runs on a local pool or a Dask cluster.

- :mod:`~optgesture.batch.sweep`: a sweep file -> a grid of jobs (stable, readable names).
- :mod:`~optgesture.batch.jobs`: the command line's SPECS (files, folders, globs) -> jobs.
- :mod:`~optgesture.batch.worker`: one job -> its index row and its files' text.
- :mod:`~optgesture.batch.backend`: what a backend offers; :mod:`~optgesture.batch.backends`:
  in-process, local process pool; :mod:`~optgesture.batch.cluster`: Dask.
- :mod:`~optgesture.batch.runner`: skip finished problems, run the rest, write the index.
- :mod:`~optgesture.batch.outputs`: a problem's files, written atomically, its row last.
"""

from optgesture.batch.backend import Backend
from optgesture.batch.backends import InProcess, LocalPool, make_backend
from optgesture.batch.cluster import DaskBackend
from optgesture.batch.index import read_index
from optgesture.batch.jobs import collect
from optgesture.batch.runner import Summary, run_batch
from optgesture.batch.sweep import Job, expand_sweep, make_job
from optgesture.batch.worker import Outcome, run_job

__all__ = [
    "Backend",
    "DaskBackend",
    "InProcess",
    "Job",
    "LocalPool",
    "Outcome",
    "Summary",
    "collect",
    "expand_sweep",
    "make_backend",
    "make_job",
    "read_index",
    "run_batch",
    "run_job",
]
