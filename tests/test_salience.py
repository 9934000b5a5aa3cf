"""The four salience factors, and the ranking as the context changes."""

import numpy as np

from optgesture.catalog import load_catalog
from optgesture.robot.model import load_robot
from optgesture.salience import Context, rank
from optgesture.salience import factors as f

from .utils import DATA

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
    ball = load_catalog().names["basketball"]
    assert f.kinematic(ball.samples["form"], 0.24, pr2) == 1.0
    tiny = f.kinematic(ball.samples["form"], 0.02, pr2)  # drawn far bigger than it is
    assert 0.5 <= tiny < 0.6
    far = f.kinematic(ball.samples["form"] + [2.0, 0, 0], 0.24, pr2)  # out of reach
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
