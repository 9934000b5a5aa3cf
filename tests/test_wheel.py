"""The wheel, as a user gets it: built, installed in a fresh venv, run outside the checkout.

Marked ``wheel`` (``python -m pytest -m wheel``). The wheel is built with the machine's
setuptools (no build isolation, nothing downloaded) from a copy of the checkout, so that no
``build/`` or ``*.egg-info`` folder is left in it. The venv sees the machine's site-packages for
the dependencies (``--system-site-packages``), where an editable install of a checkout may
also be: the tests check that the venv imports its own, installed, copy.
"""

import json
import os
import shutil
import subprocess
import sys
import zipfile
from importlib.metadata import version
from pathlib import Path

import pytest
import yaml

from .utils import CI, ROOT

pytestmark = pytest.mark.wheel

BUNDLED_ROBOTS = ("baxter", "icub", "nao", "pepper", "pr2")  # the README's robot table
SETUPTOOLS = int(version("setuptools").split(".")[0])
SOURCE_IGNORED = shutil.ignore_patterns(
    ".git", "__pycache__", "*.pyc", "*.egg-info", "build", "dist", "out", ".*_cache"
)

if SETUPTOOLS < 77 and not CI:
    pytest.skip(
        f"needs setuptools>=77 to build the wheel (the test extra; this is "
        f"{version('setuptools')})",
        allow_module_level=True,
    )


def _run(args: list, cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600
    )


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> tuple[Path, Path]:
    """(the wheel, a temporary folder outside the checkout)."""
    tmp = tmp_path_factory.mktemp("wheel")
    assert not tmp.resolve().is_relative_to(ROOT)
    source = tmp / "source"
    shutil.copytree(ROOT, source, ignore=SOURCE_IGNORED)
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(source), "--no-deps", "--no-build-isolation"]
        + ["--no-index", "-w", str(tmp / "dist")],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert built.returncode == 0, built.stdout + built.stderr
    (wheel,) = (tmp / "dist").glob("optgesture-*.whl")
    return wheel, tmp


@pytest.fixture(scope="module")
def venv(built) -> tuple[Path, dict[str, str]]:
    """(the venv's bin folder, the environment to run it in), the wheel installed."""
    wheel, tmp = built
    folder = tmp / "venv"
    subprocess.run(
        [sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(folder)],
        check=True,
        timeout=120,
    )
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    env["OPTGESTURE_CACHE_DIR"] = str(tmp / "cache")  # nothing from an earlier run
    bin_dir = folder / "bin"
    # the machine's pip, run by the venv's interpreter, installs into the venv
    installed = _run(
        [bin_dir / "python", "-m", "pip", "install", "--no-deps", "--no-index", wheel], tmp, env
    )
    assert installed.returncode == 0, installed.stdout + installed.stderr
    return bin_dir, env


def _wheel_files(wheel: Path) -> set[str]:
    with zipfile.ZipFile(wheel) as z:
        return set(z.namelist())


def test_the_wheel_holds_every_file_of_the_package(built):
    names = _wheel_files(built[0])
    package = ROOT / "optgesture"
    # an independent listing: every file of the source tree's package, code and data
    source = {
        p.relative_to(ROOT).as_posix()
        for p in package.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"
    }
    assert source - names == set()
    for name in BUNDLED_ROBOTS:
        assert f"optgesture/data/robots/{name}.yaml" in names
    for data in ("catalog.yaml", "lexicon.yaml", "mug.obj", "heart.svg"):
        assert f"optgesture/data/catalog/{data}" in names
    assert "optgesture/py.typed" in names
    # robot configs outside the package would not ship
    assert sorted(p.name for p in (ROOT / "robots").glob("*.y*ml")) == []


def test_the_wheel_carries_the_licence_and_the_extras(built):
    wheel = built[0]
    with zipfile.ZipFile(wheel) as z:
        info = next(n for n in z.namelist() if n.endswith(".dist-info/METADATA")).rsplit("/", 1)
        metadata = z.read("/".join(info)).decode()
        licence = z.read(f"{info[0]}/licenses/LICENSE").decode()
    assert licence == (ROOT / "LICENSE").read_text()
    assert "BSD 3-Clause License" in licence
    lines = metadata.splitlines()
    assert "License-Expression: BSD-3-Clause" in lines
    requires = [x for x in lines if x.startswith("Requires-Dist: ")]
    icub = [x for x in requires if "icub-models" in x]
    assert icub and all("extra ==" in x for x in icub)  # never a plain dependency
    assert 'Requires-Dist: icub-models>=2.0; extra == "icub"' in lines
    assert {"Provides-Extra: icub", "Provides-Extra: softbank", "Provides-Extra: batch"} <= set(
        lines
    )


def test_the_venv_imports_its_own_copy(venv):
    bin_dir, env = venv
    script = (
        "import json, sys; import optgesture.cli, optgesture.pipeline, optgesture.front.say;"
        "from optgesture.robot.config import ROBOTS_DIR, bundled_robots;"
        "print(json.dumps({'modules': [m.__file__ for n, m in sys.modules.items()"
        " if n.split('.')[0] == 'optgesture' and getattr(m, '__file__', None)],"
        " 'robots_dir': str(ROBOTS_DIR), 'robots': bundled_robots()}))"
    )
    res = _run([bin_dir / "python", "-c", script], bin_dir, env)
    assert res.returncode == 0, res.stderr
    found = json.loads(res.stdout)
    site = bin_dir.parent.resolve()
    assert len(found["modules"]) > 20
    for path in [*found["modules"], found["robots_dir"]]:
        p = Path(path).resolve()
        assert p.is_relative_to(site) and not p.is_relative_to(ROOT), path
    assert found["robots"] == sorted(BUNDLED_ROBOTS)
    script = Path(bin_dir / "optgesture").read_text().splitlines()[0]
    assert script == f"#!{bin_dir / 'python'}"  # the console script runs the venv's python


def test_the_quickstart_runs_from_outside_the_checkout(venv, built):
    bin_dir, env = venv
    work = built[1] / "work"
    work.mkdir()
    shutil.copy(ROOT / "problems" / "pr2_ball.yaml", work)
    res = _run([bin_dir / "optgesture", "solve", "pr2_ball.yaml", "-o", "out/"], work, env)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "verified: wrote out/trajectory.json" in res.stdout
    doc = json.loads((work / "out" / "trajectory.json").read_text())
    assert doc["verification"]["passed"] is True and doc["robot"]["name"] == "pr2"
    assert not (work / "out" / "trajectory.unverified.json").exists()
    res = _run([bin_dir / "optgesture", "info", "out/trajectory.json"], work, env)
    assert res.returncode == 0 and "verified: True" in res.stdout, res.stdout + res.stderr


def test_say_runs_from_outside_the_checkout(venv, built):
    bin_dir, env = venv
    work = built[1] / "say"
    work.mkdir()
    res = _run([bin_dir / "optgesture", "say", "This is a ball", "-o", "out2/"], work, env)
    assert res.returncode == 0, res.stdout + res.stderr
    doc = json.loads((work / "out2" / "trajectory.json").read_text())
    assert doc["verification"]["passed"] is True
    choices = json.loads((work / "out2" / "choices.json").read_text())
    assert choices["verified"] is True and choices["category"] == "ball"
    # the candidates come from the installed catalog: the source catalog's balls
    catalog = yaml.safe_load(
        (ROOT / "optgesture" / "data" / "catalog" / "catalog.yaml").read_text()
    )
    balls = {o["name"] for o in catalog["objects"] if o.get("category") == "ball"}
    assert {c["object"] for c in choices["candidates"]} == balls
