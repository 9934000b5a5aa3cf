"""The four salience factors, and the ranking as the context changes."""

import numpy as np
import pytest

from optgesture.errors import SpecError, UnknownNameError
from optgesture.front.catalog.catalog import load_catalog
from optgesture.front.salience import factors as f
from optgesture.front.salience.context import Context, context_from_file
from optgesture.front.salience.rank import rank
from optgesture.robot.model import load_robot

from .utils import DATA, write_yaml

EXTRA = DATA / "catalog" / "extra.yaml"


def test_interaction():
    assert f.interaction("form", 5, None) > f.interaction("outline", 5, None)
    assert f.interaction("form", None, "public") > f.interaction("outline", None, "public")
    assert f.interaction("outline", 1, "one_to_one") > f.interaction("form", 1, "one_to_one")
    assert f.interaction("form", None, None) == f.interaction("outline", None, None) == 1.0


def test_strategy():
    assert f.strategy(False, "form") == f.strategy(False, None) == f.strategy(True, None) == 1.0
    assert f.strategy(True, "use") == 1.0 and f.strategy(False, "use") == f.USE_FALLBACK
    assert f.strategy(True, "form") == f.FORM_FALLBACK


def test_form_vs_use(pr2):
    hammer = load_catalog().names["hammer"]
    assert _names(rank([hammer], pr2, Context(strategy="use")))[0] == ("hammer", "use")
    assert _names(rank([hammer], pr2, Context(strategy="form")))[0] == ("hammer", "form")


def test_speech_budget_caps_complexity():
    assert f.budget(0.0) == 1.0 and f.budget(1.0) == 6.0
    assert f.speech(0.9, None) == 1.0
    assert f.speech(0.1, 0.0) == 1.0  # within the cap of 1/6
    assert np.isclose(f.speech(0.5, 0.0), (1 / 6) / 0.5)
    assert f.speech(0.5, 1.0) == 1.0


def test_kinematic(pr2):
    ball = load_catalog().names["basketball"].representation("form").samples
    assert f.kinematic(ball, 0.24, pr2) == 1.0
    tiny = f.kinematic(ball, 0.02, pr2)  # drawn far bigger than it is
    assert 0.5 <= tiny < 0.6
    far = f.kinematic(ball + [2.0, 0, 0], 0.24, pr2)  # out of reach
    assert far == 0.0


def _names(choices):
    return [(c.entry.name, c.representation) for c in choices]


def test_public_vs_one_to_one(pr2):
    badge = load_catalog([EXTRA]).names["badge"]
    public = rank([badge], pr2, Context(viewers=6, setting="public"))
    close = rank([badge], pr2, Context(viewers=1, setting="one_to_one"))
    assert _names(public)[0] == ("badge", "form") and _names(close)[0] == ("badge", "outline")


def test_important_vs_incidental(pr2):
    cat = load_catalog()
    rings = cat.in_category("ring")  # donut (simple), hoop (more complex, 0.43)
    incidental = rank(rings, pr2, Context(importance=0.0))
    important = rank(rings, pr2, Context(importance=1.0))
    assert incidental[0].entry.name == "donut"
    assert important[0].entry.name == "hoop"


def test_pr2_vs_baxter():
    """The giant ring (0.9 m) is drawn at 0.58 m by the PR2 but at its full size by Baxter,
    whose arms reach further: Baxter picks it, the PR2 the bangle."""
    loops = load_catalog([EXTRA]).in_category("loop")
    ctx = Context(importance=0.0)
    assert rank(loops, load_robot("pr2"), ctx)[0].entry.name == "bangle"
    assert rank(loops, load_robot("baxter"), ctx)[0].entry.name == "giant ring"


def test_ties_are_seeded(pr2):
    balls = load_catalog().in_category("ball")
    firsts = {rank(balls, pr2, Context(seed=s))[0].entry.name for s in range(12)}
    assert firsts == {"basketball", "rugby ball"}  # equals, chosen at random by the seed
    assert _names(rank(balls, pr2, Context(seed=3))) == _names(rank(balls, pr2, Context(seed=3)))


def test_weights(pr2):
    rings = load_catalog().in_category("ring")
    only_kin = rank(rings, pr2, Context(importance=0.0, weights={"speech": 0.0}))
    assert only_kin[0].entry.name == "hoop"  # speech weighs nothing: the scale fit decides


@pytest.mark.parametrize(
    ("given", "mentions"),
    [
        ({"weights": {"speach": 0.0}}, ("factor 'speach'", "kinematic", "speech")),
        ({"setting": "stadium"}, ("setting 'stadium'", "one_to_one", "public")),
        ({"strategy": "mime"}, ("strategy 'mime'", "form", "use")),
    ],
)
def test_context_names_its_bad_names(given, mentions):
    # a misspelt factor used to weigh nothing silently (the others kept their weight 1)
    with pytest.raises(UnknownNameError) as exc:
        Context(**given)
    assert all(m in str(exc.value) for m in mentions), str(exc.value)


def test_context_weights_are_read_only():
    given = {"speech": 0.5}
    ctx = Context(weights=given)
    given["speech"] = 2.0  # the caller's dict is copied
    assert ctx.weight("speech") == 0.5 and ctx.weight("kinematic") == 1.0
    with pytest.raises(TypeError):
        ctx.weights["speech"] = 3.0  # type: ignore[index]


def test_scores_are_the_factors_and_the_total_their_weighted_mean(pr2):
    rings = load_catalog().in_category("ring")
    ctx = Context(importance=0.2, viewers=4, weights={"speech": 2.0, "strategy": 0.5})
    for c in rank(rings, pr2, ctx):
        rep = c.entry.representation(c.representation)
        by_hand = {
            "interaction": f.interaction(c.representation, 4, None),
            "strategy": 1.0,
            "speech": f.speech(rep.complexity, 0.2),
            "kinematic": f.kinematic(rep.samples, c.entry.spec.size, pr2),
        }
        assert c.scores.as_dict() == by_hand  # in the factors' order
        weights = {"interaction": 1.0, "strategy": 0.5, "speech": 2.0, "kinematic": 1.0}
        mean = sum(weights[k] * v for k, v in by_hand.items()) / 4.5
        assert c.total == pytest.approx(mean, abs=1e-12)
        assert c.scores.strongest() == max(by_hand, key=lambda k: by_hand[k])


def test_context_from_a_file(tmp_path):
    path = write_yaml(
        tmp_path, "viewers: 3\nsetting: public\nweights: {speech: 0.5}\nseed: 4\n", "ctx.yaml"
    )
    ctx = context_from_file(path)
    assert (ctx.viewers, ctx.setting, ctx.importance, ctx.seed) == (3, "public", None, 4)
    assert dict(ctx.weights) == {"speech": 0.5} and ctx.weight("kinematic") == 1.0
    bad = write_yaml(tmp_path, "importance: 2\n", "bad.yaml")
    with pytest.raises(SpecError) as exc:
        context_from_file(bad)
    assert (exc.value.source, exc.value.key) == (str(bad), "importance")
