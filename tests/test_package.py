"""The package root: its public names, imported on first use, and its logger."""

import logging
import subprocess
import sys

import pytest

import optgesture
from tests.utils import ROOT


def _python(code: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120
    )


def test_a_library_warning_prints_nothing_unless_the_application_logs():
    """Without a NullHandler, Python's last-resort handler would print the warning."""
    run = _python(
        "import logging, optgesture; logging.getLogger('optgesture.timing').warning('hello')"
    )
    assert run.returncode == 0, run.stderr
    assert run.stderr == ""


def test_the_null_handler_keeps_records_going_to_the_applications_handlers(caplog):
    assert any(isinstance(h, logging.NullHandler) for h in logging.getLogger("optgesture").handlers)
    with caplog.at_level(logging.INFO):
        logging.getLogger("optgesture.pipeline").info("seen")
    assert "seen" in caplog.text


@pytest.mark.parametrize("name", sorted(set(optgesture.__all__) - {"__version__"}))
def test_every_public_name_resolves(name):
    value = getattr(optgesture, name)
    assert getattr(value, "__name__", name) == name


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        optgesture.nothing_here  # noqa: B018


def test_import_loads_no_heavy_library():
    run = _python(
        "import sys, optgesture; print(sorted(m for m in ('pinocchio', 'coal', 'trimesh', "
        "'casadi', 'numpy') if m in sys.modules))"
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "[]"
