"""The trajectory optimization: transcription, solve, failure, compiled backend, IK."""

import numpy as np
import pytest

from optgesture.cache import cache_dir
from optgesture.errors import SolveError
from optgesture.goals.goalset import GoalSet
from optgesture.nlp.ik import solve_ik
from optgesture.nlp.solve import Features, optimize
from optgesture.nlp.structure import knot_map
from optgesture.spec.optimization import OptimizationSpec

from .utils import rotation_angle


def reachable_goals(robot, M, seed=0, spread=0.25):
    """Goal tuples made by forward kinematics of random configurations near rest: reachable."""
    rng = np.random.default_rng(seed)
    pos, rot = np.empty((M, 2, 3)), np.empty((M, 2, 3, 3))
    for m in range(M):
        a = robot.clip(robot.rest + rng.uniform(-spread, spread, robot.nv))
        for e, T in enumerate(robot.frame_poses(a)):
            pos[m, e], rot[m, e] = T.translation, T.rotation
    normals = -np.einsum("mnij,nj->mni", rot, robot.approach_axes)
    return GoalSet(pos, rot, normals, np.arange(2 * M).reshape(M, 2))


def tracking_errors(robot, angles, goals, knots):
    perr, aerr = [], []
    for m, k in enumerate(knots):
        for e, T in enumerate(robot.frame_poses(angles[k])):
            perr.append(np.linalg.norm(T.translation - goals.positions[m, e]))
            aerr.append(rotation_angle(T.rotation, goals.rotations[m, e]))
    return np.array(perr), np.array(aerr)


def test_knot_map():
    assert knot_map(1, 5) == (0,)
    assert knot_map(16, 16) == tuple(range(16))
    km = knot_map(5, 17)
    assert km[0] == 0 and km[-1] == 16 and all(np.diff(km) > 0)


@pytest.mark.parametrize("mode", ["axis", "full"])
def test_reaches_reachable_goals(pr2, mode):
    goals = reachable_goals(pr2, 6)
    # converged tightly (no early stop): the formulation itself reaches reachable goals
    s = OptimizationSpec(
        orientation=mode,
        min_effector_distance=0.0,
        separation_margin=0.0,
        limit_margin=0.0,
        weights={"velocity": 1e-3, "acceleration": 1e-3},
        tolerance=1e-8,
        acceptable_tolerance=1e-8,
    )
    path = optimize(pr2, goals, s)
    assert path.stats.success and path.angles.shape == (6, pr2.nv)
    perr, aerr = tracking_errors(pr2, path.angles, goals, path.knot_of_tuple)
    assert perr.max() < 1e-3  # [m]
    if mode == "full":
        assert np.degrees(aerr.max()) < 1.0
    else:  # the approach axis only
        axes = [
            T.rotation @ pr2.approach_axes[e]
            for k in path.knot_of_tuple
            for e, T in enumerate(pr2.frame_poses(path.angles[k]))
        ]
        want = -goals.normals.reshape(-1, 3)
        ang = np.degrees(np.arccos(np.clip(np.sum(np.array(axes) * want, 1), -1, 1)))
        assert ang.max() < 1.0


def test_more_knots_than_tuples(pr2):
    goals = reachable_goals(pr2, 4, seed=3)
    path = optimize(pr2, goals, OptimizationSpec(knots=10, min_effector_distance=0.0))
    assert path.angles.shape == (10, pr2.nv)
    assert list(path.knot_of_tuple) == [0, 3, 6, 9]
    perr, _ = tracking_errors(pr2, path.angles, goals, path.knot_of_tuple)
    assert perr.max() < 1e-3


def test_bounds_and_separation_hold_at_knots(pr2):
    goals = reachable_goals(pr2, 5, seed=1, spread=0.4)
    s = OptimizationSpec(min_effector_distance=0.35, separation_margin=0.0, limit_margin=0.1)
    path = optimize(pr2, goals, s)
    X = path.angles
    assert np.all(X >= pr2.lower + 0.1 - 1e-7) and np.all(X <= pr2.upper - 0.1 + 1e-7)
    for a in X:
        left, right = (T.translation for T in pr2.frame_poses(a))
        assert np.linalg.norm(left - right) >= 0.35 - 1e-6


