"""What a worker does with one job: solve it, and return its row and its files' text.

The worker writes nothing: the process that runs the batch writes every file (atomically),
so a batch behaves the same on a local pool and on a Dask cluster without a shared disk, and
one writer means no two processes race for a file. A worker never raises: every failure is
a row with a status and a one-line message.
"""

from __future__ import annotations

import logging
import time
import traceback
from dataclasses import dataclass, field
from typing import Any

from optgesture.batch.sweep import Job
from optgesture.batch.warm import KNOTS_FILE, knots_text
from optgesture.errors import OptGestureError, RetimingError, SolveError, first_line

log = logging.getLogger(__name__)

STATUSES = ("verified", "unverified", "failed", "invalid", "error")
VERIFIED_FILE = "trajectory.json"
UNVERIFIED_FILE = "trajectory.unverified.json"


@dataclass(frozen=True)
class Outcome:
    """A finished job.

    Attributes:
        row: one row of the index: name, status, message, digest and the metrics.
        files: file name -> text, to be written into the job's folder.

    """

    row: dict[str, Any]
    files: dict[str, str] = field(default_factory=dict)


def describe(exc: BaseException) -> str:
    """``Type: first line``: an unexpected exception, in one line of a row."""
    text = first_line(exc)
    name = type(exc).__name__
    return name if text == name else f"{name}: {text}"


def result_row(result: Any) -> dict[str, Any]:
    """The index columns of a solved result (metrics flattened to numbers and strings)."""
    st, tm = result.path.stats, result.timed
    row: dict[str, Any] = {
        "robot": result.robot.name,
        "object": result.obj.source,
        "object_size_m": result.obj.size,
        "n_targets": int(result.goals.n_tuples * result.goals.n_effectors),
        "iterations": st.total_iterations,
        "solves": len(st.attempts or ()) or 1,
        "solve_time_s": st.total_solve_time,
        # the Ipopt work of the attempts that degradation replaced
        "discarded_iterations": st.discarded_iterations or 0,
        "discarded_solve_time_s": st.discarded_solve_time or 0.0,
        # the time to build the solver when this problem built it; 0 when it reused one
        "build_time_s": st.build_time if st.solver_built else 0.0,
        "solver_reused": not st.solver_built,
        # the first attempt's initial guess: rest, ik, or given (a batch's warm start)
        "warm_start": st.attempts[0].warm_start if st.attempts else st.warm_start,
        "duration_s": tm.duration,
        "minimal_duration_s": tm.minimal_duration,
        "requested_duration_s": tm.requested_duration,
        "duration_feasible": tm.duration_feasible,
        "degraded": len(result.degradation),
        "failed_checks": " ".join(c.name for c in result.report.failures),
    }
    for name, spent in result.stage_times.items():  # where the wall time went
        row[f"{name}_time_s"] = spent
    for k, v in sorted(result.report.metrics.items()):
        if isinstance(v, bool | int | float | str) and k not in row:
            row[k] = v
    return row


def run_job(job: Job) -> Outcome:
    """Solve one job (in a worker). Never raises."""
    # here for start-up time: CasADi (validate imports this package for collect)
    from optgesture.pipeline import solve
    from optgesture.pipeline.document import to_dict_text

    t0 = time.perf_counter()
    row: dict[str, Any] = {"name": job.name, "digest": job.digest, "source": job.source}
    if job.warm_from is not None:
        row["warm_from"] = job.warm_from
    files: dict[str, str] = {}
    try:
        result = solve(job.loaded(), initial=job.initial)
    except (SolveError, RetimingError) as exc:
        row.update(status="failed", message=first_line(exc))
    except OptGestureError as exc:
        row.update(status="invalid", message=first_line(exc))
    except Exception as exc:  # isolate the batch from any bug in one problem
        row.update(status="error", message=describe(exc), traceback=traceback.format_exc(limit=20))
    else:
        status = "verified" if result.verified else "unverified"
        name = VERIFIED_FILE if result.verified else UNVERIFIED_FILE
        row.update(status=status, message="" if result.verified else result.report.summary())
        row.update(result_row(result))
        row["trajectory"] = name
        files[name] = to_dict_text(result)
        files[KNOTS_FILE] = knots_text(result.path.angles)
    row["wall_time_s"] = time.perf_counter() - t0
    return Outcome(row, files)
