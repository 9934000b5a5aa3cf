from __future__ import annotations

import itertools

import numpy as np
import pytest

from optgesture.errors import UnknownNameError
from optgesture.goals import (
    GoalError,
    GoalSet,
    build_goalset,
    group_tuples,
    order_tuples,
    path_length,
)
from optgesture.shapes.samples import Samples

LEFT_RIGHT = np.array([1.0, -1.0])


def _plane(tilt: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    normal = np.array([np.sin(tilt), np.cos(tilt), 0.0])
    return np.array([0.6, 0.05, 0.9]), normal


def _mirror(points: np.ndarray, p0: np.ndarray, normal: np.ndarray) -> np.ndarray:
    return points - 2.0 * ((points - p0) @ normal)[:, None] * normal


def _symmetric_sphere(half: int, seed: int, tilt: float) -> tuple[np.ndarray, np.ndarray]:
    """Points on a sphere centred on the plane, each with its mirror image, shuffled."""
    rng = np.random.default_rng(seed)
    p0, normal = _plane(tilt)
    v = rng.normal(size=(4 * half, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    v = v[v @ normal > 0.05][:half]
    left = p0 + 0.25 * v
    points = np.vstack([left, _mirror(left, p0, normal)])
    perm = rng.permutation(len(points))
    return points[perm], perm


def _signed(points: np.ndarray, tilt: float = 0.0) -> np.ndarray:
    p0, normal = _plane(tilt)
    return (points - p0) @ normal


@pytest.mark.parametrize("method", ["auto", "mirror"])
@pytest.mark.parametrize("tilt", [0.0, 0.4])
def test_mirror_symmetric_set_gives_exact_mirror_pairs(method: str, tilt: float) -> None:
    points, _ = _symmetric_sphere(20, seed=1, tilt=tilt)
    p0, normal = _plane(tilt)
    tuples = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method=method)
    assert tuples.shape == (20, 2)
    assert sorted(tuples.ravel().tolist()) == list(range(40))
    assert np.all(_signed(points[tuples[:, 0]], tilt) > 0)  # left effector: positive side
    assert np.all(_signed(points[tuples[:, 1]], tilt) < 0)
    mirrored = _mirror(points[tuples[:, 1]], p0, normal)
    np.testing.assert_allclose(points[tuples[:, 0]], mirrored, atol=1e-12)


def test_separated_keeps_mirror_pairs_that_are_apart_and_swaps_the_close_ones() -> None:
    points, _ = _symmetric_sphere(16, seed=4, tilt=0.0)
    p0, normal = _plane(0.0)
    mirror = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="mirror")
    gap = lambda t: np.linalg.norm(points[t[:, 0]] - points[t[:, 1]], axis=1)  # noqa: E731
    # far apart already: the same pairs as mirroring
    low = 0.5 * float(gap(mirror).min())
    same = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="separated", separation=low)
    assert same.tolist() == mirror.tolist()
    need = float(np.quantile(gap(mirror), 0.5))  # half of the mirror pairs are too close
    sep = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="separated", separation=need)
    assert np.all(_signed(points[sep[:, 0]]) >= 0) and np.all(_signed(points[sep[:, 1]]) <= 0)
    assert sorted(sep.ravel().tolist()) == list(range(len(points)))  # each point once
    short = lambda t: np.maximum(0, need - gap(t)).sum()  # noqa: E731
    assert short(sep) < 0.2 * short(mirror)
    assert (gap(sep) >= need - 1e-9).sum() > (gap(mirror) >= need - 1e-9).sum()


def test_auto_separates_only_when_most_mirror_pairs_are_too_close() -> None:
    points, _ = _symmetric_sphere(16, seed=4, tilt=0.0)
    p0, normal = _plane(0.0)
    mirror = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="mirror")
    gaps = np.sort(np.linalg.norm(points[mirror[:, 0]] - points[mirror[:, 1]], axis=1))
    few = 0.5 * (gaps[4] + gaps[5])  # 5 of 16 pairs short: stays mirror
    auto = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="auto", separation=few)
    assert auto.tolist() == mirror.tolist()
    most = 0.5 * (gaps[11] + gaps[12])  # 12 of 16 short: separated
    auto = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="auto", separation=most)
    sep = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="separated", separation=most)
    assert auto.tolist() == sep.tolist() != mirror.tolist()


