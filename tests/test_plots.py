"""PNG plots of a trajectory: valid, non-blank images of the right data, written atomically."""

import subprocess
import sys

import matplotlib.image
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

import optgesture
from optgesture import atomic
from optgesture.io.trajectory import read_trajectory
from optgesture.pipeline.document import write_trajectory
from optgesture.spec import spec_from_dict
from optgesture.timing import smoothness
from optgesture.viz import plots, speed
from tests.utils import PROBLEMS, ROOT, baseline_problem

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
MIN_WIDTH = 600  # [px]
MIN_STD = 0.02  # pixel standard deviation (0..1 scale) of an image with something drawn on it


@pytest.fixture(scope="module")
def doc(tmp_path_factory):
    data = baseline_problem("pr2_box_outline")  # outline samples, two constrained per hand
    result = optgesture.solve(spec_from_dict(data, source="pr2_box_outline.yaml"))
    assert result.verified, result.report.summary()
    path = write_trajectory(result, tmp_path_factory.mktemp("plots") / "trajectory.json")
    return read_trajectory(path)


@pytest.fixture(scope="module")
def robot(doc):
    return plots.robot_of(doc)


def check_png(path):
    """Assert a file is a readable PNG of sensible size with something drawn on it."""
    raw = path.read_bytes()
    assert raw[:8] == PNG_MAGIC, f"{path.name}: not a PNG"
    img = matplotlib.image.imread(path)
    assert img.ndim == 3 and img.shape[1] >= MIN_WIDTH, f"{path.name}: {img.shape}"
    std = float(img[..., :3].std())
    assert std > MIN_STD, f"{path.name}: blank image (pixel std {std:.4f})"
    return img


def no_leftovers(folder):
    return [p.name for p in folder.iterdir() if p.name.endswith(".tmp")] == []


# --- images ---------------------------------------------------------------------------------


def test_blank_image_fails_the_check(tmp_path):
    fig = Figure(figsize=(8, 6))
    FigureCanvasAgg(fig)
    fig.add_subplot().set_axis_off()
    blank = plots.save_png(fig, tmp_path / "blank.png")
    assert blank.read_bytes()[:8] == PNG_MAGIC
    with pytest.raises(AssertionError, match="blank image"):
        check_png(blank)


@pytest.mark.parametrize("kind", ["joints", "paths", "viewer", "speed"])
def test_each_plot_is_a_valid_drawn_png(doc, tmp_path, kind):
    fn = getattr(plots if kind != "speed" else speed, f"plot_{kind}")
    out = tmp_path / f"{kind}.png"
    assert fn(doc, out) == out
    check_png(out)
    assert no_leftovers(tmp_path)


def test_write_plots_writes_all_four(doc, tmp_path):
    folder = tmp_path / "new" / "plots"  # created if missing
    paths = plots.write_plots(doc, folder)
    assert [p.name for p in paths] == ["joints.png", "paths.png", "viewer.png", "speed.png"]
    assert sorted(p.name for p in folder.iterdir()) == sorted(p.name for p in paths)
    imgs = [check_png(p) for p in paths]
    assert imgs[0].shape[1] >= 1000  # two arm columns side by side


def test_lazy_import_and_no_pyplot():
    code = (
        "import sys, optgesture.viz as v\n"
        "assert 'matplotlib' not in sys.modules\n"
        "v.write_plots\n"
        "assert 'matplotlib' in sys.modules and 'matplotlib.pyplot' not in sys.modules\n"
    )
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


# --- atomic writes --------------------------------------------------------------------------


