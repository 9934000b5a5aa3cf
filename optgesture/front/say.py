"""The seed's modules in one call: utterance -> object -> ranked example -> gesture spec.

:func:`choose` runs the language front (:mod:`optgesture.front.language`) and the salience
ranking (:mod:`optgesture.front.salience`) over the catalog (:mod:`optgesture.front.catalog`);
:func:`gesture_spec` writes the chosen example as a gesture problem, which the caller solves
with :func:`optgesture.solve` (``optgesture say`` does). The choices are reported with every
candidate's factor scores.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import trimesh

from optgesture.front.catalog import Catalog, load_catalog
from optgesture.front.language import Resolution, resolve
from optgesture.front.salience import Choice, Context, rank
from optgesture.front.salience.factors import budget, traced_size
from optgesture.io.atomic import write_atomic
from optgesture.robot.model import Robot, load_robot

log = logging.getLogger(__name__)

POINTS = {"form": 24, "outline": 16}
AUDIENCE_DISTANCE = 2.0  # [m] in front of the gesture space, for several viewers
SEAT = 0.6  # [m] between viewers in that row


@dataclass(frozen=True)
class Decision:
    """What :func:`choose` decided.

    Attributes:
        resolution: the noun, category, and named object if any.
        ranking: every candidate, best first.
        chosen: the first of the ranking.

    """

    resolution: Resolution
    ranking: tuple[Choice, ...]

    @property
    def chosen(self) -> Choice:
        """The best candidate."""
        return self.ranking[0]

    def report(self) -> dict[str, Any]:
        """Every choice, JSON-ready: nouns, category, candidates with their scores, why."""
        r = self.resolution
        c = self.chosen
        best = max(c.scores, key=lambda f: c.scores[f])
        return {
            "utterance": r.utterance,
            "nouns": [
                {
                    "words": list(p.words),
                    "head": p.head,
                    "plural": p.plural,
                    "count": p.count,
                    "presented": p.presented,
                }
                for p in r.phrases
            ],
            "noun": r.word,
            "keyword": r.keyword,
            "category": r.category,
            "matched_by": r.how,
            "named_object": r.named.name if r.named else None,
            "candidates": [
                {
                    "object": x.entry.name,
                    "representation": x.representation,
                    "scores": dict(x.scores),
                    "total": x.total,
                }
                for x in self.ranking
            ],
            "chosen": {
                "object": c.entry.name,
                "representation": c.representation,
                "total": c.total,
            },
            "why": (
                f"'{r.word}' names the {r.category} category ({r.how}); "
                + (f"the utterance names {r.named.name} itself; " if r.named else "")
                + f"{c.entry.name} ({c.representation}) scores {c.total:.3f}, best of "
                f"{len(self.ranking)} candidates (its strongest factor: {best} "
                f"{c.scores[best]:.2f})"
            ),
        }


def choose(
    utterance: str,
    robot: Robot | str = "pr2",
    context: Context | None = None,
    catalogs: list[str | Path] | tuple = (),
    noun: str | None = None,
    catalog: Catalog | None = None,
) -> Decision:
    """The object to gesture for an utterance (no solve).

    Raises:
        LanguageError: nothing in the utterance can be gestured (the message says why).
        CatalogError: a catalog file is malformed.

    """
    cat = catalog if catalog is not None else load_catalog(list(catalogs))
    rob = robot if isinstance(robot, Robot) else load_robot(robot)
    res = resolve(utterance, cat, noun)
    candidates = [res.named] if res.named is not None else cat.in_category(res.category)
    ranking = rank(candidates, rob, context or Context())
    log.info("'%s' -> %s -> %s", utterance, res.category, ranking[0].entry.name)
    return Decision(res, tuple(ranking))


def gesture_spec(
    decision: Decision, robot: Robot, context: Context | None = None, folder: Path | None = None
) -> dict:
    """The gesture problem (a spec dict) for the chosen example.

    Args:
        decision: what :func:`choose` decided.
        robot: the robot.
        context: the context (its importance sets the stroke budget).
        folder: where a 2D outline's slab mesh is written (``<name>.obj``); needed for
            outlines (default: the current folder).

    """
    c = decision.chosen
    e = c.entry
    ctx = context or Context()
    spec: dict[str, Any] = {
        "name": f"say_{e.name.replace(' ', '_')}",
        "robot": str(robot.config_path),
        "object": {"size": traced_size(e.spec.size, robot)},
        "sampling": {"n": POINTS.get(c.representation, 24)},  # depiction.technique: auto
        "timing": {
            "utterance": decision.resolution.utterance,
            "keyword": decision.resolution.keyword,
            "stroke_budget": budget(0.5 if ctx.importance is None else ctx.importance),
        },
    }
    if ctx.viewers is not None and ctx.viewers > 1:  # an audience: a row of seats in front
        centre = list(robot.config.gesture_space.centre)
        spec["audience"] = {
            "area": {
                "centre": [centre[0] + AUDIENCE_DISTANCE, centre[1], centre[2]],
                "size": [0.0, SEAT * (ctx.viewers - 1)],
                "n": [1, min(ctx.viewers, 16)],
            }
        }
    if c.representation == "use":
        kf = [list(map(list, k)) for k in e.spec.use.keyframes] * e.spec.use.repeat
        spec["object"] = {"keyframes": kf}
        spec["sampling"] = {"mode": "surface", "n": len(kf) * robot.n_effectors}
        spec["optimization"] = {"orientation": "none"}  # a hand's path, no surface to face
        return spec
    if c.representation == "outline":
        path = Path(folder or ".") / f"{e.name.replace(' ', '_')}_outline.obj"
        write_atomic(path, trimesh.exchange.obj.export_obj(e.meshes["outline"]))
        spec["object"].update(mesh=str(path.resolve()), rotation_deg=[0, 0, 0])
    elif e.spec.form.primitive is not None:
        spec["object"].update(primitive=e.spec.form.primitive, params=dict(e.spec.form.params))
    else:
        spec["object"]["mesh"] = str(e.file(e.spec.form.mesh))
    return spec
