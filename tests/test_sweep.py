"""Sweep files and batch inputs: expansion, stable names, validation up front, bad input."""

import itertools

import pytest

from optgesture.batch import collect, expand_sweep
from optgesture.batch.sweep import label, safe_name
from optgesture.errors import SpecError, SweepError
from optgesture.spec.load import read_yaml
from tests.utils import PROBLEMS, write_yaml

GRID = PROBLEMS / "sweeps" / "pr2_ball_grid.yaml"


def _sweep(tmp_path, body: str, name: str = "sweep.yaml"):
    (tmp_path / "base.yaml").write_text((PROBLEMS / "pr2_ball.yaml").read_text())
    return write_yaml(tmp_path, body, name)


def test_bundled_grid_is_the_product_of_its_axes():
    jobs = expand_sweep(GRID, read_yaml(GRID))
    grid = read_yaml(GRID)["sweep"]["grid"]
    assert len(jobs) == 2 * 3 * 2
    combos = list(itertools.product(*grid.values()))
    for job, combo in zip(jobs, combos, strict=True):
        spec = job.loaded().spec
        assert spec.object.size == combo[0]
        assert spec.timing.duration == combo[1]
        assert spec.optimization.weights.orientation == combo[2]
        # everything else is the base spec's
        assert spec.object.centre == (0.60, 0.0, 0.79)
        assert spec.sampling.n == 32
    assert jobs[0].name == "ball.size-0.26.duration-4.orientation-1"
    assert len({j.name for j in jobs}) == len(jobs)
    assert len({j.digest for j in jobs}) == len(jobs)


def test_names_and_digests_are_stable():
    a = expand_sweep(GRID, read_yaml(GRID))
    b = expand_sweep(GRID, read_yaml(GRID))
    assert [(j.name, j.digest) for j in a] == [(j.name, j.digest) for j in b]


def test_labelled_axis_for_mappings(tmp_path):
    path = _sweep(
        tmp_path,
        """
        sweep:
          base: base.yaml
          grid:
            object:
              ball: {primitive: sphere, size: 0.3, centre: [0.6, 0, 0.79]}
              box: {primitive: box, size: 0.3, centre: [0.6, 0, 0.79]}
            robot: [pr2]
        """,
    )
    jobs = expand_sweep(path, read_yaml(path))
    assert [j.name for j in jobs] == [
        "pr2_ball.object-ball.robot-pr2",
        "pr2_ball.object-box.robot-pr2",
    ]
    assert jobs[1].loaded().spec.object.primitive == "box"


def test_same_last_key_gets_the_full_key(tmp_path):
    path = _sweep(
        tmp_path,
        """
        sweep:
          base: base.yaml
          grid:
            timing.rate: [100.0]
            verify.rate: [400.0]
            sampling.n: [32]
        """,
    )
    (job,) = expand_sweep(path, read_yaml(path))
    assert job.name == "pr2_ball.timing_rate-100.verify_rate-400.n-32"
    assert job.loaded().spec.verify.rate == 400.0


def test_inline_spec(tmp_path):
    path = write_yaml(
        tmp_path,
        """
        sweep:
          name: inline
          spec:
            robot: pr2
            object: {primitive: sphere, size: 0.3, centre: [0.6, 0, 0.79]}
          grid:
            sampling.n: [16, 32]
        """,
    )
    jobs = expand_sweep(path, read_yaml(path))
    assert [j.loaded().spec.sampling.n for j in jobs] == [16, 32]
    assert jobs[0].name == "inline.n-16"


@pytest.mark.parametrize(
    "body, key, reason",
    [
        ("sweep: {base: base.yaml, grid: {timing.duration: []}}", "sweep.grid.timing.duration",
         "expands to nothing"),
        ("sweep: {base: base.yaml, grid: {}}", "sweep.grid", "at least one"),
        ("sweep: {base: base.yaml}", "sweep.grid", "at least one"),
        ("sweep: {grid: {robot: [pr2]}}", "sweep", "exactly one of base"),
        ("sweep: {base: nope.yaml, grid: {robot: [pr2]}}", "sweep.base", "not found"),
        ("sweep: {base: base.yaml, grid: {robot: [pr2]}, seeds: 3}", "sweep.seeds",
         "valid keys are"),
        ("sweep: {base: base.yaml, grid: {object: [{primitive: sphere}]}}",
         "sweep.grid.object[0]", "needs a label"),
        ("sweep: {base: base.yaml, grid: {timing.duration: 4}}", "sweep.grid.timing.duration",
         "list of values"),
        ("sweep: {base: base.yaml, grid: {'bad key': [1]}}", "sweep.grid.bad key", "dotted"),
        ("sweep: {base: base.yaml, grid: {sampling.n: [16, 16.0]}}", "sweep.grid.sampling.n",
         "share a label"),
        ("sweep: {base: base.yaml, limit: 2, grid: {sampling.n: [8, 16, 32]}}", "sweep.grid",
         "more than sweep.limit = 2"),
        ("sweep: {base: base.yaml, limit: 0, grid: {sampling.n: [8]}}", "sweep.limit",
         "positive integer"),
        ("sweep: {base: base.yaml, grid: {sampling.n: [8]}}\nrobot: pr2", "robot",
         "only the 'sweep' block"),
        ("sweep: {base: base.yaml, grid: {name.sub: [1]}}", "sweep.grid.name.sub",
         "'name' is not a mapping in the base spec"),
        ("sweep: {base: base.yaml, name: '{robot}-{n}', grid: {sampling.n: [8]}}", "sweep.name",
         "is a prefix, not a template"),
    ],
)  # fmt: skip
def test_bad_sweeps(tmp_path, body, key, reason):
    path = _sweep(tmp_path, body)
    with pytest.raises(SweepError) as info:
        expand_sweep(path, read_yaml(path))
    assert info.value.key == key
    assert reason in info.value.reason
    assert str(path) in str(info.value)
    assert "\n" not in str(info.value)