def test_failed_render_leaves_no_file(doc, tmp_path, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("render failed")

    monkeypatch.setattr(Figure, "savefig", boom)
    with pytest.raises(RuntimeError, match="render failed"):
        plots.plot_viewer(doc, tmp_path / "viewer.png")
    assert list(tmp_path.iterdir()) == []


def test_failed_write_keeps_the_old_file(doc, tmp_path, monkeypatch):
    out = tmp_path / "viewer.png"
    out.write_bytes(b"old")

    def fail(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(atomic.os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        plots.plot_viewer(doc, out)
    assert out.read_bytes() == b"old"
    assert no_leftovers(tmp_path)


# --- the data drawn -------------------------------------------------------------------------


def test_project_to_viewer_known_points():
    pts = np.array([[0, 1, 0], [0, 0, 1], [5, 0, 0], [2, -3, 4]], dtype=float)
    # viewer in front (+x) looking back: the robot's left (+y) is the viewer's right
    xy = plots.project_to_viewer(pts, (2.0, 0.0, 0.0))
    assert xy.shape == (4, 2)
    assert np.allclose(xy, [[1, 0], [0, 1], [0, 0], [-3, 4]], atol=1e-12)
    # viewer on the robot's right (-y): +x is to the viewer's right; the origin maps to (0, 0)
    xy = plots.project_to_viewer(pts, (0, -1, 0), origin=(1.0, 0.0, 1.0))
    assert np.allclose(xy, [[-1, -1], [-1, 0], [4, -1], [1, 3]], atol=1e-12)
    # oblique: distances within the image plane are preserved, depth is dropped
    view = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    xy = plots.project_to_viewer([[0, 0, 0], [3, 3, 0], [1, -1, 2]], view)
    assert np.allclose(xy[:2], 0, atol=1e-12)
    assert np.linalg.norm(xy[2]) == pytest.approx(np.sqrt(6))


def test_viewer_projection_of_outline_targets_is_the_box_face(doc):
    view = doc["spec"]["sampling"]["view_direction"]
    centre = np.asarray(doc["object"]["T_base_object"])[:3, 3]
    obj = doc["spec"]["object"]  # seen from +x: the box's y-z face, 0.36 m x 0.24 m
    half = 0.5 * obj["size"] * np.array([obj["params"]["y"], obj["params"]["z"]])
    for eff in doc["end_effectors"]:
        tg = np.array([t["position"] for t in eff["targets"]])
        xy = plots.project_to_viewer(tg, view, origin=centre)
        scaled = np.abs(xy) / half
        assert np.allclose(scaled.max(axis=1), 1.0, atol=1e-6)  # every target on the outline
        side = 1.0 if eff["name"] == "left" else -1.0  # left hand on the viewer's right
        assert np.all(side * xy[:, 0] > 0)


def test_effector_paths_endpoints_match_pinocchio(doc, robot):
    paths = plots.effector_paths(doc, max_samples=50)
    assert paths.shape == (2, 50, 3)
    for s, row in ((0, 0), (-1, len(doc["times"]) - 1)):
        poses = robot.frame_poses(doc["positions"][row])
        for k in range(2):
            assert np.allclose(paths[k, s], poses[k].translation, atol=1e-12)


def test_effector_paths_pass_through_free_targets(doc, robot):
    t = doc["times"]
    full = plots.effector_paths(doc, max_samples=10**6, robot=robot)
    assert full.shape == (2, len(t), 3)
    tol = 1e-3 * doc["spec"]["verify"]["position_mm"]
    for k, eff in enumerate(doc["end_effectors"]):
        pos, held = plots._targets(doc, eff)
        assert held.sum() == 2  # first and last: the hands stay apart at the bottom/top middle
        times = sorted(tg["time"] for tg in eff["targets"])
        rows = np.searchsorted(t, times).clip(0, len(t) - 1)
        err = np.linalg.norm(full[k, rows] - pos, axis=1)
        assert np.all(err[~held] < tol), err


def test_joint_order_and_robot_fallback(doc):
    ref = plots.effector_paths(doc, max_samples=20)
    perm = np.random.default_rng(0).permutation(len(doc["joint_names"]))
    other = dict(doc)
    other["joint_names"] = [doc["joint_names"][i] for i in perm]
    other["positions"] = doc["positions"][:, perm]
    other["robot"] = {**doc["robot"], "config": "/nonexistent/pr2.yaml"}  # moved: use the name
    assert np.allclose(plots.effector_paths(other, max_samples=20), ref, atol=1e-12)
    bad = {**other, "robot": {"config": "/nonexistent/x.yaml", "name": "no_such_robot"}}
    with pytest.raises(optgesture.TrajectoryFormatError, match="cannot load"):
        plots.effector_paths(bad)


def test_object_silhouette_of_the_ball(tmp_path):
    """The projected shape drawn under the paths: the reference ball is a disk of r = 0.15 m."""
    import numpy as np

    from optgesture.shapes.sampling import view_basis
    from optgesture.viz.objects import object_silhouette

    loaded = optgesture.load_spec(PROBLEMS / "pr2_ball.yaml")
    doc = {
        "spec": loaded.spec.model_dump(mode="json"),
        "object": {"source": "primitive:sphere", "size": 0.3, "T_base_object": np.eye(4).tolist()},
    }
    shape = object_silhouette(doc, view_basis([1.0, 0.0, 0.0]), np.zeros(3))
    assert shape.area == pytest.approx(np.pi * 0.15**2, rel=0.02)
    assert shape.centroid.distance(shape.centroid.__class__(0, 0)) < 1e-6
    doc["object"]["source"] = "/no/such/mesh.obj"
    doc["spec"]["object"] = {"mesh": "/no/such/mesh.obj"}
    assert object_silhouette(doc, view_basis([1.0, 0.0, 0.0]), np.zeros(3)) is None


def test_object_contour_of_a_torus_face_on_has_its_hole():
    """The contour viewer.png draws (the one the gesture is judged against): two rings."""
    import numpy as np

    from optgesture.shapes.sampling import view_basis
    from optgesture.viz.objects import object_contour

    loaded = optgesture.load_spec(PROBLEMS / "pr2_torus.yaml")
    doc = {
        "spec": loaded.spec.model_dump(mode="json"),
        "object": {"source": "primitive:torus", "size": 0.3, "T_base_object": np.eye(4).tolist()},
    }
    rings = object_contour(doc, view_basis([0.0, 0.0, 1.0]), np.zeros(3))  # down its axis
    assert len(rings) == 2 and all(np.array_equal(r[0], r[-1]) for r in rings)
    radii = sorted(np.linalg.norm(r, axis=1).mean() for r in rings)
    assert radii[1] == pytest.approx(0.15, rel=0.02)
    assert len(object_contour(doc, view_basis([1.0, 0.0, 0.0]), np.zeros(3))) == 1


def test_the_viewer_plot_leaves_a_holes_opening_unfilled():
    import shapely

    ring = shapely.Polygon(
        [(-1, -1), (1, -1), (1, 1), (-1, 1)], [[(-0.5, -0.5), (-0.5, 0.5), (0.5, 0.5), (0.5, -0.5)]]
    )
    fig = Figure(figsize=(2, 2), dpi=50)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.add_patch(plots._filled(ring, color="black"))
    ax.set(xlim=(-2, 2), ylim=(-2, 2))
    ax.axis("off")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[..., :3].mean(axis=2)  # 100 x 100 px, 25 px per unit

    def at(x: float, y: float) -> float:
        return float(img[int(50 - 25 * y), int(50 + 25 * x)])

    assert at(0.0, 0.0) > 200  # the opening: white
    assert at(0.75, 0.0) < 50 and at(0.0, -0.75) < 50  # the ring: black
    assert at(1.5, 0.0) > 200


def test_speed_plot_data_is_the_hands_speed(doc):
    """Speeds from the document's samples, against Pinocchio's tool frames differentiated."""
    names, sp, curvature, drawing = speed.hand_speeds(doc)
    t = doc["times"]
    paths = plots.effector_paths(doc, len(t))  # (n, T, 3), frame by frame
    expected = np.linalg.norm(np.gradient(paths, t[1] - t[0], axis=1, edge_order=2), axis=2).T
    np.testing.assert_allclose(sp, expected, atol=1e-9)
    start, end = doc["timing"]["stroke"]
    inside = (t >= start) & (t <= end)
    assert drawing[inside].all() and not drawing[~inside].any()  # both hands draw the outline
    assert np.isnan(curvature[0]).all()  # at rest: undefined
    # the stroke's SPARC from the document's own samples: the metric's, within its sampling
    m = doc["verification"]["metrics"]
    for k, name in enumerate(names):
        own = smoothness.sparc(sp[inside, k], 1 / (t[1] - t[0]))
        assert own == pytest.approx(m[f"stroke_sparc_{name}"], abs=0.05)
