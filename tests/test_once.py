"""One solve of one spec: solve without degradation, its initial guess."""

import numpy as np

import optgesture
from optgesture.pipeline.once import solve_once
from optgesture.spec import spec_from_dict


def test_solve_once_is_solve_without_degradation_and_ignores_a_misshapen_guess():
    loaded = spec_from_dict(
        {"robot": "pr2", "object": {"primitive": "sphere", "size": 0.3}, "sampling": {"n": 8}}
    )
    once = solve_once(loaded)
    assert once.verified and once.degradation == []
    assert np.array_equal(once.timed.positions, optgesture.solve(loaded).timed.positions)
    K, nv = once.path.angles.shape
    again = solve_once(loaded, initial=np.zeros((K + 1, nv)))  # not (K, nv): not used
    assert np.array_equal(again.timed.positions, once.timed.positions)
    assert again.path.stats.attempts[0].warm_start == "rest"
    warm = solve_once(loaded, initial=once.path.angles)  # its own solution: used
    assert warm.path.stats.attempts[0].warm_start == "given" and warm.verified
