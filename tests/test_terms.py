"""The contract of the NLP's terms: a cost term is a weighted mean; the shared context."""

import casadi as ca
import numpy as np
import pytest

from optgesture.nlp.structure import WEIGHT_NAMES
from optgesture.nlp.terms import CostTerm

from .utils import nlp_context


def test_a_cost_term_is_a_weighted_mean():
    w, v = ca.SX.sym("w", 2), ca.SX.sym("v", 2)
    term = CostTerm("t", (w[0], w[1]), (v[0], v[1]), 4)
    f = ca.Function("f", [w, v], [term.expression()])
    assert float(f([2.0, 3.0], [5.0, 7.0])) == (2 * 5 + 3 * 7) / 4
    no_count = CostTerm("t", (w[0],), (v[0],))
    assert float(ca.Function("g", [w, v], [no_count.expression()])([2, 0], [5, 0])) == 10.0


def test_the_context_hands_are_pinocchios(pr2):
    ctx, _, _ = nlp_context(pr2, knots=2, tuples=(0, 1))
    assert ctx.angles.shape == (pr2.nv, 2) and ctx.mid_hands == []
    a = pr2.clip(pr2.rest + 0.2)
    hands = ca.Function("h", [ctx.angles[:, 0]], ctx.knot_hands[0])(a)
    for e, T in enumerate(pr2.frame_poses(a)):
        assert np.allclose(np.asarray(hands[2 * e]).ravel(), T.translation, atol=1e-12)
        assert np.allclose(np.asarray(hands[2 * e + 1]), T.rotation, atol=1e-12)


def test_mid_knot_hands_only_where_a_term_needs_them(pr2):
    ctx, _, _ = nlp_context(pr2, knots=3, midpoints=True)
    assert len(ctx.mid_hands) == 2
    ctx, _, _ = nlp_context(pr2, knots=3, image_plane=True, image_chords=True)
    assert len(ctx.mid_hands) == 2


@pytest.mark.parametrize("name", WEIGHT_NAMES)
def test_a_weight_by_name(pr2, name):
    ctx, layout, P = nlp_context(pr2)
    weights = np.arange(1.0, 6.0)
    p = np.zeros(layout.size)
    p[layout.slice("weights")] = weights
    got = float(ca.Function("w", [P], [ctx.weight(name)])(p))
    assert got == weights[WEIGHT_NAMES.index(name)]
