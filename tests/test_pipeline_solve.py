"""solve(): a spec's path, a mapping or a loaded spec, to a verified result."""

import numpy as np
import pytest

import optgesture
from optgesture.spec import spec_from_dict


def test_solve_takes_a_mapping_too():
    data = {"robot": "pr2", "object": {"primitive": "sphere", "size": 0.3}, "sampling": {"n": 8}}
    r = optgesture.solve(data)
    assert r.loaded.source == "<spec>" and r.verified, r.report.summary()

    same = optgesture.solve(spec_from_dict(data))
    assert np.array_equal(r.timed.positions, same.timed.positions)
    with pytest.raises(optgesture.SpecError, match=r"^<spec>: object.size: "):
        optgesture.solve({**data, "object": {"primitive": "sphere", "size": -1}})
    with pytest.raises(TypeError, match="a spec file's path or a mapping, not int"):
        optgesture.solve(42)
