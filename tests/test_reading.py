"""How the gesture reads, per viewer and combined; the candidates; wired into every result."""

import json

import numpy as np
import pytest
import trimesh
import yaml
from rich.console import Console
from typer.testing import CliRunner

from optgesture import cli
from optgesture.cli import common
from optgesture.errors import SpecError
from optgesture.legibility.candidates import Candidate, Candidates, shape_candidates
from optgesture.legibility.reading import reading_metrics, viewer_reading
from optgesture.legibility.recognize import identify
from optgesture.legibility.viewers import make_audience
from optgesture.pipeline.objects import place_object, resolve_robot
from optgesture.shapes import PRIMITIVES, make_primitive, normalize
from optgesture.spec import load_spec, spec_from_dict
from optgesture.spec.audience import AudienceSpec
from optgesture.spec.load import read_yaml
from tests.utils import DATA, PROBLEMS

CENTRE = np.array([0.6, 0.0, 0.79])


def _loaded(tmp_path, **legibility):
    data = read_yaml(PROBLEMS / "pr2_ball.yaml") | {"legibility": legibility}
    path = tmp_path / "ball.yaml"
    path.write_text(yaml.safe_dump(data))
    return load_spec(path)


def _audience(combine="weighted", weights=(1.0, 1.0)):
    spec = AudienceSpec(
        viewers=[
            {"position": (CENTRE + [1.5, 0, 0]).tolist(), "weight": weights[0]},
            {"position": (CENTRE + [0, 0, 1.5]).tolist(), "weight": weights[1]},
        ],
        combine=combine,
    )
    return make_audience(spec, "s.yaml", CENTRE, 0.3, CENTRE + [1.5, 0, 0])


def _ball_parts(tmp_path):
    loaded = _loaded(tmp_path)
    obj = place_object(loaded, resolve_robot(loaded))
    return obj, shape_candidates(loaded, obj)


def _front_circle(n=200):
    """Both hands: each half of the sphere's outline as the front viewer sees it (y-z)."""
    a = np.linspace(0, np.pi, n)
    r = 0.15 * 1.5 / np.sqrt(1.5**2 - 0.15**2)
    left = CENTRE + np.column_stack([np.zeros(n), r * np.cos(a), r * np.sin(a)])
    right = CENTRE + np.column_stack([np.zeros(n), r * np.cos(-a), r * np.sin(-a)])
    return np.stack([left, right], axis=1)  # (T, 2, 3)


def test_candidates_of_the_ball(tmp_path):
    obj, c = _ball_parts(tmp_path)
    names = [s.name for s in c.shapes]
    assert c.true == "sphere" and names[0] == "sphere"
    assert set(PRIMITIVES) <= set(names) and len(names) == len(set(names))
    assert {"mug", "bottle", "star", "heart"} <= set(names)  # the catalog's own meshes
    assert "basketball" not in names  # a sphere by another name would only tie


def test_distractors_are_added_and_checked(tmp_path):
    mesh = DATA / "objects" / "stone.obj"
    loaded = _loaded(tmp_path, distractors=["torus", str(mesh)])
    c = shape_candidates(loaded, place_object(loaded, resolve_robot(loaded)))
    assert "stone" in [s.name for s in c.shapes]
    for bad, says in [("banana", "neither a primitive"), ("missing.obj", "file not found")]:
        loaded = _loaded(tmp_path, distractors=["box", bad])
        with pytest.raises(SpecError, match=says) as e:
            shape_candidates(loaded, place_object(loaded, resolve_robot(loaded)))
        assert e.value.key == "legibility.distractors[1]"
        assert "\n" not in str(e.value)
    loaded = _loaded(tmp_path, distractors=["x"])
    with pytest.raises(SpecError, match="sphere, ellipsoid, box, .*obj, stl"):
        shape_candidates(loaded, place_object(loaded, resolve_robot(loaded)))


def test_the_outline_drawn_reads_well_from_the_front_only(tmp_path):
    """The circle drawn in the y-z plane: the front viewer sees it on the outline (F ~ 1,
    the sphere first); the viewer above sees a line through the middle."""
    obj, c = _ball_parts(tmp_path)
    m = reading_metrics(_audience(), _front_circle(), obj.mesh, obj.T_base_object, c)
    assert m["boundary_f_viewer_0"] > 0.98 and m["identified_as_viewer_0"] == "sphere"
    assert m["true_rank_viewer_0"] == 1 and m["identification_margin_viewer_0"] > 0
    assert m["stroke_length_ratio_viewer_0"] == pytest.approx(1.0, abs=0.02)
    assert m["boundary_f_viewer_1"] < 0.3 and m["true_rank_viewer_1"] > 1
    assert m["boundary_f"] == pytest.approx(
        0.5 * (m["boundary_f_viewer_0"] + m["boundary_f_viewer_1"])
    )
    worst = reading_metrics(_audience("worst"), _front_circle(), obj.mesh, obj.T_base_object, c)
    assert worst["boundary_f"] == m["boundary_f_viewer_1"]
    assert worst["true_rank"] == m["true_rank_viewer_1"]
    assert worst["identification_margin"] == m["identification_margin_viewer_1"]
    front = reading_metrics(
        _audience(weights=(1.0, 1e-6)), _front_circle(), obj.mesh, obj.T_base_object, c
    )
    assert front["true_rank"] == 1 and front["boundary_f"] > 0.98


def _slab(x, y, z):
    """A box of extents (x, y, z), largest extent 1, as the candidates' unit meshes are."""
    return normalize(trimesh.creation.box(extents=(x, y, z)), 1.0)[0]


