"""Reference trajectories of the bundled problems, so a restructuring can prove it changed nothing.

Each bundled problem's solved trajectory (its joint positions at every sample, the optimized
knots and the durations) and the key paths of its written file are kept in
``tests/data/golden/``. ``tests/test_problems.py::test_same_trajectory_as_the_reference``
compares every solve against them: bit for bit on the platform they were made on (same CPU
model, numpy, CasADi and Pinocchio), within :data:`ELSEWHERE` on another (a different BLAS or
CPU rounds differently). A change that is meant to alter trajectories remakes them::

    python -m tests.golden            # every bundled problem
    python -m tests.golden pr2_ball   # some

and says so in its commit.
"""

from __future__ import annotations

import json
import platform
import sys
from pathlib import Path
from typing import Any

import numpy as np

GOLDEN = Path(__file__).resolve().parent / "data" / "golden"
#: [rad] on another platform, the largest difference allowed in any joint at any sample
ELSEWHERE = 1e-6


def fingerprint() -> dict[str, str]:
    """What the trajectories' last bits depend on: CPU model and numeric libraries."""
    import casadi
    import pinocchio

    cpu = platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "numpy": np.__version__,
        "casadi": casadi.__version__,
        "pinocchio": pinocchio.__version__,
        "python": platform.python_version(),
    }


def key_paths(doc: Any, prefix: str = "") -> list[str]:
    """Every dict key path of a document (``a.b.c``); a list's items read as its first's."""
    out: list[str] = []
    if isinstance(doc, dict):
        for k in sorted(doc):
            out.append(f"{prefix}{k}")
            out.extend(key_paths(doc[k], f"{prefix}{k}."))
    elif isinstance(doc, list) and doc and isinstance(doc[0], (dict, list)):
        out.extend(key_paths(doc[0], f"{prefix}[]."))
    return out


def record(result: Any, doc: dict[str, Any]) -> dict[str, Any]:
    """What is compared of a solve: arrays, durations and the file's key paths."""
    return {
        "positions": np.asarray(result.timed.positions, float),
        "knots": np.asarray(result.path.angles, float),
        "durations": np.array(
            [result.timed.duration, result.schedule.stroke[1] - result.schedule.stroke[0]]
        ),
        "keys": key_paths(doc),
    }


def save(name: str, rec: dict[str, Any]) -> None:
    """Write one problem's reference."""
    GOLDEN.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(
        GOLDEN / f"{name}.npz",
        positions=rec["positions"],
        knots=rec["knots"],
        durations=rec["durations"],
    )
    meta = {"platform": fingerprint(), "keys": rec["keys"]}
    (GOLDEN / f"{name}.json").write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")


def load(name: str) -> tuple[dict[str, np.ndarray], dict[str, Any]] | None:
    """One problem's reference arrays and metadata, or None if it has none."""
    path = GOLDEN / f"{name}.npz"
    if not path.exists():
        return None
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    return arrays, json.loads((GOLDEN / f"{name}.json").read_text(encoding="utf-8"))


def main(names: list[str]) -> None:
    """Solve the bundled problems (all, or those named) and write their references."""
    import tempfile

    import optgesture
    from optgesture.io.trajectory import read_trajectory

    problems = Path(__file__).resolve().parents[1] / "problems"
    specs = sorted(problems.glob("*.yaml"))
    for spec in specs:
        if names and spec.stem not in names:
            continue
        result = optgesture.solve(spec)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "trajectory.json"
            optgesture.write_trajectory(result, path)
            doc = read_trajectory(path)
        save(spec.stem, record(result, doc))
        print(f"{spec.stem}: {len(result.timed.positions)} samples, verified {result.verified}")


if __name__ == "__main__":
    main(sys.argv[1:])