def test_effector_sides_choose_columns() -> None:
    points, _ = _symmetric_sphere(10, seed=2, tilt=0.0)
    p0, normal = _plane()
    left_first = group_tuples(points, 2, [1.0, -1.0], p0, normal)
    right_first = group_tuples(points, 2, [-1.0, 1.0], p0, normal)
    assert np.all(_signed(points[right_first[:, 1]]) > 0)
    assert {tuple(t) for t in left_first} == {tuple(t[::-1]) for t in right_first}


def _asymmetric_set() -> np.ndarray:
    rng = np.random.default_rng(3)
    left = rng.uniform([0.3, 0.1, 0.5], [0.9, 0.6, 1.3], size=(12, 3))
    right = rng.uniform([0.5, -0.15, 0.9], [0.7, 0.0, 1.0], size=(12, 3))
    return np.vstack([left, right])


def test_auto_picks_nearest_for_asymmetric_set() -> None:
    points = _asymmetric_set()
    p0, normal = np.zeros(3), np.array([0.0, 1.0, 0.0])
    auto = group_tuples(points, 2, LEFT_RIGHT, p0, normal)
    nearest = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="nearest")
    mirror = group_tuples(points, 2, LEFT_RIGHT, p0, normal, method="mirror")
    assert not np.array_equal(nearest, mirror)  # the choice matters here
    np.testing.assert_array_equal(auto, nearest)
    assert np.all(points[auto[:, 0], 1] > 0) and np.all(points[auto[:, 1], 1] <= 0)
    # A large tolerance makes the same set count as symmetric.
    np.testing.assert_array_equal(
        group_tuples(points, 2, LEFT_RIGHT, p0, normal, mirror_tol=10.0), mirror
    )


def test_points_on_plane_split_deterministically_by_index() -> None:
    points = np.array([[0.0, 0.0, z] for z in (0.1, 0.2, 0.3, 0.4)])
    tuples = group_tuples(points, 2, LEFT_RIGHT, np.zeros(3), [0.0, 1.0, 0.0], method="nearest")
    assert set(tuples[:, 0]) == {0, 1}
    np.testing.assert_array_equal(
        tuples, group_tuples(points, 2, LEFT_RIGHT, np.zeros(3), [0, 1, 0])
    )


def test_one_and_three_effectors() -> None:
    points = np.random.default_rng(4).normal(size=(9, 3))
    np.testing.assert_array_equal(
        group_tuples(points, 1, [0.0], np.zeros(3), [0, 1, 0]), np.arange(9)[:, None]
    )
    sides = np.array([0.0, 1.0, -1.0])  # middle, left, right
    tuples = group_tuples(points, 3, sides, np.zeros(3), [0.0, 1.0, 0.0])
    assert tuples.shape == (3, 3) and sorted(tuples.ravel().tolist()) == list(range(9))
    y = points[:, 1]
    assert y[tuples[:, 1]].min() >= y[tuples[:, 0]].max()  # left slab above middle slab
    assert y[tuples[:, 0]].min() >= y[tuples[:, 2]].max()


@pytest.mark.parametrize(
    ("count", "n", "hint"), [(31, 2, "N=30 or N=32"), (7, 3, "N=6"), (1, 2, "N=2"), (11, 4, "N=12")]
)
def test_count_not_multiple_of_n(count: int, n: int, hint: str) -> None:
    points = np.random.default_rng(5).normal(size=(count, 3))
    with pytest.raises(GoalError, match=f"multiple of n={n}; use {hint}$"):
        group_tuples(points, n, np.arange(n, dtype=float), np.zeros(3), [0.0, 1.0, 0.0])


def test_grouping_errors() -> None:
    points = np.zeros((4, 3))
    with pytest.raises(UnknownNameError, match="auto, mirror, nearest"):
        group_tuples(points, 2, LEFT_RIGHT, np.zeros(3), [0, 1, 0], method="closest")
    with pytest.raises(GoalError, match="distinct"):
        group_tuples(points, 2, [1.0, 1.0], np.zeros(3), [0, 1, 0])
    with pytest.raises(GoalError, match="sagittal_normal"):
        group_tuples(points, 2, LEFT_RIGHT, np.zeros(3), [0, 0, 0])
    with pytest.raises(GoalError, match="2 effectors"):
        group_tuples(np.zeros((6, 3)), 3, [0, 1, 2], np.zeros(3), [0, 1, 0], method="mirror")


