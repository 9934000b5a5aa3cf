"""Fixtures shared by the test modules."""

import pytest

import optgesture
from optgesture.robot.model import load_robot
from optgesture.spec import spec_from_dict

from .utils import PROBLEMS, baseline_problem


@pytest.fixture(scope="session")
def pr2():
    """The bundled PR2 (``load_robot`` caches it: every test gets the one object)."""
    return load_robot("pr2")


@pytest.fixture(scope="session")
def optimal_box():
    """The PR2 box outline (its pairs closer than the separation) at the time-optimal profile.

    Verified, at the limits: the figures the verification tests inject defects into (effort
    shares, the compression that breaks both limits) are TOPP-RA's. About 7 s, once.
    """
    data = baseline_problem("pr2_box_outline")
    data["timing"] = dict(data.get("timing") or {}, profile="optimal")
    r = optgesture.solve(spec_from_dict(data, source="box.yaml"))
    assert r.verified, r.report.summary()
    return r


@pytest.fixture(scope="session")
def box():
    """The bundled PR2 box outline, solved as shipped (verified; its separation retried)."""
    r = optgesture.solve(PROBLEMS / "pr2_box_outline.yaml")
    assert r.verified, r.report.summary()
    return r
