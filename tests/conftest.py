"""Fixtures shared by the test modules."""

import pytest

from optgesture.robot.model import load_robot


@pytest.fixture(scope="session")
def pr2():
    """The bundled PR2 (``load_robot`` caches it: every test gets the one object)."""
    return load_robot("pr2")
