"""Rank the candidates of a category: weighted mean of the four factors, seeded ties."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from optgesture.front.catalog.catalog import Entry
from optgesture.front.salience import factors
from optgesture.robot.model import Robot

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


def context_from_file(path) -> Context:
    """A :class:`Context` from a YAML file (keys as its attributes; errors name file and key).

    Raises:
        SpecError: unknown keys, bad values, unknown factors in ``weights``.

    """
    from optgesture.spec.load import read_yaml, validate_model
    from optgesture.spec.schema import _Strict

    class ContextFile(_Strict):
        viewers: Annotated[int, Field(ge=1)] | None = None
        setting: Literal["public", "one_to_one"] | None = None
        importance: Annotated[float, Field(ge=0, le=1)] | None = None
        strategy: Literal["form", "use"] | None = None
        weights: dict[
            Literal["interaction", "strategy", "speech", "kinematic"], Annotated[float, Field(ge=0)]
        ] = {}
        seed: Annotated[int, Field(ge=0)] = 0

    data = read_yaml(path)
    c = validate_model(ContextFile, data, str(path))
    return Context(c.viewers, c.setting, c.importance, c.strategy, dict(c.weights), c.seed)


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
