"""What the benchmark scripts share: the cache folder they run in, and how they exit."""

from __future__ import annotations

import contextlib
import importlib.metadata
import os
import platform
import sys
import tempfile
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


def machine(packages: Sequence[str]) -> dict[str, Any]:
    """The CPU model (``/proc/cpuinfo``), core counts, Python, and some packages' versions."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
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


def print_machine(m: dict[str, Any]) -> None:
    """The closing ``machine:`` line of a benchmark's report."""
    print(
        f"machine: {m['cpu']}, {m['cores']} cores ({m['usable']} usable); Python {m['python']}, "
        + ", ".join(f"{k} {x}" for k, x in m["versions"].items())
    )
