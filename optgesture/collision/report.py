"""The collision check's report: the closest approach per pair group, intervals of contact.

The intervals are those in which a link pair comes closer than zero (penetration) or than the
margin.

:func:`optgesture.collision.check.check_trajectory` makes it; verification and the trajectory
file read it.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

GROUPS = ("arm-arm", "arm-body")


@dataclass(frozen=True)
class GroupMinimum:
    """The closest approach within one pair group.

    Attributes:
        group: "arm-arm" or "arm-body".
        distance: the minimum signed distance [m]; negative when penetrating.
        time: when it occurs [s].
        pair: the two links.

    """

    group: str
    distance: float
    time: float
    pair: tuple[str, str]


@dataclass(frozen=True)
class Interval:
    """A time interval during which one link pair is closer than a threshold.

    Attributes:
        pair: the two links.
        group: "arm-arm" or "arm-body".
        start: time of the first sample in the interval [s].
        end: time of the last sample in the interval [s].
        distance: the minimum signed distance in the interval [m].
        time: when that minimum occurs [s].

    """

    pair: tuple[str, str]
    group: str
    start: float
    end: float
    distance: float
    time: float


@dataclass(frozen=True)
class CollisionReport:
    """Result of :func:`optgesture.collision.check.check_trajectory`.

    Attributes:
        robot: robot name.
        level: "hull" or "mesh".
        margin: the robot config's safety margin [m].
        n_samples: configurations checked.
        rate: sampling rate of the check [Hz] (the smallest over the trajectory).
        n_pairs: active link pairs per group.
        minima: per group that has active pairs, its closest approach.
        penetrations: intervals with a signed distance < 0, by start time.
        margin_violations: intervals with a signed distance < margin, by start time.
        hull_minima: per group, the closest approach of the convex proxies (hulls, hull
            parts, capsules), which bound the meshes' distances from below.
        hull_penetrations: intervals in which convex proxies intersect (on meshes, reported,
            not judged: a proxy is larger than its mesh).
        queries: Coal distance queries made.
        elapsed: wall time of the check [s].

    """

    robot: str
    level: str
    margin: float
    n_samples: int
    rate: float
    n_pairs: dict[str, int]
    minima: dict[str, GroupMinimum]
    penetrations: list[Interval] = field(default_factory=list)
    margin_violations: list[Interval] = field(default_factory=list)
    hull_minima: dict[str, GroupMinimum] = field(default_factory=dict)
    hull_penetrations: list[Interval] = field(default_factory=list)
    queries: int = 0
    elapsed: float = 0.0

    @property
    def passed(self) -> bool:
        """True when no pair penetrates (signed distance >= 0 everywhere)."""
        return not self.penetrations

    @property
    def passed_margin(self) -> bool:
        """True when every pair keeps at least the margin."""
        return not self.margin_violations

    @property
    def min_distance(self) -> float:
        """The smallest distance over all groups [m] (inf without active pairs)."""
        return min((m.distance for m in self.minima.values()), default=float("inf"))

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (passed flags included)."""
        out = asdict(self)
        out["passed"], out["passed_margin"] = self.passed, self.passed_margin
        return out

    def summary(self) -> str:
        """A few lines for people: minima per group, penetrations."""
        lines = [
            f"collisions ({self.level}, {self.n_samples} samples at >= {self.rate:.0f} Hz): "
            f"{'passed' if self.passed else 'FAILED'}; margin {self.margin:.3f} m "
            f"{'kept' if self.passed_margin else 'violated'}"
        ]
        for g, m in self.minima.items():
            lines.append(
                f"  {g}: min {m.distance:+.4f} m at {m.time:.2f} s ({m.pair[0]}, {m.pair[1]})"
            )
        for iv in self.penetrations:
            lines.append(
                f"  penetration {iv.pair[0]} / {iv.pair[1]}: {iv.start:.2f}-{iv.end:.2f} s, "
                f"deepest {iv.distance:+.4f} m at {iv.time:.2f} s"
            )
        return "\n".join(lines)