# --- ordering ---------------------------------------------------------------------------


def _distances(positions: np.ndarray) -> np.ndarray:
    diff = positions[:, None] - positions[None, :]
    return np.linalg.norm(diff, axis=-1).sum(axis=-1)


def _greedy_nn(positions: np.ndarray, start: int) -> float:
    d = _distances(positions)
    order, left = [start], set(range(len(positions))) - {start}
    while left:
        nxt = min(left, key=lambda j: (d[order[-1], j], j))
        order.append(nxt)
        left.remove(nxt)
    return path_length(positions, order)


def _brute_force(positions: np.ndarray) -> float:
    d = _distances(positions)
    perms = np.array(list(itertools.permutations(range(len(positions)))))
    return float(d[perms[:, :-1], perms[:, 1:]].sum(axis=1).min())


def test_order_matches_brute_force_and_beats_nearest_neighbour() -> None:
    rng = np.random.default_rng(6)
    ratios = []
    for _ in range(30):
        positions = rng.uniform(-0.5, 0.5, size=(7, 2, 3))
        order = order_tuples(positions)
        assert sorted(order.tolist()) == list(range(7))
        length = path_length(positions, order)
        nn = min(_greedy_nn(positions, s) for s in range(7))
        assert length <= nn + 1e-12
        ratios.append(length / _brute_force(positions))
    ratios = np.array(ratios)
    assert ratios.min() >= 1.0 - 1e-12
    assert ratios.mean() <= 1.05
    assert np.mean(ratios < 1.0 + 1e-9) >= 0.8  # optimal most of the time


def test_order_larger_instances_valid_and_not_worse_than_nn() -> None:
    rng = np.random.default_rng(7)
    for m in (12, 40):
        positions = rng.uniform(-0.5, 0.5, size=(m, 2, 3))
        order = order_tuples(positions)
        assert sorted(order.tolist()) == list(range(m))
        nn = min(_greedy_nn(positions, s) for s in range(m))
        assert path_length(positions, order) <= nn + 1e-12
        np.testing.assert_array_equal(order, order_tuples(positions.copy()))  # deterministic


def test_order_with_fixed_start() -> None:
    rng = np.random.default_rng(8)
    positions = rng.uniform(-0.5, 0.5, size=(15, 2, 3))
    order = order_tuples(positions, start=4)
    assert order[0] == 4 and sorted(order.tolist()) == list(range(15))
    assert path_length(positions, order) <= _greedy_nn(positions, 4) + 1e-12
    with pytest.raises(GoalError, match="out of range"):
        order_tuples(positions, start=15)


def test_collinear_tuples_are_ordered_along_the_line() -> None:
    x = np.array([0.5, 0.1, 0.9, 0.3, 0.7, 0.2])
    positions = np.stack(
        [np.c_[x, np.full(6, 0.2), np.zeros(6)], np.c_[x, -np.full(6, 0.2), np.zeros(6)]], 1
    )
    order = order_tuples(positions)
    assert list(order) in (np.argsort(x).tolist(), np.argsort(-x).tolist())
    assert path_length(positions, order) == pytest.approx(2 * 0.8)


def test_order_small_cases() -> None:
    assert order_tuples(np.zeros((0, 2, 3))).tolist() == []
    assert order_tuples(np.zeros((1, 2, 3))).tolist() == [0]
    assert order_tuples(np.zeros((2, 2, 3)), start=1).tolist() == [1, 0]


# --- build_goalset ----------------------------------------------------------------------


def _samples() -> Samples:
    points, _ = _symmetric_sphere(8, seed=9, tilt=0.0)
    p0, _ = _plane()
    normals = (points - p0) / np.linalg.norm(points - p0, axis=1, keepdims=True)
    return Samples(points=points - p0, normals=normals, mode="surface")


def _build(**kwargs: object) -> GoalSet:
    T = np.eye(4)
    T[:3, 3] = _plane()[0]
    args: dict[str, object] = dict(
        samples=_samples(),
        T_world_object=T,
        approach_axis=[1.0, 0.0, 0.0],
        n_effectors=2,
        effector_sides=LEFT_RIGHT,
        sagittal_point=_plane()[0],
        sagittal_normal=[0.0, 1.0, 0.0],
    )
    args.update(kwargs)
    return build_goalset(**args)  # type: ignore[arg-type]


