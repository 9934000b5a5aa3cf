"""Typed solve statistics: frozen, and flattened to the trajectory file's keys in order."""

import dataclasses

import pytest

from optgesture.nlp.stats import ArmSolve, Attempt, Avoidance, SolveStats

BASE = [
    "status",
    "success",
    "iterations",
    "solve_time",
    "build_time",
    "solver_built",
    "jit",
    "jit_cached",
    "objective",
    "warm_start",
    "midpoints",
    "warm_start_time",
    "knots",
    "phase_knots",
]


def one_solve(**changes):
    stats = SolveStats(
        "Solve_Succeeded", True, 40, 0.25, 1.5, True, False, False, 0.1, "ik", False, 0.0, 8, 3
    )
    return dataclasses.replace(stats, **changes)


def attempt(iterations, solve_time, failed=()):
    return Attempt(0.02, 0.05, 0.01, False, iterations, "ik", solve_time, failed)


@pytest.fixture
def everything():
    return one_solve(
        avoidance=Avoidance(2, "", -0.001, 0.009, 0.125, 30),
        sequential=(ArmSolve("left", 10, 0.5), ArmSolve("right", 30, 0.25)),
        corner_stops_dropped=True,
        attempts=(attempt(20, 0.5, ("effector_distance",)), attempt(40, 0.25)),
        discarded_iterations=7,
        discarded_solve_time=0.0625,
    )


def test_one_solve_has_the_files_fourteen_keys():
    assert list(one_solve().to_dict()) == BASE


def test_every_part_in_the_files_order(everything):
    d = everything.to_dict()
    assert list(d) == BASE + [
        "collision_iterations",
        "collision_failure",
        "sight_min_clearance_m",
        "collision_min_distance_m",
        "collision_solve_time",
        "collision_solve_iterations",
        "planner",
        "sequential",
        "corner_stops_dropped",
        "attempts",
        "total_iterations",
        "total_solve_time",
        "discarded_iterations",
        "discarded_solve_time",
    ]
    assert d["planner"] == "sequential"
    assert d["sequential"][1] == {"effector": "right", "iterations": 30, "solve_time": 0.25}
    assert list(d["attempts"][0]) == [
        "separation_margin",
        "limit_margin",
        "collision_distance",
        "midpoints",
        "iterations",
        "warm_start",
        "solve_time",
        "failed",
    ]
    assert d["attempts"][0]["failed"] == ["effector_distance"]
    assert d["total_iterations"] == 60 and d["total_solve_time"] == 0.75


def test_totals_are_the_solves_own_before_attempts_are_recorded():
    st = one_solve()
    assert (st.total_iterations, st.total_solve_time) == (40, 0.25)
    assert "total_iterations" not in st.to_dict()


def test_no_sight_rows_no_sight_key():
    st = one_solve(avoidance=Avoidance(0, "", None, 0.02, 0.0, 0))
    assert "sight_min_clearance_m" not in st.to_dict()
    assert st.to_dict()["collision_min_distance_m"] == 0.02


def test_frozen(everything):
    with pytest.raises(dataclasses.FrozenInstanceError):
        everything.iterations = 3  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        everything.avoidance.failure = "x"  # type: ignore[misc]
