"""What the salience ranking knows of the situation: a :class:`Context`, from code or a file.

This module loads no robot, mesh or catalog (only the spec's YAML reader and pydantic), so a
command line can read and check a context before it loads anything heavy.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Annotated, Literal, get_args

from pydantic import BaseModel, ConfigDict, Field

from optgesture.errors import UnknownNameError
from optgesture.spec.load import read_yaml, validate_model

Factor = Literal["interaction", "strategy", "speech", "kinematic"]
Setting = Literal["public", "one_to_one"]
Strategy = Literal["form", "use"]
FACTORS: tuple[Factor, ...] = get_args(Factor)
SETTINGS: tuple[Setting, ...] = get_args(Setting)
STRATEGIES: tuple[Strategy, ...] = get_args(Strategy)


@dataclass(frozen=True)
class Context:
    """What the ranking knows of the situation (all optional).

    Attributes:
        viewers: how many people watch.
        setting: ``public`` or ``one_to_one``.
        importance: how important the word is, in [0, 1].
        strategy: ``form`` or ``use``.
        weights: per factor (:data:`FACTORS`), its weight (default 1 each); kept read-only.
        seed: breaks ties among equal scores.

    Raises:
        UnknownNameError: a setting, strategy or weighted factor that is not one of the valid
            names (they are listed).

    """

    viewers: int | None = None
    setting: Setting | None = None
    importance: float | None = None
    strategy: Strategy | None = None
    weights: Mapping[str, float] = field(default_factory=dict)
    seed: int = 0

    def __post_init__(self) -> None:
        """Check the names, and keep a read-only copy of the weights."""
        if self.setting is not None and self.setting not in SETTINGS:
            raise UnknownNameError("setting", self.setting, "a salience context", SETTINGS, "takes")
        if self.strategy is not None and self.strategy not in STRATEGIES:
            raise UnknownNameError(
                "strategy", self.strategy, "a salience context", STRATEGIES, "takes"
            )
        for name in self.weights:
            if name not in FACTORS:
                raise UnknownNameError("factor", name, "the salience ranking", FACTORS)
        object.__setattr__(self, "weights", MappingProxyType(dict(self.weights)))

    def weight(self, factor: Factor) -> float:
        """A factor's weight (1 unless given)."""
        return float(self.weights.get(factor, 1.0))


class ContextFile(BaseModel):
    """A context YAML file: the keys of :class:`Context`, checked (errors name file and key)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    viewers: Annotated[int, Field(ge=1)] | None = None
    setting: Setting | None = None
    importance: Annotated[float, Field(ge=0, le=1)] | None = None
    strategy: Strategy | None = None
    weights: dict[Factor, Annotated[float, Field(ge=0)]] = {}
    seed: Annotated[int, Field(ge=0)] = 0


def context_from_file(path: str | Path) -> Context:
    """A :class:`Context` from a YAML file (keys as its attributes).

    Args:
        path: the YAML file.

    Raises:
        SpecError: a missing or unreadable file, unknown keys, bad values, unknown factors in
            ``weights`` (file and key named).

    """
    data = read_yaml(path)
    c = validate_model(ContextFile, data, str(path))
    weights: dict[str, float] = {f: w for f, w in c.weights.items()}
    return Context(c.viewers, c.setting, c.importance, c.strategy, weights, c.seed)