def test_step_limit(pr2):
    goals = reachable_goals(pr2, 5, seed=2, spread=0.5)
    limit = np.full(pr2.nv, 0.05)
    path = optimize(pr2, goals, OptimizationSpec(min_effector_distance=0.0), Features(limit))
    assert np.abs(np.diff(path.angles, axis=0)).max() <= 0.05 + 1e-7


def test_failure_raises_with_stats(pr2):
    goals = reachable_goals(pr2, 4)
    with pytest.raises(SolveError) as info:
        optimize(pr2, goals, OptimizationSpec(max_iterations=2))
    assert info.value.stats.iterations == 2
    assert info.value.stats.status == "Maximum_Iterations_Exceeded"
    assert not info.value.stats.success


def test_fewer_knots_than_tuples(pr2):
    with pytest.raises(SolveError, match="fewer than the 4 goal tuples"):
        optimize(pr2, reachable_goals(pr2, 4), OptimizationSpec(knots=3))


def test_deterministic(pr2):
    goals = reachable_goals(pr2, 4, seed=5)
    a = optimize(pr2, goals, OptimizationSpec()).angles
    b = optimize(pr2, goals, OptimizationSpec()).angles
    assert np.array_equal(a, b)


def test_compiled_matches_virtual_machine(pr2, tmp_path, monkeypatch):
    monkeypatch.setenv("OPTGESTURE_CACHE_DIR", str(tmp_path))
    assert cache_dir() == tmp_path
    goals = reachable_goals(pr2, 2, seed=4)
    ref = optimize(pr2, goals, OptimizationSpec())
    jit = optimize(pr2, goals, OptimizationSpec(jit=True))
    assert jit.stats.jit and not jit.stats.jit_cached
    assert len(list(tmp_path.glob("og_*.so"))) == 1
    assert jit.stats.iterations == ref.stats.iterations
    assert np.allclose(jit.angles, ref.angles, atol=1e-8)
    # a new structure object with the same content: the library comes from the disk cache
    import optgesture.nlp.problem as problem

    problem._cached.cache_clear()
    again = optimize(pr2, goals, OptimizationSpec(jit=True))
    assert again.stats.jit_cached
    assert np.allclose(again.angles, ref.angles, atol=1e-8)


def test_ik_reaches_positions(pr2):
    goals = reachable_goals(pr2, 5, seed=7, spread=0.3)
    ik = solve_ik(pr2, goals.positions, None)
    assert ik.position_error.max() < 1e-5
    for m in range(5):
        for e, T in enumerate(pr2.frame_poses(ik.angles[m])):
            assert np.linalg.norm(T.translation - goals.positions[m, e]) < 1e-5
    assert np.all(ik.angles >= pr2.lower) and np.all(ik.angles <= pr2.upper)


_COMPILE_ONE = """
import sys, time
import casadi as ca
from optgesture.nlp.compiled import compiled_solver
time.sleep(float(sys.argv[1]))
x, p = ca.SX.sym("x", 3), ca.SX.sym("p", 3)
solver, cached = compiled_solver(
    "t", x, p, ca.sumsqr(x - p), ca.vertcat(x[0] + x[1]), {"print_level": 0, "sb": "yes"}
)
sol = solver(x0=[0, 0, 0], p=[1, 2, 3], lbg=-10, ubg=10)
print("cached" if cached else "compiled", [round(float(v), 6) for v in sol["x"].full().ravel()])
"""


def test_two_processes_compile_a_structure_once(tmp_path):
    """A pool's workers that meet a new structure at once: one compiles, the other waits."""
    import subprocess
    import sys

    from tests.utils import ROOT

    env = {**__import__("os").environ, "OPTGESTURE_CACHE_DIR": str(tmp_path)}
    env["PYTHONPATH"] = str(ROOT)
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _COMPILE_ONE, delay],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for delay in ("0", "0.05")
    ]
    outs = [p.communicate(timeout=120) for p in procs]
    assert all(p.returncode == 0 for p in procs), [e for _, e in outs]
    said = sorted(o.split()[0] for o, _ in outs)
    assert said == ["cached", "compiled"], outs
    assert all("[1.0, 2.0, 3.0]" in o for o, _ in outs)
    assert len(list(tmp_path.glob("og_*.so"))) == 1
