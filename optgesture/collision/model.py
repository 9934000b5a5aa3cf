"""The collision model of a robot: its shapes, groups and the link pairs to check.

Groups: each end-effector's arm is the set of links its arm joints move (the subtree of its
first arm joint); ``body`` is every other link with collision geometry (torso, head, base...).
Candidate pairs are every link of one arm against every link of each other arm ("arm-arm")
and every arm link against every body link ("arm-body"); the config's
``collision.enabled_pairs`` are checked whatever the rules below say.

Neither model skips a pair because samples never brought it close: a pair is left out when
its links are adjacent (one is the other's parent in the URDF), when the config's
``collision.disabled_pairs`` declares it (links in contact by construction, like an SRDF's
disabled collisions), or when kinematic reach bounds prove it farther apart than the margin in
every configuration within the joint limits (:mod:`optgesture.collision.reach`). The random
configurations (:mod:`optgesture.collision.sampling`, cached on disk) only drop, for the
optimizer, pairs whose hulls are in collision in nearly every sample (it could not separate
them). Verification (:func:`verification_model`) checks those too: nothing it relies on is
read from disk.
"""

from __future__ import annotations

import functools
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from optgesture.collision.distance import PairDistances
from optgesture.collision.geometry import BODY, Geometry, build_geometry
from optgesture.collision.reach import pair_lower_bounds
from optgesture.collision.sampling import cached_sample_pairs, settings
from optgesture.errors import RobotConfigError, UnknownNameError
from optgesture.readonly import read_only

if TYPE_CHECKING:
    from optgesture.robot.model import Robot

log = logging.getLogger(__name__)

Pair = tuple[str, str, str]
"""A link pair and its group: ``(link_a, link_b, "arm-arm" | "arm-body")``."""


@dataclass(frozen=True, eq=False)
class CollisionModel:
    """What to check for collisions on a robot, and with which shapes.

    Attributes:
        robot: the robot.
        geometry: its collision shapes (hulls and meshes, candidate pairs added to both).
        margin: safety distance from the robot config [m].
        groups: per group ("left", "right"..., "body"), its links.
        candidates: every candidate link pair with its group.
        pairs: the active (checked) link pairs.
        disabled: per disabled link pair ``(link_a, link_b)``, the reason.
        stats: per candidate pair, the sampling result (``collision_fraction``,
            ``min_distance`` [m], ``verdict``) and the reach bound (``lower_bound`` [m]).
        cache_path: the JSON file holding the sampling result (None: a verification model,
            which reads none).
        active: indices into the geometry models' collision pairs of the active geometry pairs.
        active_pair: per active geometry pair, the index of its link pair in ``pairs``.

    """

    robot: Robot
    geometry: Geometry
    margin: float
    groups: dict[str, tuple[str, ...]]
    candidates: tuple[Pair, ...]
    pairs: tuple[Pair, ...]
    disabled: dict[tuple[str, str], str]
    stats: dict[tuple[str, str], dict[str, Any]]
    cache_path: Path | None
    active: np.ndarray
    active_pair: np.ndarray

    @functools.cached_property
    def evaluator(self) -> PairDistances:
        """The distance evaluator over this model's geometry pairs (not thread-safe)."""
        return PairDistances(self.robot, self.geometry)

    def summary(self) -> dict[str, int]:
        """Pair counts: candidates and active per group, disabled per reason."""
        out: dict[str, int] = {"candidates": len(self.candidates), "active": len(self.pairs)}
        for group in ("arm-arm", "arm-body"):
            out[f"candidates {group}"] = sum(p[2] == group for p in self.candidates)
            out[f"active {group}"] = sum(p[2] == group for p in self.pairs)
        for reason in ("adjacent", "always", "never", "reach", "config"):
            out[f"disabled {reason}"] = sum(r.startswith(reason) for r in self.disabled.values())
        return out


def _candidates(geometry: Geometry, arms: list[str]) -> tuple[list[Pair], dict[str, list[str]]]:
    """Candidate link pairs (in a deterministic order) and the links of each group."""
    groups: dict[str, list[str]] = {g: [] for g in [*arms, BODY]}
    for link, group in zip(geometry.links, geometry.groups, strict=True):
        if link not in groups[group]:
            groups[group].append(link)
    out: list[Pair] = []
    for i, arm in enumerate(arms):
        for other in arms[i + 1 :]:
            out += [(a, b, "arm-arm") for a in groups[arm] for b in groups[other]]
        out += [(a, b, "arm-body") for a in groups[arm] for b in groups[BODY]]
    return out, groups


