"""Rank the candidates of a category: weighted mean of the four factors, seeded ties."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from optgesture.front.catalog.entry import Entry, Kind, Representation
from optgesture.front.salience import factors
from optgesture.front.salience.context import FACTORS, Context, Factor
from optgesture.robot.model import Robot


@dataclass(frozen=True)
class Scores:
    """One candidate's four factor scores, each in [0, 1] (:mod:`.factors`).

    Attributes:
        interaction: the interaction context's fit (audience, setting).
        strategy: the gesture strategy's fit (form or use).
        speech: the speech context's fit (importance -> budget -> complexity cap).
        kinematic: the kinematic configuration's fit (reach, scale).

    """

    interaction: float
    strategy: float
    speech: float
    kinematic: float

    def of(self, factor: Factor) -> float:
        """One factor's score."""
        return float(getattr(self, factor))

    def as_dict(self) -> dict[str, float]:
        """Factor -> score, in the order of :data:`FACTORS` (JSON-ready)."""
        return {f: self.of(f) for f in FACTORS}

    def strongest(self) -> Factor:
        """The factor that scores highest (the first of equals, in :data:`FACTORS` order)."""
        return max(FACTORS, key=self.of)

    def weighted(self, context: Context) -> float:
        """The weighted mean under the context's weights, in [0, 1]."""
        total_w = sum(context.weight(f) for f in FACTORS) or 1.0
        return sum(context.weight(f) * self.of(f) for f in FACTORS) / total_w


@dataclass(frozen=True)
class Choice:
    """One candidate: an object in one representation, its factor scores and total.

    Attributes:
        entry: the catalog object.
        representation: ``form`` (3D), ``outline`` (2D) or ``use`` (mime using it).
        scores: its four factor scores.
        total: the weighted mean [0, 1].

    """

    entry: Entry
    representation: Kind
    scores: Scores
    total: float


def score(entry: Entry, rep: Representation, robot: Robot, context: Context) -> Scores:
    """The four factors of one representation of one object."""
    return Scores(
        interaction=factors.interaction(rep.kind, context.viewers, context.setting),
        strategy=factors.strategy(rep.kind == "use", context.strategy),
        speech=factors.speech(rep.complexity, context.importance),
        kinematic=factors.kinematic(rep.samples, entry.spec.size, robot),
    )


def rank(candidates: Sequence[Entry], robot: Robot, context: Context) -> list[Choice]:
    """Every (object, representation) of the candidates, best first.

    Equal totals (within 1e-9) are ordered by a random permutation seeded by
    ``context.seed``: with no context, a seeded random choice among equals.

    Args:
        candidates: the catalog objects to rank.
        robot: the robot that gestures.
        context: what is known of the situation.

    """
    out = []
    for entry in candidates:
        for rep in entry.representations:
            s = score(entry, rep, robot, context)
            out.append(Choice(entry, rep.kind, s, s.weighted(context)))
    order = np.random.default_rng(context.seed).permutation(len(out))
    tie = {id(c): int(r) for c, r in zip(out, order, strict=True)}
    return sorted(out, key=lambda c: (-round(c.total, 9), tie[id(c)]))
