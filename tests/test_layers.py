"""The house's floors: a package imports only its own floor and those below, and no module
imports itself back through others (no cycles, none hidden inside functions).

Every ``import optgesture...`` is read from the source (module level, inside functions and
under ``TYPE_CHECKING`` alike); the README's map of the house lists the same floors.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "optgesture"

#: Each room (a subpackage or a root module of optgesture) on its floor, lowest first.
FLOORS: dict[str, int] = {
    **dict.fromkeys(
        (
            "errors",
            "stopwatch",
            "lifeline",
            "cache",
            "atomic",
            "readonly",
            "assignments",
            "version",
            "lazy",
        ),
        0,
    ),
    "spec": 1,
    **dict.fromkeys(("robot", "shapes"), 2),
    **dict.fromkeys(("collision", "goals", "depiction", "front"), 3),
    **dict.fromkeys(("legibility", "timing", "nlp"), 4),
    "verify": 5,
    "io": 6,
    "pipeline": 7,
    **dict.fromkeys(("batch", "tune", "viz"), 8),
    "cli": 9,
    **dict.fromkeys(("__init__", "__main__"), 10),
}


def module_name(path: Path) -> str:
    """``optgesture.a.b`` of a file (a package's ``__init__`` is the package)."""
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def room(module: str) -> str:
    """The room a module is in: its first name under optgesture."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def imports() -> dict[str, set[str]]:
    """Every module's imports of optgesture modules (the longest existing module named)."""
    files = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    out: dict[str, set[str]] = {}
    for module, path in files.items():
        names: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                subs = [f"{node.module}.{a.name}" for a in node.names]
                # from a package, its modules: the package itself only for its own names
                own = any(s not in files for s in subs)
                targets = [node.module] * own + [s for s in subs if s in files]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            else:
                continue
            for t in targets:
                if t.startswith("optgesture") and t in files and t != module:
                    names.add(t)
        out[module] = names
    return out


GRAPH = imports()


def test_every_room_has_a_floor():
    rooms = {room(m) for m in GRAPH}
    assert rooms <= set(FLOORS), f"rooms without a floor: {sorted(rooms - set(FLOORS))}"


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_no_import_from_a_higher_floor(module):
    here = FLOORS[room(module)]
    up = sorted(t for t in GRAPH[module] if FLOORS[room(t)] > here)
    assert not up, f"{module} (floor {here}) imports higher floors: {up}"


def test_no_cycles():
    seen: dict[str, int] = {}  # 1: on the path, 2: done
    cycles: list[list[str]] = []

    def visit(m: str, path: list[str]) -> None:
        seen[m] = 1
        for t in sorted(GRAPH[m]):
            if seen.get(t) == 1:
                cycles.append(path[path.index(t) :] + [t])
            elif t not in seen:
                visit(t, [*path, t])
        seen[m] = 2

    for m in sorted(GRAPH):
        if m not in seen:
            visit(m, [m])
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c) for c in cycles[:5])
