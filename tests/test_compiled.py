"""The compiled NLP: its solves match CasADi's virtual machine; one compile per structure.

The cache: only the user's own, recorded libraries are loaded; others rebuilt.

Each solve runs in a subprocess, so that a library that crashes the loader (SIGBUS on a
truncated file) fails the test instead of the suite.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from optgesture.cache import cache_dir
from optgesture.nlp.solve import optimize
from optgesture.spec.optimization import OptimizationSpec
from tests.utils import ROOT, reachable_goals

_SOLVE = """
import logging, sys
import casadi as ca
logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(message)s")
from optgesture.nlp.compiled import compiled_solver
x, p = ca.SX.sym("x", 3), ca.SX.sym("p", 3)
f = ca.sumsqr(x - p) if sys.argv[1] == "minus" else ca.sumsqr(x + p)
solver, cached = compiled_solver(
    "t", x, p, f, ca.vertcat(x[0] + x[1]), {"print_level": 0, "sb": "yes"}
)
sol = solver(x0=[0, 0, 0], p=[1, 2, 3], lbg=-10, ubg=10)
print("cached" if cached else "compiled", [round(float(v), 6) for v in sol["x"].full().ravel()])
"""
MINUS = "[1.0, 2.0, 3.0]"  # the solution of sumsqr(x - p)
PLUS = "[-1.0, -2.0, -3.0]"  # of sumsqr(x + p)


def solve(cache: Path, which: str = "minus") -> subprocess.CompletedProcess:
    env = {**os.environ, "OPTGESTURE_CACHE_DIR": str(cache), "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-c", _SOLVE, which],
        env=env,
        capture_output=True,
        text=True,
        timeout=180,
        check=False,
    )


def library(cache: Path) -> Path:
    (lib,) = cache.glob("og_*.so")
    return lib


@pytest.fixture
def cache(tmp_path):
    """A cache folder holding the library of the 'minus' NLP."""
    folder = tmp_path / "cache"
    run = solve(folder)
    assert run.returncode == 0 and run.stdout.startswith("compiled") and MINUS in run.stdout
    return folder


def test_folder_is_private_and_library_recorded(cache):
    assert (cache.stat().st_mode & 0o777) == 0o700
    lib = library(cache)
    doc = json.loads(lib.with_suffix(".json").read_text())
    import hashlib

    assert doc["sha256"] == hashlib.sha256(lib.read_bytes()).hexdigest()
    assert doc["size"] == lib.stat().st_size
    again = solve(cache)
    assert again.returncode == 0 and again.stdout.startswith("cached"), again.stderr


def test_truncated_library_is_rebuilt(cache):
    lib = library(cache)
    size = lib.stat().st_size
    with open(lib, "r+b") as fh:
        fh.truncate(size // 3)
    run = solve(cache)
    assert run.returncode == 0, (run.returncode, run.stderr[-2000:])
    assert run.stdout.startswith("compiled") and MINUS in run.stdout
    assert "bytes, its manifest" in run.stderr
    assert library(cache).stat().st_size == size


def test_library_with_another_hash_is_not_loaded(cache, tmp_path):
    """Another NLP's valid library in this one's place: loading it would give its solution."""
    other = solve(tmp_path / "other", "plus")
    assert other.returncode == 0 and PLUS in other.stdout
    planted = library(tmp_path / "other").read_bytes()
    lib = library(cache)
    lib.write_bytes(planted)
    manifest = lib.with_suffix(".json")
    if manifest.is_file():  # the size alone matches
        manifest.write_text(json.dumps({**json.loads(manifest.read_text()), "size": len(planted)}))
    run = solve(cache)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("compiled") and MINUS in run.stdout, run.stdout
    assert "SHA-256 differs" in run.stderr


def test_library_without_manifest_is_not_loaded(cache):
    library(cache).with_suffix(".json").unlink()
    run = solve(cache)
    assert run.returncode == 0 and run.stdout.startswith("compiled"), run.stderr
    assert "manifest is unreadable" in run.stderr


def test_world_writable_folder_is_refused(cache):
    """Nothing is read from or written to it: the solve compiles into a private folder."""
    cache.chmod(0o777)
    before = {p.name: p.stat().st_mtime_ns for p in cache.iterdir()}
    run = solve(cache)
    assert run.returncode == 0 and run.stdout.startswith("compiled") and MINUS in run.stdout
    assert "not using the cache folder" in run.stderr and "writable" in run.stderr
    assert {p.name: p.stat().st_mtime_ns for p in cache.iterdir()} == before


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="needs root")
def test_folder_owned_by_another_user_is_refused(cache):
    os.chown(cache, 65534, 65534)  # nobody
    run = solve(cache)
    assert run.returncode == 0 and run.stdout.startswith("compiled") and MINUS in run.stdout
    assert "owned by uid 65534" in run.stderr


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="needs root")
def test_library_owned_by_another_user_is_rebuilt(cache):
    lib = library(cache)
    os.chown(lib, 65534, 65534)
    run = solve(cache)
    assert run.returncode == 0 and run.stdout.startswith("compiled") and MINUS in run.stdout
    assert "owned by uid 65534" in run.stderr
    assert library(cache).stat().st_uid == os.geteuid()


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
    env = {**os.environ, "OPTGESTURE_CACHE_DIR": str(tmp_path)}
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
