"""CheckName: every check the code emits is one of the enum, and files get plain strings."""

import ast
import json
from pathlib import Path

import pytest

import optgesture
from optgesture.verify import Check, CheckName

from .utils import reverify

PACKAGE = Path(optgesture.__file__).parent
MAKERS = ("Check", "ratio_check")  # ratio_check(name, ...) makes Check(name, ...)


def _check_calls():
    """Every ``Check(...)`` and ``ratio_check(...)`` call in the package: file, line, name."""
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) in MAKERS:
                arg = node.args[0] if node.args else next(k.value for k in node.keywords)
                yield path.relative_to(PACKAGE), node.lineno, arg


def test_the_values_are_unique_and_snake_case():
    values = [n.value for n in CheckName]
    assert len(values) == len(set(values)) == 15
    assert all(v.isidentifier() and v == v.lower() for v in values)
    assert all(n.name == n.value.upper() for n in CheckName)


def test_every_check_the_code_makes_is_named_by_the_enum():
    calls = list(_check_calls())
    assert len(calls) >= 15  # every module of verify/ that makes checks was found
    named = set()
    for where, line, arg in calls:
        ok = (
            isinstance(arg, ast.Attribute)
            and getattr(arg.value, "id", None) == "CheckName"
            or isinstance(arg, ast.Name)
            and arg.id == "name"  # ratio_check's parameter
        )
        assert ok, f"{where}:{line}: Check named by {ast.unparse(arg)}, not a CheckName"
        if isinstance(arg, ast.Attribute):
            named.add(arg.attr)
    assert named == {n.name for n in CheckName}  # and every name is made somewhere


def test_a_spelling_coerces_and_a_misspelling_raises():
    assert Check("effort", True, 0.0, 1.0, "").name is CheckName.EFFORT
    with pytest.raises(ValueError, match="effrot"):
        Check("effrot", True, 0.0, 1.0, "")
    assert CheckName.EFFORT == "effort" and f"{CheckName.EFFORT:>8}" == "  effort"
    assert str(CheckName.TIME_GRID) == "time_grid"


def test_check_names_are_one_enum_written_as_plain_strings(optimal_box):
    rep = reverify(optimal_box)
    assert all(type(c.name) is CheckName for c in rep.checks)
    names = [c.name for c in rep.checks]
    assert [n.value for n in names] == json.loads(json.dumps(names))
    assert rep.check(CheckName.EFFORT) is not None and rep.failed() == frozenset()
    late = reverify(optimal_box, requested_duration=optimal_box.timed.duration + 0.5)
    assert late.failed() == {CheckName.DURATION}
