"""Module and function sizes (issue 18): no module over 300 lines; no function over 60 lines
or with more than 7 parameters without a reason written beside its signature.

Checked on every module of the package. A reason is a comment on the ``def`` line
(``def f(  # 9 parameters: ...``).
"""

import ast
from pathlib import Path

import pytest

from tests.utils import ROOT

PACKAGE = ROOT / "optgesture"
CHECKED = sorted(PACKAGE.rglob("*.py"))  # every module
MAX_MODULE_LINES = 300
MAX_FUNCTION_LINES = 60
MAX_PARAMETERS = 7


def _parameters(f: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    a = f.args
    n = len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs)
    return n - (1 if a.args and a.args[0].arg in ("self", "cls") else 0)


def oversized(source: str) -> list[str]:
    """What in one module's source breaks the limits, without a reason beside it."""
    lines = source.splitlines()
    out = [f"{len(lines)} lines"] if len(lines) > MAX_MODULE_LINES else []
    for f in ast.walk(ast.parse(source)):
        if not isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef):
            continue
        length = f.end_lineno - f.lineno + 1
        big = length > MAX_FUNCTION_LINES or _parameters(f) > MAX_PARAMETERS
        if big and "#" not in lines[f.lineno - 1]:
            out.append(f"{f.name}: {length} lines, {_parameters(f)} parameters")
    return out


@pytest.mark.parametrize("path", CHECKED, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_within_the_limits(path: Path):
    assert oversized(path.read_text(encoding="utf-8")) == []


def test_the_check_finds_what_is_oversized():
    params = ", ".join(f"a{i}" for i in range(8))
    assert oversized(f"def f({params}):\n    pass\n") == ["f: 2 lines, 8 parameters"]
    assert oversized(f"def f({params}):  # 8 parameters: a reason\n    pass\n") == []
    assert oversized("class C:\n    def m(self, a, b, c, d, e, f, g):\n        pass\n") == []
    long = "def g():\n" + "    x = 1\n" * 60
    assert oversized(long) == ["g: 61 lines, 0 parameters"]
    assert oversized("x = 1\n" * 301) == ["301 lines"]
