"""The style checks CI runs with the tests: ruff's lint and format, and mypy on the package.

Each runs as the developer would (from the repository root, with pyproject.toml's settings);
a tool that is not installed skips its test, saying which extra installs it.
"""

import importlib.util
import subprocess
import sys

import pytest

from tests.utils import ROOT


def _run(tool: str, *args: str) -> subprocess.CompletedProcess:
    if importlib.util.find_spec(tool) is None:
        pytest.skip(f"{tool} is not installed (pip install -e '.[test]' installs it)")
    return subprocess.run(
        [sys.executable, "-m", tool, *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )


def test_ruff_check():
    run = _run("ruff", "check", "--no-cache")
    assert run.returncode == 0, run.stdout + run.stderr


def test_ruff_format():
    run = _run("ruff", "format", "--check", "--no-cache")
    assert run.returncode == 0, run.stdout + run.stderr


def test_mypy():
    """The whole package non-strict, front/nlp/pipeline/verify strict (pyproject.toml)."""
    run = _run("mypy")
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-2000:]
    assert run.stdout.startswith("Success: no issues found")
