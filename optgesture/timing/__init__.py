"""Retiming of joint paths: time-optimal or fixed-duration trajectories (TOPP-RA)."""

from optgesture.timing.retime import retime
from optgesture.timing.timed import TimedPath

__all__ = ["TimedPath", "retime"]
