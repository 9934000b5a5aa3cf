"""What the benchmark scripts share: the cache folder they run in, and how they exit."""

from __future__ import annotations

import contextlib
import importlib.metadata
import os
import platform
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any


@contextlib.contextmanager
def cache_folder(given: Path | None, prefix: str) -> Iterator[tuple[Path, bool]]:
    """Run with ``OPTGESTURE_CACHE_DIR`` set: ``given``, or a temporary folder removed after.

    Yields:
        The folder, and whether it is temporary. The variable is restored afterwards (worker
        processes started inside inherit it).

    """
    old = os.environ.get("OPTGESTURE_CACHE_DIR")
    tmp = None
    if given is not None:
        cache = given.expanduser().resolve()
        cache.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix=prefix)
        cache = Path(tmp.name)
    os.environ["OPTGESTURE_CACHE_DIR"] = str(cache)
    try:
        yield cache, tmp is not None
    finally:
        if old is None:
            os.environ.pop("OPTGESTURE_CACHE_DIR", None)
        else:
            os.environ["OPTGESTURE_CACHE_DIR"] = old
        if tmp is not None:
            tmp.cleanup()


def run_main(main: Callable[[], int]) -> None:
    """Exit with ``main()``'s code; an exception is reported, not a failure (exit 0)."""
    try:
        code = main()
    except Exception as exc:  # noqa: BLE001 - a benchmark reports, it does not fail the build
        traceback.print_exc()
        print(f"benchmark aborted: {exc}", file=sys.stderr)
        code = 0
    sys.exit(code)


def cpu_model() -> str:
    """The CPU's model name from ``/proc/cpuinfo``, or "" where there is none."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return ""


def machine(packages: Sequence[str]) -> dict[str, Any]:
    """The CPU model (``/proc/cpuinfo``), core counts, Python, and some packages' versions."""
    model = cpu_model() or platform.processor() or platform.machine()
    try:
        usable = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        usable = os.cpu_count() or 1
    versions = {}
    for pkg in packages:
        try:
            versions[pkg] = importlib.metadata.version(pkg)
        except importlib.metadata.PackageNotFoundError:
            versions[pkg] = "-"
    return {
        "cpu": model,
        "cores": os.cpu_count() or 1,
        "usable": usable,
        "python": platform.python_version(),
        "versions": versions,
    }


def print_footer(started: float, m: dict[str, Any]) -> None:
    """The closing lines of a report: total time, load, and the ``machine:`` line.

    Args:
        started: ``time.perf_counter()`` when the benchmark started.
        m: :func:`machine`'s result.

    """
    print()
    print(
        f"total benchmark time {time.perf_counter() - started:.1f} s; load average at the "
        f"end {os.getloadavg()[0]:.2f}"
    )
    print(
        f"machine: {m['cpu']}, {m['cores']} cores ({m['usable']} usable); Python {m['python']}, "
        + ", ".join(f"{k} {x}" for k, x in m["versions"].items())
    )
