"""Start-up time of the command line: ``python -m optgesture`` for its light verbs.

Each verb runs ``--runs`` times in a fresh interpreter (``python -m optgesture VERB ...``,
output discarded), round-robin over the verbs so that a change in load affects them alike; the
table gives the best and the median wall time against the 0.3 s target (met on the best run:
the median shows what other processes cost). A last column names the heavy libraries
(Pinocchio, Coal, trimesh, CasADi) that the verb imported, read from ``python -X importtime``.
The ``floor`` row times, in the same rounds, a typer app of one command that takes a path:
what any typer command costs on the machine before optgesture imports anything.

Usage::

    PYTHONPATH=. python3 benchmarks/cli_startup.py [--runs 5]

The exit code is 0 whatever the figures (a benchmark, not a test). See benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.common import machine, print_footer, run_main  # noqa: E402

TARGET = 0.3  # [s] the start-up target for --help, schema and info
HEAVY = ("pinocchio", "coal", "trimesh", "casadi")
VERBS = {
    "--help": ["--help"],
    "schema": ["schema"],
    "info": ["info", str(ROOT / "tests" / "data" / "trajectories" / "pr2_ball_fast_v1.json")],
}


# the floor: a typer app of one command that takes a path, as schema and info do (typer >= 0.16
# coerces every parameter with pydantic, which it then imports)
FLOOR = """
from pathlib import Path
import typer
app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)
@app.command()
def show(path: Path) -> None:
    print(path)
@app.command()
def other() -> None:
    pass
app()
"""


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _wall(args: list[str] | None) -> float:
    """One run's wall time [s] (``args`` None: the floor's)."""
    start = time.perf_counter()
    command = ["-c", FLOOR, "show", "x"] if args is None else ["-m", "optgesture", *args]
    subprocess.run(
        [sys.executable, *command],
        cwd=ROOT,
        env=_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=True,
    )
    return time.perf_counter() - start


def heavy_imports(args: list[str]) -> list[str]:
    """The heavy top-level packages a verb imports (from ``-X importtime``'s lines)."""
    run = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "optgesture", *args],
        cwd=ROOT,
        env=_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        check=True,
    )
    found = {line.rsplit("|", 1)[-1].strip() for line in run.stderr.splitlines() if "|" in line}
    return [name for name in HEAVY if name in found]


def main() -> int:
    """Time each verb and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="timed runs per verb (default 5)")
    args = parser.parse_args()
    started = time.perf_counter()
    print(f"load average at the start {os.getloadavg()[0]:.2f}; {args.runs} runs per verb")
    for argv in VERBS.values():  # untimed: the file system's caches
        _wall(argv)
    times: dict[str, list[float]] = {verb: [] for verb in [*VERBS, "floor"]}
    for _ in range(args.runs):
        for verb, argv in VERBS.items():
            times[verb].append(_wall(argv))
        times["floor"].append(_wall(None))
    print()
    print(f"{'verb':<8} {'best [s]':>9} {'median [s]':>11} {'target [s]':>11}  {'':<7} heavy")
    for verb, argv in VERBS.items():
        best, median = min(times[verb]), statistics.median(times[verb])
        mark = "met" if best <= TARGET else "missed"
        heavy = ", ".join(heavy_imports(argv)) or "-"
        print(f"{verb:<8} {best:>9.3f} {median:>11.3f} {TARGET:>11.1f}  {mark:<7} {heavy}")
    floor = times["floor"]
    print(
        f"{'floor':<8} {min(floor):>9.3f} {statistics.median(floor):>11.3f}  (a typer app of one "
        "command taking a path: Python, typer, click, rich, pydantic)"
    )
    print_footer(started, machine(["typer", "rich", "pydantic", "numpy"]))
    return 0


if __name__ == "__main__":
    run_main(main)
