"""What verification reads of a trajectory: its four sample arrays, from any object."""

import numpy as np

from optgesture.verify import Tolerances, verify

from .utils import reverify, separation_of


class Samples:
    """Only the four arrays of :class:`optgesture.verify.sampled.Sampled`, nothing else."""

    __slots__ = ("times", "positions", "velocities", "accelerations")

    def __init__(self, timed):
        for name in self.__slots__:
            setattr(self, name, np.array(getattr(timed, name)))


def test_the_four_arrays_are_all_verification_reads(optimal_box):
    r = optimal_box
    sep = separation_of(r) + r.path.stats.attempts[-1].separation_margin
    tol = Tolerances(5.0, None, separation_of(r), separation_target=sep)
    bare = verify(r.robot, Samples(r.timed), r.goals, r.target_times, tol)
    full = verify(r.robot, r.timed, r.goals, r.target_times, tol)
    assert bare.checks == full.checks and bare.targets == full.targets
    assert repr(bare.metrics) == repr(full.metrics)  # (a NaN figure is not equal to itself)
    assert bare.passed and reverify(r).passed
