"""The front's layering: what its modules import, read from their source and from a fresh
interpreter."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from .utils import ROOT

FRONT = ROOT / "optgesture" / "front"
MODULES = sorted(FRONT.rglob("*.py"))
# the floors above the front: it ends at the spec, the caller solves it
ABOVE = (
    "optgesture.pipeline",
    "optgesture.verify",
    "optgesture.timing",
    "optgesture.nlp",
    "optgesture.legibility",
    "optgesture.batch",
    "optgesture.tune",
    "optgesture.viz",
    "optgesture.cli",
)


def _module(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path, source: str | None = None) -> list[tuple[str, int, bool]]:
    """Every optgesture module a file imports: (name, line, inside a function)."""
    package = _module(path).rsplit(".", 1)[0] if path.name != "__init__.py" else _module(path)
    found: list[tuple[str, int, bool]] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef)
            if isinstance(child, ast.Import):
                found.extend((a.name, child.lineno, in_function) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:  # relative: from the file's package up
                    up = package.split(".")[: len(package.split(".")) - child.level + 1]
                    base = ".".join([*up, *([base] if base else [])])
                found.append((base, child.lineno, in_function))
            visit(child, inner)

    visit(ast.parse(path.read_text() if source is None else source), False)
    return [(name, line, inner) for name, line, inner in found if name.startswith("optgesture")]


def _under(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + ".")


def test_imports_are_read():
    names = {_module(p) for p in MODULES}
    assert {"optgesture.front.say", "optgesture.front.catalog.catalog"} <= names
    source = (
        "import numpy\nfrom optgesture.errors import X\nfrom . import factors\n"
        "def f():\n    from ..catalog.entry import Entry\n    import optgesture.spec\n"
    )
    assert _imports(FRONT / "salience" / "rank.py", source) == [
        ("optgesture.errors", 2, False),
        ("optgesture.front.salience", 3, False),
        ("optgesture.front.catalog.entry", 5, True),
        ("optgesture.spec", 6, True),
    ]


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _module(p))
def test_no_import_inside_a_function(path):
    # catalog -> language (the lexicon) and salience -> spec (the context file) were
    # imported inside functions
    inside = [(n, line) for n, line, inner in _imports(path) if inner]
    assert inside == []


@pytest.mark.parametrize("path", MODULES, ids=lambda p: _module(p))
def test_the_front_imports_nothing_above_it(path):
    names = [n for n, _, _ in _imports(path)]
    assert "optgesture" not in names  # the root's lazy names would reach the pipeline
    assert [n for n in names if any(_under(n, a) for a in ABOVE)] == []


@pytest.mark.parametrize("path", sorted((FRONT / "catalog").glob("*.py")), ids=lambda p: p.stem)
def test_the_catalog_imports_neither_language_nor_salience(path):
    higher = ("optgesture.front.language", "optgesture.front.salience", "optgesture.front.say")
    names = [n for n, _, _ in _imports(path)]
    assert [n for n in names if any(_under(n, h) for h in higher)] == []


def _loaded_after(statement: str) -> set[str]:
    code = f"import sys\n{statement}\nprint(' '.join(sorted(sys.modules)))"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    return set(out.stdout.split())


def test_loading_a_catalog_loads_no_language():
    loaded = _loaded_after(
        "from optgesture.front.catalog.catalog import load_catalog\nload_catalog()"
    )
    assert "optgesture.front.catalog.lexicon" in loaded
    assert not {m for m in loaded if m.startswith("optgesture.front.language")}


def test_a_context_loads_no_robot_and_no_mesh():
    loaded = _loaded_after(
        "from optgesture.front.salience.context import context_from_file, Context, FACTORS"
    )
    assert "optgesture.front.salience.context" in loaded
    assert not {"trimesh", "pinocchio", "optgesture.robot.model"} & loaded
