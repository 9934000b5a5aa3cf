"""The gesture problem spec: *what* to solve, validated, in metres, seconds and radians.

Exported as JSON Schema by ``optgesture schema``. Its parts are defined by concept in the
package's modules (:mod:`optgesture.spec.object`, :mod:`optgesture.spec.optimization`,
:mod:`optgesture.spec.timing`, :mod:`optgesture.spec.audience`, :mod:`optgesture.spec.verify`)
on the strict base and number types of :mod:`optgesture.spec.strict`.
"""

from __future__ import annotations

from optgesture.spec.audience import AudienceSpec, LegibilitySpec
from optgesture.spec.object import DepictionSpec, ObjectSpec, SamplingSpec
from optgesture.spec.optimization import GoalsSpec, OptimizationSpec
from optgesture.spec.strict import Strict
from optgesture.spec.timing import TimingSpec
from optgesture.spec.verify import DegradationSpec, VerifySpec


class GestureSpec(Strict):
    """A gesture problem: a robot traces an object.

    Attributes:
        name: a name for outputs; default: the spec file's stem.
        robot: a bundled robot name (``pr2``) or a robot config path.
        object: what to trace and where.
        sampling: how to sample it.
        depiction: how the hands show it (trace, enclose, or samples).
        goals: grouping and order.
        optimization: the trajectory optimization.
        timing: retiming.
        verify: verification thresholds.
        audience: the viewers.
        legibility: legibility cost settings.
        degradation: what to give up when the shape cannot be traced.

    """

    name: str | None = None
    robot: str = "pr2"
    object: ObjectSpec
    sampling: SamplingSpec = SamplingSpec()
    depiction: DepictionSpec = DepictionSpec()
    goals: GoalsSpec = GoalsSpec()
    optimization: OptimizationSpec = OptimizationSpec()
    timing: TimingSpec = TimingSpec()
    verify: VerifySpec = VerifySpec()
    audience: AudienceSpec = AudienceSpec()
    legibility: LegibilitySpec = LegibilitySpec()
    degradation: DegradationSpec = DegradationSpec()

    @property
    def technique(self) -> str:
        """The depiction technique in force (see :meth:`DepictionSpec.resolved`)."""
        g = self.goals
        manual = g.tuples is not None or g.order != "auto"
        return self.depiction.resolved(self.sampling.mode, manual)
