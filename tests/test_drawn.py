"""Which part of each hand's path draws, and the reading of the drawn pieces only."""

from __future__ import annotations

import numpy as np
import pytest

from optgesture.legibility.drawn import drawn_mask, drawn_pieces
from optgesture.legibility.reading import reading_metrics
from tests.test_reading import CENTRE, _audience, _ball_parts, _front_circle


def test_a_hand_draws_between_two_targets_it_draws_at():
    target_times = np.array([0.0, 1.0, 2.0, 3.0])
    drawing = np.array([[True, False], [True, False], [False, True], [False, True]])
    times = np.linspace(0.0, 3.0, 31)
    mask = drawn_mask(times, target_times, drawing)
    assert mask[:, 0].tolist() == (times <= 1.0 + 1e-9).tolist()  # to its last drawn target
    assert mask[:, 1].tolist() == (times >= 2.0 - 1e-9).tolist()  # from its first
    everywhere = drawn_mask(times, target_times, np.ones((4, 2), bool))
    assert everywhere.all()


def test_pieces_are_the_runs_of_drawn_samples():
    path = np.arange(10.0)[:, None]
    mask = np.array([1, 1, 1, 0, 0, 1, 0, 1, 1, 1], bool)
    pieces = drawn_pieces(path, mask)
    assert [p.ravel().tolist() for p in pieces] == [[0, 1, 2], [7, 8, 9]]  # one sample: none


def test_a_hand_holding_still_beside_the_object_is_not_read(tmp_path):
    """The front circle drawn by one hand after the other, each holding 0.1 m beside the ball
    while the other draws: read whole, the holds and the ways to them count as drawn (off the
    outline); read by the targets' drawing flags, the reading is the circle's."""
    obj, c = _ball_parts(tmp_path)
    circle = _front_circle(100)  # (100, 2, 3): each hand's half
    hold = [CENTRE + [0, 0.3, 0], CENTRE - [0, 0.3, 0]]
    first = np.stack([circle[:, 0], np.tile(hold[1], (100, 1))], axis=1)
    second = np.stack([np.tile(hold[0], (100, 1)), circle[:, 1]], axis=1)
    hands = np.concatenate([first, second])  # (200, 2, 3)
    times = np.arange(200.0)
    target_times = np.array([0.0, 99.0, 100.0, 199.0])
    drawing = np.array([[True, False], [True, False], [False, True], [False, True]])
    mask = drawn_mask(times, target_times, drawing)
    audience = _audience(weights=(1.0, 1e-6))
    whole = reading_metrics(audience, hands, obj.mesh, obj.T_base_object, c)
    read = reading_metrics(audience, hands, obj.mesh, obj.T_base_object, c, mask)
    assert whole["boundary_precision_viewer_0"] < 0.9  # the holds and the ways to them
    assert read["boundary_f_viewer_0"] > 0.98
    assert read["stroke_length_ratio_viewer_0"] == pytest.approx(1.0, abs=0.02)