def _face_trace(y, z, size=0.3, n=100):
    """Both hands: the front face's rectangle (y by z of ``size``), as the front viewer sees
    it, each hand one half (left: top then left side; right: the rest)."""
    hy, hz = 0.5 * size * y, 0.5 * size * z
    corners = np.array([[hy, hz], [-hy, hz], [-hy, -hz], [hy, -hz], [hy, hz]])
    sides = zip(corners[:-1], corners[1:], strict=True)
    ring = np.concatenate([np.linspace(a, b, n) for a, b in sides])
    pts = CENTRE + np.column_stack([np.zeros(len(ring)), ring])
    half = len(pts) // 2
    return np.stack([pts[:half], pts[half : 2 * half]], axis=1)


def test_a_shape_reads_as_any_candidate_with_its_silhouette_at_any_size():
    """Issue 16: a brick's face (2:1) seen from the front is what a larger slab with a 2:1
    face shows too: the viewer cannot tell them apart, so reading the trace as the slab is
    reading it right. A slab with a square face is not alike. Every template is read the
    same way (the object's too): the brick and its twin under another name tie exactly."""
    brick = _slab(0.3, 1.0, 0.5)
    shapes = (
        Candidate("brick", brick, True, False),
        Candidate("twin", brick.copy(), True, False),
        Candidate("slab", _slab(1.0, 0.8, 0.4), True, True),  # a 2:1 face, 0.8 of the size
        Candidate("square", _slab(1.0, 0.6, 0.6), True, True),
        Candidate("sphere", make_primitive("sphere"), True, True),
    )
    audience = _audience(weights=(1.0, 1e-9))
    T = np.eye(4)
    T[:3, 3] = CENTRE
    r = viewer_reading(
        audience.viewers[0],
        list(np.moveaxis(_face_trace(1.0, 0.5), 1, 0)),
        brick.copy().apply_scale(0.3),
        T,
        Candidates(shapes, "brick"),
    )
    assert r.distances["brick"] == r.distances["twin"]
    assert "slab" in r.alike and "twin" in r.alike
    assert "square" not in r.alike and "sphere" not in r.alike
    one = identify(r.distances, "brick", r.alike)
    assert one.true_rank == 1 and one.margin > 0.3
    assert min(r.distances, key=r.distances.get) in {"brick", "twin", "slab"}


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reading")
    data = read_yaml(PROBLEMS / "pr2_ball.yaml")
    data["sampling"]["n"] = 12
    spec = folder / "ball.yaml"
    spec.write_text(yaml.safe_dump(data))
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(common, "out", Console(force_terminal=False, no_color=True, width=200))
        mp.setattr(common, "err", Console(stderr=True, force_terminal=False, no_color=True))
        result = CliRunner().invoke(cli.app, ["solve", str(spec), "-o", str(folder / "out")])
    return result, folder / "out"


def test_every_result_carries_the_reading(solved):
    result, out = solved
    assert result.exit_code == 0, result.output
    m = json.loads((out / "trajectory.json").read_text())["verification"]["metrics"]
    for key in ("boundary_precision", "boundary_recall", "boundary_f", "stroke_length_ratio"):
        assert 0 <= m[key] == m[f"{key}_viewer_0"]
    assert m["boundary_f"] <= 1 and m["identified_as"] in {"sphere", *m.values()}
    assert m["true_rank"] >= 1 and -1 <= m["identification_margin"] <= 1
    assert "viewer 0" in result.output and "boundary F" in result.output
    assert f"reads as {m['identified_as_viewer_0']}" in result.output


def test_the_same_spec_reads_the_same(solved, tmp_path):
    """Determinism: the figures from an in-memory solve of the same spec are equal."""
    from optgesture import solve

    _, out = solved
    doc = json.loads((out / "trajectory.json").read_text())
    again = solve(spec_from_dict(yaml.safe_load((out.parent / "ball.yaml").read_text())))
    for key in ("boundary_f", "identified_as", "identification_margin"):
        assert again.report.metrics[key] == doc["verification"]["metrics"][key]


def test_a_use_gesture_has_no_contour():
    from optgesture import solve

    spec = {
        "robot": "pr2",
        "object": {"keyframes": [[[0, 0.1, 0], [0, -0.1, 0]], [[0, 0.1, 0.1], [0, -0.1, 0.1]]]},
    }
    m = solve(spec_from_dict(spec)).report.metrics
    assert "fidelity" in m and "boundary_f" not in m


def test_a_bad_distractor_is_one_line_before_any_solve(tmp_path):
    data = read_yaml(PROBLEMS / "pr2_ball.yaml") | {"legibility": {"distractors": ["banana"]}}
    spec = tmp_path / "bad.yaml"
    spec.write_text(yaml.safe_dump(data))
    for command in ("validate", "solve"):
        args = [command, str(spec)] + (["-o", str(tmp_path / "out")] if command == "solve" else [])
        result = CliRunner().invoke(cli.app, args)
        assert result.exit_code == 2, result.output
        err = result.stderr.strip()
        assert "\n" not in err and "legibility.distractors[0]" in err and "bad.yaml" in err
        assert "sphere" in err and "obj" in err
    assert not list((tmp_path / "out").glob("*"))  # nothing written


def test_the_batch_index_puts_the_reading_after_the_fidelity():
    from optgesture.batch.index import columns, index_text

    row = {"name": "a", "fidelity": 0.03, "boundary_f": 0.5, "identified_as": "sphere"}
    cols = columns([row, {"name": "b", "boundary_f_viewer_0": 0.4}])
    i = cols.index("fidelity")
    assert cols[i + 1 : i + 4] == ["boundary_f", "boundary_precision", "boundary_recall"]
    assert "identified_as" in cols and "boundary_f_viewer_0" in cols
    assert "sphere" in index_text([row]).splitlines()[1]
