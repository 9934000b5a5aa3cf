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


def hidden_imports(source: str) -> list[str]:
    """The optgesture imports inside functions of a module's source that say no reason.

    A reason is a comment on the import's lines, or on the lines of the block of imports and
    comments just above it (``# here for start-up time: ...``, an optional extra's guard).
    """
    lines = source.splitlines()
    out = []
    for f in ast.walk(ast.parse(source)):
        if not isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef):
            continue
        for n in ast.walk(f):
            if isinstance(n, ast.ImportFrom):
                names = [n.module or ""]
            elif isinstance(n, ast.Import):
                names = [a.name for a in n.names]
            else:
                continue
            if not any(m.split(".")[0] == "optgesture" for m in names):
                continue
            block = lines[n.lineno - 1 : n.end_lineno]
            above = n.lineno - 2
            while above >= 0 and lines[above].lstrip().startswith(("from ", "import ", "#")):
                block.append(lines[above])
                above -= 1
            if not any("#" in line for line in block):
                out.append(f"{f.name}: {lines[n.lineno - 1].strip()}")
    return out


@pytest.mark.parametrize(
    "path",
    sorted(p for p in PACKAGE.rglob("*.py") if "cli" not in p.relative_to(PACKAGE).parts),
    ids=lambda p: str(p.relative_to(PACKAGE)),
)
def test_imports_inside_functions_say_why(path):
    """Outside cli/ (whose verbs import lazily by design), an import of optgesture inside a
    function is there for start-up time or an optional extra, and a comment says which."""
    assert hidden_imports(path.read_text(encoding="utf-8")) == []


def test_the_hidden_import_check_finds_them():
    bare = "def f():\n    from optgesture.shapes import PRIMITIVES\n"
    assert hidden_imports(bare) == ["f: from optgesture.shapes import PRIMITIVES"]
    said = "def f():\n    from optgesture.shapes import PRIMITIVES  # here for start-up time\n"
    assert hidden_imports(said) == []
    above = "def f():\n    # here for start-up time\n    from a import b\n    import optgesture.x\n"
    assert hidden_imports(above) == []
    assert hidden_imports("def f():\n    import numpy\n") == []
    assert hidden_imports("from optgesture.shapes import PRIMITIVES\n") == []