def test_build_goalset_auto() -> None:
    axes = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    goals = _build(approach_axis=axes)
    samples = _samples()
    assert goals.n_tuples == 8 and goals.n_effectors == 2
    assert sorted(goals.indices.ravel().tolist()) == list(range(16))
    np.testing.assert_allclose(goals.positions, samples.points[goals.indices] + _plane()[0])
    np.testing.assert_allclose(goals.normals, samples.normals[goals.indices], atol=1e-15)
    for e in range(2):
        np.testing.assert_allclose(
            goals.rotations[:, e] @ axes[e], -goals.normals[:, e], atol=1e-12
        )
    assert np.all(goals.positions[:, 0, 1] > goals.positions[:, 1, 1])
    ungrouped = group_tuples(samples.points, 2, LEFT_RIGHT, np.zeros(3), [0, 1, 0])
    assert (
        path_length(goals.positions, np.arange(8))
        <= path_length(samples.points[ungrouped], np.arange(8)) + 1e-12
    )


def test_build_goalset_manual_tuples_and_order() -> None:
    goals = _build(manual_tuples=[[0, 1], [5, 2], [3, 7]], order=[2, 0, 1])
    np.testing.assert_array_equal(goals.indices, [[3, 7], [0, 1], [5, 2]])
    goals = _build(manual_tuples=[[0, 1], [5, 2], [3, 7]])
    assert sorted(map(tuple, goals.indices.tolist())) == [(0, 1), (3, 7), (5, 2)]


@pytest.mark.parametrize(
    ("manual", "message"),
    [
        ([[0, 1], [2, 1]], "manual tuple 1: sample 1 already used in tuple 0"),
        ([[3, 3]], "manual tuple 0: sample 3 already used in tuple 0"),
        ([[0, 1], [2, 16]], r"manual tuple 1: sample index 16 out of range \[0, 16\)"),
        ([[0, 1], [2, -1]], "manual tuple 1: sample index -1 out of range"),
        ([[0, 1], [2, 3, 4]], "manual tuple 1 has 3 indices, expected n=2"),
        ([[0, 1.5]], "manual tuple 0: sample index 1.5 is not an integer"),
        ([[0, 1], 2], "manual tuple 1 must be a list"),
        ([], "manual_tuples is empty"),
    ],
)
def test_bad_manual_tuples(manual: list, message: str) -> None:
    with pytest.raises(GoalError, match=message):
        _build(manual_tuples=manual)


@pytest.mark.parametrize(
    ("order", "message"),
    [
        ([0, 1, 1], r"permutation of range\(3\): missing \[2\], duplicated \[1\]"),
        ([0, 1], r"missing \[2\]"),
        ([0, 1, 2, 5], r"out of range \[5\]"),
        ([0, 1, "2"], "integers"),
        ("shortest", "'auto' or a list"),
    ],
)
def test_bad_order(order: object, message: str) -> None:
    with pytest.raises(GoalError, match=message):
        _build(manual_tuples=[[0, 1], [2, 3], [4, 5]], order=order)


def test_bad_approach_axis_shape() -> None:
    with pytest.raises(GoalError, match="approach_axis"):
        _build(approach_axis=np.ones((3, 3)))


@pytest.mark.parametrize(
    ("manual", "order", "count", "argument"),
    [
        ([[0, 1], [1, 2]], "auto", 4, "manual_tuples"),  # a sample used twice
        ([[0, 1], [2, 9]], "auto", 4, "manual_tuples"),  # out of range
        (None, [0, 0], 4, "order"),  # not a permutation
        (None, "random", 4, "order"),
        (None, "auto", 5, "points"),  # 5 points, 2 hands
    ],
)
def test_a_goal_error_names_the_argument_at_fault(manual, order, count, argument) -> None:
    """The pipeline maps the argument to the YAML key; it never reads the message."""
    from optgesture.goals import GoalError, build_goalset

    rng = np.random.default_rng(0)
    points = rng.normal(size=(count, 3))
    samples = Samples(points, points / np.linalg.norm(points, axis=1, keepdims=True), "surface")
    with pytest.raises(GoalError) as exc:
        build_goalset(
            samples,
            np.eye(4),
            (0.0, 0.0, 1.0),
            2,
            (1.0, -1.0),
            (0, 0, 0),
            (0, 1, 0),
            manual_tuples=manual,
            order=order,
        )
    assert exc.value.argument == argument, str(exc.value)