def _config_pairs(
    robot: Robot, key: str, entries: list[tuple[str, str]], index: dict[frozenset, tuple]
) -> dict[tuple[str, str], str]:
    """Resolve the config's link pairs to candidate pairs; errors name the YAML key."""
    source = str(robot.config_path)
    links = {link for pair in index for link in pair}
    bodies = {f.name for f in robot.full_model.frames if f.type == pin.FrameType.BODY}
    out = {}
    for i, pair in enumerate(entries):
        for k, link in enumerate(pair):
            if link not in links:
                where = f"collision.{key}[{i}][{k}]"
                if link in bodies:
                    raise RobotConfigError(source, where, f"link '{link}' has no geometry")
                err = UnknownNameError("link", link, f"robot {robot.name}", sorted(links))
                raise RobotConfigError(source, where, str(err))
        cand = index.get(frozenset(pair))
        if cand is None:
            raise RobotConfigError(
                source,
                f"collision.{key}[{i}]",
                f"'{pair[0]}' and '{pair[1]}' are not a checked pair: only pairs of links on "
                "different arms, or of an arm link and a body link, are checked",
            )
        out[cand] = f"collision.{key}[{i}]"
    return out


def _parent_link(model: pin.Model, link: str) -> str | None:
    """The link a link hangs from (through its joint and any fixed frames), or None."""
    f = model.frames[model.getFrameId(link)].parentFrame
    while f > 0 and model.frames[f].type != pin.FrameType.BODY:
        f = model.frames[f].parentFrame
    return model.frames[f].name if f > 0 else None


def adjacent(robot: Robot, a: str, b: str) -> bool:
    """True when one link is the other's parent in the URDF (one joint between them)."""
    full = robot.full_model
    return _parent_link(full, a) == b or _parent_link(full, b) == a


def build_collision_model(robot: Robot) -> CollisionModel:
    """Build a robot's collision model (sampling, or reading the cached sampling result).

    Raises:
        RobotConfigError: the config's ``collision`` section names unknown links or pairs
            that are not checked, or the URDF has no usable geometry.

    """
    cfg = robot.config.collision
    geometry = build_geometry(robot)
    arms = [ee.name for ee in robot.config.end_effectors]
    candidates, groups = _candidates(geometry, arms)
    index = {frozenset(p[:2]): p[:2] for p in candidates}
    disable = _config_pairs(robot, "disabled_pairs", cfg.disabled_pairs, index)
    enable = _config_pairs(robot, "enabled_pairs", cfg.enabled_pairs, index)
    both = set(disable) & set(enable)
    if both:
        pair = sorted(both)[0]
        raise RobotConfigError(
            str(robot.config_path), enable[pair], f"pair {list(pair)} is also in disabled_pairs"
        )

    link_pairs = [p[:2] for p in candidates]
    column_of = {p: c for c, p in enumerate(link_pairs)}
    gpairs = [
        (ga, gb)
        for ga, gb in _geometry_pairs(geometry, arms)
        if (geometry.links[ga], geometry.links[gb]) in column_of
    ]
    gpairs.sort(key=lambda g: column_of[(geometry.links[g[0]], geometry.links[g[1]])])
    for gm in (geometry.hulls, geometry.meshes):
        gm.removeAllCollisionPairs()
        for ga, gb in gpairs:
            gm.addCollisionPair(pin.CollisionPair(ga, gb))
    columns = np.array([column_of[(geometry.links[a], geometry.links[b])] for a, b in gpairs])

    dist = PairDistances(robot, geometry)
    sampled, cache_path = cached_sample_pairs(robot, dist, link_pairs, columns, geometry.kind)
    bounds = _reach_bounds(robot, geometry)
    s = settings(robot)
    disabled: dict[tuple[str, str], str] = {}
    stats: dict[tuple[str, str], dict[str, Any]] = {}
    for pair in link_pairs:
        st = stats[pair] = {**sampled[pair], "lower_bound": bounds[pair]}
        if pair in disable:
            disabled[pair] = f"config: {disable[pair]}"
        elif pair in enable:
            continue
        elif adjacent(robot, *pair):
            disabled[pair] = "adjacent: one link is the other's parent"
        elif bounds[pair] > cfg.margin:
            disabled[pair] = f"reach: at least {bounds[pair]:.3f} m apart within the joint limits"
        elif st["verdict"] == "always":
            disabled[pair] = (
                f"always: hulls in collision in {100 * st['collision_fraction']:.1f}% of "
                f"{s['samples']} samples"
            )
    return _assemble(robot, geometry, groups, candidates, disabled, stats, cache_path)


