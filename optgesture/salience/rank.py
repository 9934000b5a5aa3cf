"""Rank the candidates of a category: weighted mean of the four factors, seeded ties."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from optgesture.catalog.catalog import Entry
from optgesture.robot.model import Robot
from optgesture.salience import factors

FACTORS = ("interaction", "strategy", "speech", "kinematic")


@dataclass(frozen=True)
class Context:
    """What the ranking knows of the situation (all optional).

    Attributes:
        viewers: how many people watch.
        setting: ``public`` or ``one_to_one``.
        importance: how important the word is, in [0, 1].
        strategy: ``form`` or ``use``.
        weights: per factor, its weight (default 1 each).
        seed: breaks ties among equal scores.

    """

    viewers: int | None = None
    setting: str | None = None
    importance: float | None = None
    strategy: str | None = None
    weights: dict[str, float] = field(default_factory=dict)
    seed: int = 0


@dataclass(frozen=True)
class Choice:
    """One candidate: an object in one representation, its factor scores and total.

    Attributes:
        entry: the catalog object.
        representation: ``form`` (3D), ``outline`` (2D) or ``use`` (mime using it).
        scores: per factor, its score in [0, 1].
        total: the weighted mean [0, 1].

    """

    entry: Entry
    representation: str
    scores: dict[str, float]
    total: float


def rank(candidates: list[Entry], robot: Robot, context: Context) -> list[Choice]:
    """Every (object, representation) of the candidates, best first.

    Equal totals (within 1e-9) are ordered by a random permutation seeded by
    ``context.seed``: with no context, a seeded random choice among equals.
    """
    w = {f: float(context.weights.get(f, 1.0)) for f in FACTORS}
    total_w = sum(w.values()) or 1.0
    out = []
    for entry in candidates:
        for rep in [*entry.meshes, *(["use"] if entry.spec.use is not None else [])]:
            s = {
                "interaction": factors.interaction(rep, context.viewers, context.setting),
                "strategy": factors.strategy(rep == "use", context.strategy),
                "speech": factors.speech(entry.complexity[rep], context.importance),
                "kinematic": factors.kinematic(entry.samples[rep], entry.spec.size, robot),
            }
            out.append(Choice(entry, rep, s, sum(w[f] * s[f] for f in FACTORS) / total_w))
    order = np.random.default_rng(context.seed).permutation(len(out))
    tie = {id(c): int(r) for c, r in zip(out, order, strict=True)}
    return sorted(out, key=lambda c: (-round(c.total, 9), tie[id(c)]))
