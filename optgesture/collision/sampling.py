"""Link pairs in collision in nearly every random arm configuration (cached), for the optimizer.

As in MoveIt's setup assistant: a link pair whose convex hulls are in collision in at least
:data:`ALWAYS_FRACTION` of the samples is adjacent or overlapping by construction ("always");
a pair whose hulls never come closer than the margin plus :data:`NEVER_CLEARANCE` is "never"
close *in the samples*, which proves nothing: no pair is skipped for it (the Talos' grippers
never met in 2000 samples and touched in a gesture). Only the optimizer drops "always" pairs
(:mod:`optgesture.collision.model`); verification uses none of this.

The result is cached as JSON in the user's cache folder
(:func:`optgesture.cache.private_cache_dir`), keyed by a hash of the URDF and mesh files, the
geometry used, the locked joints, the arms, the settings and :data:`FORMAT`; the file holds the
full key and the SHA-256 of its pairs, and one that does not match them (or holds other pairs
or verdicts) is sampled again.
"""

from __future__ import annotations

import hashlib
import json
import logging
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from optgesture.atomic import write_atomic
from optgesture.cache import private_cache_dir
from optgesture.collision.distance import PairDistances

if TYPE_CHECKING:
    from optgesture.robot.model import Robot

log = logging.getLogger(__name__)

FORMAT = 3  # 2: body links decomposed into parts; 3: the pairs' checksum
SEED = 0
ALWAYS_FRACTION = 0.95
NEVER_CLEARANCE = 0.02  # [m] beyond the margin
BATCH = 250  # configurations per batch (bounds memory)


def settings(robot: Robot) -> dict[str, Any]:
    """The sampling settings of a robot (part of the cache key)."""
    cfg = robot.config.collision
    return {
        "samples": cfg.samples,
        "seed": SEED,
        "always_fraction": ALWAYS_FRACTION,
        "never_distance": cfg.margin + NEVER_CLEARANCE,
        "body_parts": cfg.body_parts,
        "capsules": cfg.capsules,
        "format": FORMAT,
    }


def cache_key(robot: Robot, kind: str, mesh_files: tuple[str, ...] = ()) -> str:
    """Hash of everything the sampled result depends on.

    That is the URDF's and the mesh files' bytes, the locked joints, the arms and the sampling
    settings.
    """
    h = hashlib.sha256(Path(robot.urdf_path).read_bytes())
    for f in sorted(set(mesh_files)):
        p = Path(f)
        if p.is_file():
            h.update(hashlib.sha256(p.read_bytes()).digest())
    meta = {
        "format": FORMAT,
        "geometry": kind,
        "locked": sorted(robot.config.locked.items()),
        "arms": [[ee.name, list(ee.joints)] for ee in robot.config.end_effectors],
        "settings": settings(robot),
    }
    h.update(json.dumps(meta, sort_keys=True).encode())
    return h.hexdigest()


def random_angles(robot: Robot, n: int, seed: int) -> np.ndarray:
    """(n, nv) uniform joint angles within the limits; continuous joints in [-pi, pi] [rad]."""
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return np.random.default_rng(seed).uniform(lo, hi, size=(n, robot.nv))


def sample_pairs(
    robot: Robot, dist: PairDistances, link_pairs: list[tuple[str, str]], columns: np.ndarray
) -> dict[tuple[str, str], dict[str, Any]]:
    """Collision fraction and closest hull distance of each link pair over random samples.

    Args:
        robot: the robot.
        dist: distance evaluator over the candidate geometry pairs.
        link_pairs: the candidate link pairs.
        columns: per geometry pair, the index of its link pair.

    Returns:
        Per link pair: ``collision_fraction``, ``min_distance`` [m] (a lower bound when above
        the never-distance), and the ``verdict`` ("always", "never" or "active").

    """
    s = settings(robot)
    n, cutoff = s["samples"], s["never_distance"]
    pairs = np.arange(len(columns))
    hits = np.zeros(len(link_pairs))
    closest = np.full(len(link_pairs), np.inf)
    angles = random_angles(robot, n, s["seed"])
    for start in range(0, n, BATCH):
        Q = robot.configurations(angles[start : start + BATCH])
        D, _, _ = dist.distances(Q, pairs, cutoff, "hull")
        per_link = np.full((len(Q), len(link_pairs)), np.inf)
        for c in range(len(link_pairs)):
            per_link[:, c] = D[:, columns == c].min(axis=1)
        hits += (per_link < 0.0).sum(axis=0)
        closest = np.minimum(closest, per_link.min(axis=0))
    out = {}
    for c, pair in enumerate(link_pairs):
        fraction = float(hits[c] / n)
        if fraction >= s["always_fraction"]:
            verdict = "always"
        elif closest[c] >= cutoff:
            verdict = "never"
        else:
            verdict = "active"
        out[pair] = {
            "collision_fraction": fraction,
            "min_distance": float(closest[c]),
            "verdict": verdict,
        }
    return out


def cached_sample_pairs(
    robot: Robot,
    dist: PairDistances,
    link_pairs: list[tuple[str, str]],
    columns: np.ndarray,
    kind: str,
) -> tuple[dict[tuple[str, str], dict[str, Any]], Path]:
    """:func:`sample_pairs`, read from the cache file when it holds this key.

    Returns:
        The per-pair results and the cache file's path.

    """
    meshes = tuple(g.meshPath for g in dist.geometry.meshes.geometryObjects if g.meshPath)
    key = cache_key(robot, kind, meshes)
    path = private_cache_dir("collision") / f"{robot.name}-{key[:24]}.json"
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        result = _checked(doc, key, link_pairs)
        if result is not None:
            log.debug("collision pairs of %s read from %s", robot.name, path)
            return result, path
        log.info("collision pair cache %s is stale or altered; sampling again", path)
    except FileNotFoundError:
        pass
    except (OSError, ValueError, KeyError, TypeError, IndexError, AttributeError) as exc:
        log.warning("unreadable collision pair cache %s (%s); sampling again", path, exc)
    result = sample_pairs(robot, dist, link_pairs, columns)
    pairs = [{"links": list(p), "stats": result[p]} for p in link_pairs]
    doc = {
        "format": FORMAT,
        "key": key,
        "robot": robot.name,
        "geometry": kind,
        "settings": settings(robot),
        "sha256": checksum(pairs),
        "pairs": pairs,
    }
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, json.dumps(doc, indent=1) + "\n")
    except OSError as exc:
        log.warning("cannot write the collision pair cache %s: %s", path, exc)
    return result, path


def checksum(pairs: list[dict[str, Any]]) -> str:
    """SHA-256 of a cache file's pairs (canonical JSON)."""
    return hashlib.sha256(json.dumps(pairs, sort_keys=True).encode()).hexdigest()


def _checked(
    doc: Any, key: str, link_pairs: list[tuple[str, str]]
) -> dict[tuple[str, str], dict[str, Any]] | None:
    """The cached result if ``doc`` is this key's, intact and complete, else None."""
    if doc.get("format") != FORMAT or doc.get("key") != key:
        return None
    if doc.get("sha256") != checksum(doc["pairs"]):
        return None
    result = {(p["links"][0], p["links"][1]): p["stats"] for p in doc["pairs"]}
    if set(result) != set(link_pairs) or len(result) != len(doc["pairs"]):
        return None
    for st in result.values():
        if st.get("verdict") not in ("always", "never", "active") or not all(
            isinstance(st.get(k), (int, float)) for k in ("collision_fraction", "min_distance")
        ):
            return None
    return result