def _reach_bounds(robot: Robot, geometry: Geometry) -> dict[tuple[str, str], float]:
    """Per candidate link pair, the reach lower bound of its distance [m]."""
    cps = _gpairs(geometry)
    out: dict[tuple[str, str], float] = {}
    for cp, lb in zip(cps, pair_lower_bounds(robot, geometry, cps), strict=True):
        lp = (geometry.links[cp.first], geometry.links[cp.second])
        out[lp] = min(out.get(lp, np.inf), lb)
    return out


def _assemble(
    robot: Robot,
    geometry: Geometry,
    groups: dict[str, Any],
    candidates: Any,
    disabled: dict[tuple[str, str], str],
    stats: dict[tuple[str, str], dict[str, Any]],
    cache_path: Path | None,
) -> CollisionModel:
    """The model whose active pairs are the candidates that are not disabled."""
    pairs = tuple(p for p in candidates if p[:2] not in disabled)
    pair_of = {p[:2]: i for i, p in enumerate(pairs)}
    links = [(geometry.links[cp.first], geometry.links[cp.second]) for cp in _gpairs(geometry)]
    active = [i for i, lp in enumerate(links) if lp in pair_of]
    model = CollisionModel(
        robot=robot,
        geometry=geometry,
        margin=robot.config.collision.margin,
        groups={g: tuple(v) for g, v in groups.items()},
        candidates=tuple(candidates),
        pairs=pairs,
        disabled=disabled,
        stats=stats,
        cache_path=cache_path,
        active=np.array(active, dtype=int),
        active_pair=np.array([pair_of[links[i]] for i in active], dtype=int),
    )
    log.info("collision model of %s: %s", robot.name, model.summary())
    return model


def _gpairs(geometry: Geometry) -> list[pin.CollisionPair]:
    """The candidate geometry pairs, sorted by link pair (as added to both models)."""
    return list(geometry.hulls.collisionPairs)


def build_verification_model(robot: Robot, base: CollisionModel) -> CollisionModel:
    """Verification's collision model: ``base`` (the optimizer's) without sampled exclusions.

    Of ``base``'s exclusions, those computed from the URDF and the robot config are kept
    (adjacent links, the config's ``disabled_pairs``, pairs the reach bound proves apart);
    the pairs the random samples found always in collision are checked. Nothing it relies on
    is read from the on-disk pair cache.
    """
    disabled = {p: why for p, why in base.disabled.items() if not why.startswith("always")}
    return _assemble(robot, base.geometry, base.groups, base.candidates, disabled, base.stats, None)


def _geometry_pairs(geometry: Geometry, arms: list[str]) -> list[tuple[int, int]]:
    """Geometry index pairs ``(arm object, object of a later arm or of the body)``."""
    rank = {g: i for i, g in enumerate([*arms, BODY])}
    n = len(geometry.links)
    return [
        (a, b)
        for a in range(n)
        for b in range(n)
        if geometry.groups[a] != BODY and rank[geometry.groups[a]] < rank[geometry.groups[b]]
    ]


@functools.lru_cache(maxsize=16)
def collision_model(robot: Robot) -> CollisionModel:
    """The optimizer's collision model of a robot, built once per :class:`Robot` object."""
    return read_only(build_collision_model(robot))  # cached: shared by every caller


@functools.lru_cache(maxsize=16)
def verification_model(robot: Robot) -> CollisionModel:
    """Verification's collision model of a robot (:func:`build_verification_model`), once."""
    return read_only(build_verification_model(robot, collision_model(robot)))
