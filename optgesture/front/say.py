"""The seed's modules in one call: utterance -> object -> ranked example -> gesture spec.

:func:`choose` runs the language front (:mod:`optgesture.front.language`) and the salience
ranking (:mod:`optgesture.front.salience`) over the catalog (:mod:`optgesture.front.catalog`);
:func:`gesture_spec` writes the chosen example as a gesture problem, which the caller solves
with :func:`optgesture.solve` (``optgesture say`` does). The choices are reported with every
candidate's factor scores.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import trimesh

from optgesture.atomic import write_atomic
from optgesture.front.catalog.catalog import Catalog, load_catalog
from optgesture.front.catalog.entry import Entry
from optgesture.front.language.nouns import NounPhrase
from optgesture.front.language.resolve import Resolution, resolve
from optgesture.front.salience.context import Context
from optgesture.front.salience.factors import budget, traced_size
from optgesture.front.salience.rank import Choice, rank
from optgesture.robot.model import Robot, load_robot

log = logging.getLogger(__name__)

POINTS = {"form": 24, "outline": 16}  # goal points sampled per shape representation
AUDIENCE_DISTANCE = 2.0  # [m] in front of the gesture space, for several viewers
SEAT = 0.6  # [m] between viewers in that row
MAX_SEATS = 16  # the audience's row holds at most this many viewpoints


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
        return {
            "utterance": r.utterance,
            "nouns": [_noun(p) for p in r.phrases],
            "noun": r.word,
            "keyword": r.keyword,
            "category": r.category,
            "matched_by": r.how,
            "named_object": r.named.name if r.named else None,
            "candidates": [_candidate(x) for x in self.ranking],
            "chosen": {
                "object": c.entry.name,
                "representation": c.representation,
                "total": c.total,
            },
            "why": self.why(),
        }

    def why(self) -> str:
        """One sentence: the noun's category, and why the chosen example is the best."""
        r = self.resolution
        c = self.chosen
        best = c.scores.strongest()
        return (
            f"'{r.word}' names the {r.category} category ({r.how}); "
            + (f"the utterance names {r.named.name} itself; " if r.named else "")
            + f"{c.entry.name} ({c.representation}) scores {c.total:.3f}, best of "
            f"{len(self.ranking)} candidates (its strongest factor: {best} "
            f"{c.scores.of(best):.2f})"
        )


def _noun(p: NounPhrase) -> dict[str, Any]:
    return {
        "words": list(p.words),
        "head": p.head,
        "plural": p.plural,
        "count": p.count,
        "presented": p.presented,
    }


def _candidate(x: Choice) -> dict[str, Any]:
    return {
        "object": x.entry.name,
        "representation": x.representation,
        "scores": x.scores.as_dict(),
        "total": x.total,
    }


def choose(
    utterance: str,
    robot: Robot | str = "pr2",
    context: Context | None = None,
    catalogs: Sequence[str | Path] = (),
    noun: str | None = None,
    catalog: Catalog | None = None,
) -> Decision:
    """The object to gesture for an utterance (no solve).

    Args:
        utterance: what the robot will say.
        robot: the robot, or its name or config file.
        context: what is known of the situation (default: nothing).
        catalogs: user catalog files merged after the bundled one (when ``catalog`` is None).
        noun: the noun to gesture, when the caller knows it (it must be spoken).
        catalog: a catalog already loaded (then ``catalogs`` is not read).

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
) -> dict[str, Any]:
    """The gesture problem (a spec dict, as :func:`optgesture.solve` takes) for the chosen example.

    Args:
        decision: what :func:`choose` decided.
        robot: the robot.
        context: the context (its importance sets the stroke budget, several viewers an
            audience).
        folder: where a 2D outline's slab mesh is written (``<name>_outline.obj``); needed for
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
        spec["audience"] = _audience(robot, ctx.viewers)
    if c.representation == "use":
        spec.update(_use_gesture(e, robot))
    elif c.representation == "outline":
        path = Path(folder or ".") / f"{e.name.replace(' ', '_')}_outline.obj"
        slab = e.representation("outline").mesh  # an outline always has its slab
        obj = trimesh.exchange.obj.export_obj(slab)  # type: ignore[no-untyped-call]
        write_atomic(path, obj)
        spec["object"].update(mesh=str(path.resolve()), rotation_deg=[0, 0, 0])
    else:
        spec["object"].update(_form(e))
    return spec


def _audience(robot: Robot, viewers: int) -> dict[str, Any]:
    """A row of seats :data:`AUDIENCE_DISTANCE` in front of the gesture space (its spec)."""
    centre = list(robot.config.gesture_space.centre)
    return {
        "area": {
            "centre": [centre[0] + AUDIENCE_DISTANCE, centre[1], centre[2]],
            "size": [0.0, SEAT * (viewers - 1)],
            "n": [1, min(viewers, MAX_SEATS)],
        }
    }


def _use_gesture(e: Entry, robot: Robot) -> dict[str, Any]:
    """The spec keys of a use gesture: its keyframes as goals, no orientation to hold."""
    use = e.spec.use
    assert use is not None  # a "use" representation comes from its use gesture
    kf = [list(map(list, k)) for k in use.keyframes] * use.repeat
    return {
        "object": {"keyframes": kf},
        "sampling": {"mode": "surface", "n": len(kf) * robot.n_effectors},
        "optimization": {"orientation": "none"},  # a hand's path, no surface to face
    }


def _form(e: Entry) -> dict[str, Any]:
    """The object keys of a 3D form: its primitive and ratios, or its mesh file."""
    form = e.spec.form
    assert form is not None  # a "form" representation comes from its form
    if form.primitive is not None:
        return {"primitive": form.primitive, "params": dict(form.params)}
    assert form.mesh is not None  # the schema asks for one of the two
    return {"mesh": str(e.file(form.mesh))}