def test_bad_value_is_reported_with_problem_and_key(tmp_path):
    path = _sweep(tmp_path, "sweep: {base: base.yaml, grid: {sampling.n: [32, -4]}}")
    with pytest.raises(SpecError) as info:
        expand_sweep(path, read_yaml(path))
    assert "pr2_ball.n--4" in str(info.value)
    assert info.value.key == "sampling.n"


def test_limit_from_the_command_line(tmp_path):
    with pytest.raises(SweepError, match="expands to 12 problems, more than --max-problems = 5"):
        collect([str(GRID)], limit=5)


def test_collect_globs_folders_and_duplicates(tmp_path):
    jobs = collect([str(PROBLEMS / "pr2_b*.yaml"), str(PROBLEMS / "pr2_ball.yaml")])
    names = [j.name for j in jobs]
    assert names == sorted(set(names), key=names.index)  # no duplicate
    assert names[0] == "pr2_ball" and "pr2_box_outline" in names
    folder = collect([str(PROBLEMS)])
    assert {j.name for j in folder} >= {"pr2_ball", "baxter_cylinder", "pr2_cone"}


@pytest.mark.parametrize(
    "arg, reason",
    [("nothing/*.yaml", "no file matches"), ("missing.yaml", "file not found")],
)
def test_collect_bad_arguments(tmp_path, arg, reason):
    with pytest.raises(SweepError, match=reason):
        collect([str(tmp_path / arg)])


def test_collect_empty_folder_and_no_spec(tmp_path):
    with pytest.raises(SweepError, match="no .yaml spec"):
        collect([str(tmp_path)])
    with pytest.raises(SweepError, match="no spec given"):
        collect([])


def test_two_specs_with_one_name(tmp_path):
    a = write_yaml(tmp_path, "name: same\nobject: {primitive: sphere, size: 0.3}\n", "a.yaml")
    b = write_yaml(tmp_path, "name: same\nobject: {primitive: sphere, size: 0.2}\n", "b.yaml")
    with pytest.raises(SweepError, match="two problems are named 'same'"):
        collect([str(a), str(b)])


def test_invalid_plain_spec_is_refused_before_running(tmp_path):
    bad = write_yaml(tmp_path, "object: {primitive: sphere, size: -1}\n")
    with pytest.raises(SpecError) as info:
        collect([str(bad)])
    assert info.value.key == "object.size"


def test_labels_and_safe_names():
    assert label(4.0) == "4" and label(0.25) == "0.25" and label(True) == "true"
    assert label([0.6, 0, 0.79]) == "0.6_0_0.79"
    assert label({"a": 1}) is None
    assert safe_name("a b/c") == "a_b_c" and safe_name("../x") == "x"


def test_with_jit_sets_the_key_and_changes_the_digest():
    from optgesture.batch.jobs import with_jit

    jobs = collect([str(GRID)])
    compiled = with_jit(jobs)
    assert [j.name for j in compiled] == [j.name for j in jobs]
    assert all(j.loaded().spec.optimization.jit for j in compiled)
    assert not any(j.loaded().spec.optimization.jit for j in jobs)  # the originals untouched
    assert {j.digest for j in compiled}.isdisjoint({j.digest for j in jobs})


@pytest.mark.parametrize(
    ("axis", "key", "reason"),
    [
        ("robot: [pr2, r2d2]", "robot", "unknown robot 'r2d2'; bundled robots are: baxter,"),
        ("robot: [pr2, my/robot.yaml]", "robot", "robot config file not found"),
        ("object.mesh: [nothere.obj]", "object.mesh", "nothere.obj: file not found"),
    ],
)
def test_a_robot_or_mesh_that_does_not_exist_is_refused_up_front(tmp_path, axis, key, reason):
    (tmp_path / "base.yaml").write_text(
        "robot: pr2\nobject: {mesh: box.obj, size: 0.3}\nsampling: {n: 8}\n"
    )
    (tmp_path / "box.obj").write_text("v 0 0 0\n")  # exists; not read by the check
    path = write_yaml(tmp_path, f"sweep: {{base: base.yaml, grid: {{{axis}}}}}")
    with pytest.raises(SpecError) as info:
        collect([str(path)])
    assert info.value.key == key and reason in str(info.value)
    assert "spec.yaml [base." in str(info.value)  # the sweep file and the problem are named
    assert "\n" not in str(info.value)


def test_a_plain_spec_naming_a_missing_mesh_is_refused_before_running(tmp_path):
    bad = write_yaml(tmp_path, "object: {mesh: gone.stl, size: 0.3}\n")
    with pytest.raises(SpecError) as info:
        collect([str(bad)])
    assert info.value.key == "object.mesh" and "gone.stl: file not found" in str(info.value)
