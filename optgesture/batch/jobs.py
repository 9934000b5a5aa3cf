"""From the command line's SPECS to a list of jobs: files, folders, globs and sweeps."""

from __future__ import annotations

import copy
import glob
from pathlib import Path

from optgesture.batch.sweep import Job, check_unique, expand_sweep, is_sweep, make_job
from optgesture.errors import SweepError
from optgesture.spec.load import read_yaml

DEFAULT_LIMIT = 10_000


def _files(arg: str) -> list[Path]:
    p = Path(arg)
    if p.is_dir():
        found = sorted([*p.glob("*.yaml"), *p.glob("*.yml")])
        if not found:
            raise SweepError(arg, "", "the folder holds no .yaml spec")
        return found
    if glob.has_magic(arg):
        found = sorted(Path(f) for f in glob.glob(arg, recursive=True) if Path(f).is_file())
        if not found:
            raise SweepError(arg, "", "no file matches this pattern")
        return found
    if not p.is_file():
        raise SweepError(arg, "", "file not found")
    return [p]


def collect(specs: list[str], limit: int | None = DEFAULT_LIMIT) -> list[Job]:
    """The jobs of a batch, in a stable order (arguments in order, globs sorted).

    Args:
        specs: spec files, sweep files, folders (their ``*.yaml``) or glob patterns.
        limit: the most problems a batch may hold.

    Raises:
        SweepError: nothing to run, a pattern that matches nothing, more than ``limit``
            problems, two different problems with one name.
        SpecError: a spec (or an expanded sweep problem) is invalid, or names a robot or a
            mesh that does not exist.

    """
    if not specs:
        raise SweepError("<batch>", "", "no spec given")
    # here for start-up time: the pipeline's stages load Pinocchio, Coal and trimesh, which
    # `import optgesture.batch` need not (0.30 s, 1.1 s with them)
    from optgesture.pipeline.objects import check_files

    jobs: list[Job] = []
    seen: set[str] = set()
    for arg in specs:
        for path in _files(arg):
            data = read_yaml(path)
            if is_sweep(data):
                left = None if limit is None else max(limit - len(jobs), 0)
                new = expand_sweep(path, data, left)
            else:
                job = make_job(
                    str(data.get("name") or path.stem), data, str(path), path.resolve().parent
                )
                check_files(job.loaded())  # validate up front: schema, robot and mesh
                new = [job]
            for j in new:
                if (j.name, j.digest) not in seen:
                    seen.add((j.name, j.digest))
                    jobs.append(j)
            if limit is not None and len(jobs) > limit:
                raise SweepError(
                    str(path), "", f"the batch holds more than --max-problems = {limit} problems"
                )
    if not jobs:
        raise SweepError(" ".join(specs), "", "the batch holds no problem")
    check_unique(jobs)
    return jobs


def with_jit(jobs: list[Job]) -> list[Job]:
    """The jobs with ``optimization.jit: true`` (``optgesture batch --jit``).

    Each NLP structure is compiled to C once (cached on disk, keyed by structure) and loaded
    by every worker: 1.13x throughput on the reference class (benchmarks/batch_bench.py),
    after a compile of about 15 s per structure.
    """
    out = []
    for j in jobs:
        data = copy.deepcopy(j.data)
        data.setdefault("optimization", {})["jit"] = True
        out.append(make_job(j.name, data, j.source, Path(j.base_dir)))
    return out
