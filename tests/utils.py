"""Shared tolerances and helpers for the test suite."""

from __future__ import annotations

import importlib.util
import os
import textwrap
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pytest

from optgesture.errors import SpecError, UnreachableTargetsError
from optgesture.robot.config import ROBOTS_DIR

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ROOT / "problems"
DATA = Path(__file__).resolve().parent / "data"

#: The seed's sampling baseline each bundled problem was designed with, for the tests of the
#: machinery it exercises (mirror pairs, constrained targets, crossing arms); the others: points.
BASELINES = {"pr2_box_outline": "outline", "nao_box_outline": "outline"}


def baseline_problem(name: str) -> dict:
    """A bundled problem's spec as a dict, drawn with its sampling baseline (see BASELINES)."""
    import yaml

    data = yaml.safe_load((PROBLEMS / f"{name}.yaml").read_text(encoding="utf-8"))
    data.setdefault("depiction", {})["technique"] = BASELINES.get(name, "points")
    return data


FK_POSITION_TOL = 1e-9  # [m] CasADi kinematics against Pinocchio
FK_ROTATION_TOL = 1e-9  # [rad]


def rotation_angle(Ra: np.ndarray, Rb: np.ndarray) -> float:
    """Angle of the relative rotation Ra^T Rb [rad], accurate for small angles."""
    R = Ra.T @ Rb
    # log map via the skew part and the trace: atan2 is accurate near 0
    s = 0.5 * np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    c = 0.5 * (np.trace(R) - 1.0)
    return float(np.arctan2(s, c))


def random_angles(robot, rng: np.random.Generator) -> np.ndarray:
    """Uniform joint angles within limits; continuous joints over several turns."""
    lo = np.where(np.isfinite(robot.lower), robot.lower, -3 * np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, 3 * np.pi)
    return rng.uniform(lo, hi)


# --- gesture problem specs (YAML) written into a test's folder ------------------------------


def batch_job(path: Path, name: str, **changes):
    """A batch job of the spec at ``path`` named ``name``, with ``a__b=value`` keys set."""
    from optgesture.batch import make_job
    from optgesture.spec.load import read_yaml

    data = read_yaml(path)
    for dotted, value in changes.items():
        node = data
        *head, last = dotted.split("__")
        for part in head:
            node = node.setdefault(part, {})
        node[last] = value
    data["name"] = name
    return make_job(name, data, f"{path} [{name}]", path.parent)


def write_yaml(folder: Path, text: str, name: str = "spec.yaml") -> Path:
    """Write a (dedented) YAML file into ``folder`` and return its path."""
    path = folder / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def check_spec(path: Path):
    """Load a spec and run every stage before the optimizer (what ``optgesture validate`` does).

    Returns the ordered goals; raises what the stages raise.
    """
    from optgesture import pipeline
    from optgesture.spec import load_spec

    loaded = load_spec(path)
    pipeline.speech_of(loaded)
    robot = pipeline.resolve_robot(loaded)
    obj = pipeline.place_object(loaded, robot)
    samples = pipeline.sample_object(loaded, obj, robot)
    return pipeline.make_goals(loaded, robot, obj, samples)


def is_one_line(text: str) -> bool:
    """True when ``text`` (an error message) is a single non-empty line."""
    return bool(text.strip()) and "\n" not in text.strip()


# A unit square in the z = 0 plane: seen from +x (the default view direction) it is a line.
FLAT_SQUARE_OBJ = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n"
# A tetrahedron (a closed solid, 4 vertices).
TETRAHEDRON_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
# One face whose three vertices coincide.
DEGENERATE_OBJ = "v 0.5 0.5 0.5\nv 0.5 0.5 0.5\nv 0.5 0.5 0.5\nf 1 2 3\n"


@dataclass(frozen=True)
class BadInput:
    """A gesture problem with one mistake, and how the library must report it.

    Attributes:
        id: test id.
        text: the spec's YAML.
        key: the dotted YAML key the error must name ("" when no key applies).
        mentions: substrings the one-line message must contain (the bad value, the choices).
        error: the exception type.
        files: extra files (name, content) next to the spec, e.g. meshes.

    """

    id: str
    text: str
    key: str
    mentions: tuple[str, ...] = ()
    error: type[Exception] = SpecError
    files: tuple[tuple[str, str | bytes], ...] = field(default_factory=tuple)

    def write(self, folder: Path) -> Path:
        """Write the spec (as ``spec.yaml``) and its extra files into ``folder``."""
        for name, content in self.files:
            if isinstance(content, bytes):
                (folder / name).write_bytes(content)
            else:
                (folder / name).write_text(content, encoding="utf-8")
        return write_yaml(folder, self.text)


SPHERE = "object: {primitive: sphere}\n"


def alias_bomb(levels: int = 9) -> str:
    """A YAML flow list of ``levels`` anchors, each nine aliases of the one before (9^levels
    values once expanded, 400 bytes as text)."""
    items = ["&a [x, x, x, x, x, x, x, x, x]"]
    for prev, name in zip("abcdefgh", "bcdefghi"[: levels - 1], strict=False):
        items.append(f"&{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    return "[" + ", ".join(items) + "]"


BAD_INPUTS: tuple[BadInput, ...] = (
    BadInput(
        "malformed_yaml",
        "object:\n  primitive: sphere\n  size: [1, 2\nsampling: {n: 4}\n",
        "",
        ("malformed YAML", "line 4"),
    ),
    BadInput("empty_file", "", "", ("empty",)),
    BadInput("comment_only", "# nothing here\n", "", ("empty",)),
    BadInput("top_level_list", "- object\n- sampling\n", "", ("mapping", "list")),
    BadInput(
        "duplicate_key",
        SPHERE + "sampling:\n  n: 4\n  n: 6\n",
        "sampling.n",
        ("duplicate", "line 4", "line 3"),
    ),
    BadInput("unknown_key", SPHERE + "robott: pr2\n", "robott", ("unknown key", "'robot'")),
    BadInput(
        "unknown_nested_key",
        SPHERE + "optimization:\n  wieghts: {position: 1.0}\n",
        "optimization.wieghts",
        ("unknown key", "'weights'"),
    ),
    BadInput(
        "unknown_weight",
        SPHERE + "optimization: {weights: {postion: 1.0}}\n",
        "optimization.weights.postion",
        ("unknown key", "position"),
    ),
    BadInput("n_not_a_number", SPHERE + "sampling: {n: many}\n", "sampling.n", ("'many'",)),
    BadInput("n_boolean", SPHERE + "sampling: {n: true}\n", "sampling.n", ("True",)),
    BadInput("n_zero", SPHERE + "sampling: {n: 0}\n", "sampling.n", ("got 0",)),
    BadInput("sampling_not_mapping", SPHERE + "sampling: 5\n", "sampling", ("mapping", "5")),
    BadInput(
        "size_negative", "object: {primitive: sphere, size: -0.2}\n", "object.size", ("-0.2",)
    ),
    BadInput("size_zero", "object: {primitive: sphere, size: 0}\n", "object.size", ("got 0",)),
    BadInput(
        "centre_nan",
        "object: {primitive: sphere, centre: [.nan, 0, 0.8]}\n",
        "object.centre[0]",
        ("finite", "nan"),
    ),
    BadInput(
        "alias_bomb_in_name",
        f"name: {alias_bomb()}\n" + SPHERE,
        "name[5][0]",
        ("aliases expand", "100000 values"),
    ),
    BadInput(
        "alias_bomb_in_params",
        f"object: {{primitive: box, params: {{x: {alias_bomb()}}}}}\n",
        "object.params.x[5][0]",
        ("aliases expand",),
    ),
    BadInput(
        "alias_in_its_own_anchor",
        "name: &loop [1, *loop]\n" + SPHERE,
        "name[1]",
        ("contains itself",),
    ),
    BadInput(
        "nested_too_deeply",
        "name: " + "[" * 40 + "]" * 40 + "\n" + SPHERE,
        "name" + "[0]" * 32,
        ("nested deeper than 32 levels",),
    ),
    BadInput(
        "centre_far_away",
        "object: {primitive: sphere, centre: [1.0e300, 0, 0.8]}\n",
        "object.centre[0]",
        ("less than or equal to 10", "1.0e300"),
    ),
    BadInput("size_huge", "object: {primitive: sphere, size: 1.0e308}\n", "object.size", ("5",)),
    BadInput(
        "size_infinite", "object: {primitive: sphere, size: .inf}\n", "object.size", ("finite",)
    ),
    BadInput(
        "rotation_huge",
        "object: {primitive: box, rotation_deg: [0, 1.0e300, 0]}\n",
        "object.rotation_deg[1]",
        ("360",),
    ),
    BadInput(
        "box_ratio_huge",
        "object: {primitive: box, params: {x: 1.0e300}}\n",
        "object.params.x",
        ("1000",),
    ),
    BadInput(
        "view_direction_huge",  # its norm overflowed: it became the zero vector
        SPHERE + "sampling: {view_direction: [1.0e300, 0, 0]}\n",
        "sampling.view_direction[0]",
        ("1000",),
    ),
    BadInput(
        "duration_a_day",
        SPHERE + "timing: {duration: 1.0e5}\n",
        "timing.duration",
        ("less than or equal to 120",),
    ),
    BadInput(
        "weight_huge",
        SPHERE + "optimization: {weights: {position: 1.0e300}}\n",
        "optimization.weights.position",
        ("1000000000",),
    ),
    BadInput(
        "viewer_far_away",
        SPHERE + "audience: {viewers: [{position: [2, 0, -1.0e300]}]}\n",
        "audience.viewers[0].position[2]",
        ("-10",),
    ),
    BadInput(
        "word_onset_huge",
        SPHERE + "timing: {words: [{word: ball, start: 0, end: 1.0e300}]}\n",
        "timing.words[0].end",
        ("1200",),
    ),
    BadInput(
        "centre_too_short",
        "object: {primitive: sphere, centre: [0.6, 0]}\n",
        "object.centre[2]",
        ("too short",),
    ),
    BadInput(
        "primitive_and_mesh",
        "object: {primitive: sphere, mesh: ball.obj}\n",
        "object",
        ("exactly one of 'primitive', 'mesh' or 'keyframes'",),
    ),
    BadInput(
        "neither_primitive_nor_mesh",
        "object: {size: 0.3}\n",
        "object",
        ("exactly one of 'primitive', 'mesh' or 'keyframes'",),
    ),
    BadInput("object_missing", "robot: pr2\n", "object", ("missing",)),
    BadInput("unknown_robot", "robot: r2d2\n" + SPHERE, "robot", ("r2d2", "baxter", "pr2")),
    BadInput(
        "missing_robot_config",
        "robot: robots/nothere.yaml\n" + SPHERE,
        "robot",
        ("not found", "nothere.yaml"),
    ),
    BadInput(
        "robot_name_with_markup",
        'robot: "[bold]r2d2"\n' + SPHERE,
        "robot",
        ("'[bold]r2d2'",),
    ),
    BadInput(
        "unknown_primitive",
        "object: {primitive: blob}\n",
        "object.primitive",
        ("'blob'", "box", "sphere", "torus"),
    ),
    BadInput(
        "unknown_primitive_param",
        "object: {primitive: box, params: {depth: 2}}\n",
        "object.params",
        ("'depth'", "x, y, z"),
    ),
    BadInput(
        "param_for_sphere",
        "object: {primitive: sphere, params: {radius: 2}}\n",
        "object.params",
        ("'radius'", "no parameters"),
    ),
    BadInput(
        "param_out_of_range",
        "object: {primitive: torus, params: {minor_ratio: 2}}\n",
        "object.params",
        ("minor_ratio", "2"),
    ),
    BadInput(
        "mesh_missing", "object: {mesh: missing.obj}\n", "object.mesh", ("missing.obj", "not found")
    ),
    BadInput(
        "mesh_garbage_glb",
        "object: {mesh: garbage.glb}\n",
        "object.mesh",
        ("garbage.glb", "cannot read"),
        files=(("garbage.glb", b"glTF\x02\x00\x00\x00 not a real glb \xff\xfe" * 4),),
    ),
    BadInput(
        "mesh_garbage_obj",
        "object: {mesh: garbage.obj}\n",
        "object.mesh",
        ("garbage.obj",),
        files=(("garbage.obj", b"\x00\x01\x02 garbage \xff\xfe\nf x y z\n" * 8),),
    ),
    BadInput(
        "mesh_unsupported_format",
        "object: {mesh: thing.xyz}\n",
        "object.mesh",
        ("thing.xyz", "obj", "stl"),
        files=(("thing.xyz", "1 2 3\n"),),
    ),
    BadInput(
        "mesh_empty",
        "object: {mesh: empty.obj}\n",
        "object.mesh",
        ("empty.obj", "empty"),
        files=(("empty.obj", ""),),
    ),
    BadInput(
        "mesh_degenerate",
        "object: {mesh: degenerate.obj}\n",
        "object.mesh",
        ("degenerate.obj", "degenerate"),
        files=(("degenerate.obj", DEGENERATE_OBJ),),
    ),
    BadInput(
        "mesh_nan_vertex",  # it was dropped with its faces: the tetrahedron became a triangle
        "object: {mesh: tetra.obj}\nsampling: {n: 8}\n",
        "object.mesh",
        ("tetra.obj", "1 of 4 vertices are not finite", "vertex 4 is (0, 0, nan)"),
        files=(("tetra.obj", TETRAHEDRON_OBJ.replace("v 0 0 1", "v 0 0 nan")),),
    ),
    BadInput(
        "mesh_inf_vertex",
        "object: {mesh: tetra.obj}\nsampling: {n: 8}\n",
        "object.mesh",
        ("tetra.obj", "not finite", "(0, 0, inf)"),
        files=(("tetra.obj", TETRAHEDRON_OBJ.replace("v 0 0 1", "v 0 0 inf")),),
    ),
    BadInput(
        "mesh_huge_coordinates",
        "object: {mesh: tetra.obj}\nsampling: {n: 8}\n",
        "object.mesh",
        ("tetra.obj", "too large"),
        files=(
            (
                "tetra.obj",
                TETRAHEDRON_OBJ.replace("v 1 0 0", "v 1e308 0 0").replace(
                    "v 0 1 0", "v -1e308 1 0"
                ),
            ),
        ),
    ),
    BadInput(
        "mesh_cleaned_to_one_triangle",  # two vertices coincide: three faces have no area
        "object: {mesh: tetra.obj}\nsampling: {n: 8}\n",
        "object.mesh",
        ("tetra.obj", "one triangle is left of its 4 faces"),
        files=(("tetra.obj", TETRAHEDRON_OBJ.replace("v 0 0 1", "v 0 1 0")),),
    ),
    BadInput(
        "n_odd_for_two_arms",
        SPHERE + "sampling: {n: 31}\n",
        "sampling.n",
        ("31", "N=30 or N=32"),
    ),
    BadInput(
        "n_one_tuple",
        SPHERE + "sampling: {mode: surface, n: 2}\n",
        "sampling.n",
        ("single 2-tuple", "use N >= 4"),
    ),
    BadInput(
        "n_one_knot_per_hand",
        SPHERE + "sampling: {n: 2}\n",
        "sampling.n",
        ("2 targets", "multiple of 2 hands, >= 4", "N=4"),
    ),
    BadInput(
        "tuple_wrong_length",
        SPHERE + "sampling: {n: 4}\ngoals: {tuples: [[0, 1], [2]]}\n",
        "goals.tuples",
        ("tuple 1", "1 indices"),
    ),
    BadInput(
        "tuple_duplicate_index",
        SPHERE + "sampling: {n: 4}\ngoals: {tuples: [[0, 1], [1, 2]]}\n",
        "goals.tuples",
        ("sample 1", "already used"),
    ),
    BadInput(
        "tuple_index_out_of_range",
        SPHERE + "sampling: {n: 4}\ngoals: {tuples: [[0, 1], [2, 9]]}\n",
        "goals.tuples",
        ("9", "out of range"),
    ),
    BadInput(
        "tuple_index_negative",
        SPHERE + "sampling: {n: 4}\ngoals: {tuples: [[0, 1], [-2, 3]]}\n",
        "goals.tuples[1][0]",
        ("-2",),
    ),
    BadInput(
        "order_not_permutation",
        SPHERE + "sampling: {n: 6}\ngoals: {order: [0, 0, 1]}\n",
        "goals.order",
        ("permutation", "missing [2]", "duplicated [0]"),
    ),
    BadInput(
        "order_out_of_range",
        SPHERE + "sampling: {n: 6}\ngoals: {order: [0, 1, 5]}\n",
        "goals.order",
        ("permutation", "out of range [5]"),
    ),
    BadInput(
        "order_unknown_word", SPHERE + "goals: {order: random}\n", "goals.order", ("'random'",)
    ),
    BadInput(
        "too_few_knots",
        SPHERE + "sampling: {n: 8}\noptimization: {knots: 3}\n",
        "optimization.knots",
        ("3 knots", "4 goal tuples"),
    ),
    BadInput(
        "flat_mesh_edge_on",
        "object: {mesh: flat.obj, rotation_deg: [0, 0, 0]}\n"
        "sampling: {mode: outline, n: 8, view_direction: [1, 0, 0]}\n",
        "sampling.view_direction",
        ("degenerate silhouette",),
        files=(("flat.obj", FLAT_SQUARE_OBJ),),
    ),
    BadInput(
        "targets_out_of_reach",
        "object: {primitive: sphere, centre: [3.0, 0, 0.8]}\n",
        "object.centre",
        ("32 of 32 targets", "left #0", "right #0", "and 27 more"),
        error=UnreachableTargetsError,
    ),
    BadInput(
        "viewer_inside_the_object",
        SPHERE + "audience:\n  viewers:\n    - position: [0.62, 0.0, 0.80]\n",
        "audience.viewers[0].position",
        ("inside the object",),
    ),
    BadInput(
        "viewer_inside_the_robot",
        SPHERE + "audience:\n  viewers:\n"
        "    - position: [2.0, 0.0, 1.5]\n    - position: [0.0, 0.0, 0.2]\n",
        "audience.viewers[1].position",
        ("inside the robot", "base_link"),
    ),
    BadInput(
        "legibility_weight_over_one",
        SPHERE + "legibility: {weight: 1.5}\n",
        "legibility.weight",
        ("1.5",),
    ),
    BadInput(
        "keyword_not_spoken",
        SPHERE + "timing: {utterance: 'This is a ball.', keyword: cube}\n",
        "timing.keyword",
        ("cube", "this, is, a, ball"),
    ),
    BadInput(
        "word_timings_out_of_order",
        SPHERE + "timing:\n  keyword: ball\n  words:\n"
        "    - {word: a, start: 0.5, end: 0.7}\n    - {word: ball, start: 0.6, end: 0.9}\n",
        "timing.words[1].start",
        ("out of order",),
    ),
    BadInput(
        "timing_profile_unknown",
        SPHERE + "timing: {profile: fast}\n",
        "timing.profile",
        ("'human'", "'optimal'", "fast"),
    ),
    BadInput(
        "comfort_velocity_above_one",
        SPHERE + "timing: {comfort: {velocity: 1.5}}\n",
        "timing.comfort.velocity",
        ("less than or equal to 1",),
    ),
    BadInput(
        "comfort_acceleration_zero",
        SPHERE + "timing: {comfort: {acceleration: 0}}\n",
        "timing.comfort.acceleration",
        ("greater than 0",),
    ),
    BadInput(
        "stroke_budget_zero",
        SPHERE + "timing: {stroke_budget: 0}\n",
        "timing.stroke_budget",
        ("greater than 0",),
    ),
    BadInput(
        "keyframe_without_a_hand",
        "object:\n  keyframes:\n    - [[0, 0.1, 0], [0, -0.1, 0]]\n    - [[0, 0.1, 0.1]]\n",
        "object.keyframes[1]",
        ("1 positions", "2 hands", "left, right"),
    ),
    BadInput(
        "one_keyframe",
        "object:\n  keyframes:\n    - [[0, 0.1, 0], [0, -0.1, 0]]\n",
        "object.keyframes",
        ("at least two keyframes, got 1",),
    ),
    BadInput(
        "unknown_technique",
        SPHERE + "depiction: {technique: sculpt}\n",
        "depiction.technique",
        ("sculpt", "'trace'", "'enclose'", "'mold'", "'points'"),
    ),
    BadInput(
        "trace_targets_not_per_hand",
        SPHERE + "sampling: {n: 7}\ndepiction: {technique: trace}\n",
        "sampling.n",
        ("7 targets", "multiple of 2"),
    ),
    BadInput(
        "trace_with_manual_tuples",
        SPHERE + "sampling: {n: 8}\ngoals: {tuples: [[0, 1], [2, 3], [4, 5], [6, 7]]}\n"
        "depiction: {technique: trace}\n",
        "goals.tuples",
        ("trace", "points and outline"),
    ),
    BadInput(
        "trace_narrower_than_the_hands",
        "object: {primitive: sphere, size: 0.06}\ndepiction: {technique: trace, hands: mirror}\n",
        "depiction.technique",
        ("narrower than the hands' separation",),
    ),
    BadInput(
        "enclose_wider_than_the_arms_span",
        "object: {primitive: box, size: 2.5, centre: [0.6, 0, 0.8], rotation_deg: [0, 0, 0]}\n"
        "sampling: {n: 24}\ndepiction: {technique: enclose}\n",
        "depiction.technique",
        ("2500 mm wide", "wider than the hands can be apart", "use trace"),
    ),
    BadInput(
        "enclose_seen_along_the_hands_line",
        SPHERE + "sampling: {n: 16, view_direction: [0, 1, 0]}\ndepiction: {technique: enclose}\n",
        "depiction.technique",
        ("looks along the line between the hands", "use trace"),
    ),
)


def write_robot_config(tmp_path: Path, edit, base: str = "pr2") -> Path:
    """A copy of a bundled robot config, changed by ``edit(cfg_dict)``, written to tmp_path."""
    import yaml

    cfg = yaml.safe_load((ROBOTS_DIR / f"{base}.yaml").read_text())
    edit(cfg)
    p = tmp_path / "robot.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
"""Under CI, optional parts (browser, softbank extra) must be there: their tests fail, not skip."""

HAVE_ICUB = importlib.util.find_spec("icub_models") is not None
needs_icub = pytest.mark.skipif(
    not HAVE_ICUB and not CI, reason='needs the icub extra: pip install -e ".[icub]"'
)
"""A test that loads iCub (its URDF comes from icub-models, the icub extra; CI installs it)."""


# --- a solved result re-verified with defects injected (verify/ tests) ----------------------


def separation_of(r) -> float:
    """The hand distance a result's optimization kept [m] (the spec's, else the robot's)."""
    d = r.loaded.spec.optimization.min_effector_distance
    return r.robot.config.min_effector_distance if d is None else d


def reverify(r, times=None, Q=None, V=None, A=None, goals=None, target_times=None, **kw):
    """:func:`optgesture.verify.verify` of a solved result, any part of it replaced.

    ``Q, V, A`` replace the timed samples, ``goals``/``target_times`` the result's; other
    keywords are :class:`~optgesture.verify.Tolerances` fields (``position_tol_mm`` and
    ``orientation_tol_deg`` spell ``position_mm`` and ``orientation_deg``), and
    ``image_projectors``. The defaults: 5 mm, no orientation threshold, the separation planned.
    """
    from optgesture.verify import Tolerances, verify

    tm = r.timed
    args = {
        "position_mm": 5.0,
        "orientation_deg": None,
        "min_effector_distance": separation_of(r),
        "requested_duration": None,
        "separation_target": separation_of(r) + r.path.stats.attempts[-1].separation_margin,
    }
    renamed = {"position_tol_mm": "position_mm", "orientation_tol_deg": "orientation_deg"}
    projectors = kw.pop("image_projectors", None)
    args.update({renamed.get(k, k): v for k, v in kw.items()})
    samples = replace(
        tm,
        times=tm.times if times is None else times,
        positions=tm.positions if Q is None else Q,
        velocities=tm.velocities if V is None else V,
        accelerations=tm.accelerations if A is None else A,
    )
    return verify(
        r.robot,
        samples,
        r.goals if goals is None else goals,
        r.target_times if target_times is None else target_times,
        Tolerances(**args),
        projectors,
    )


def failed(report) -> set[str]:
    """The names of a verification report's failed checks."""
    return {c.name for c in report.failures}


# --- reachable goals for the NLP (nlp/ tests) -----------------------------------------------


def reachable_goals(robot, M, seed=0, spread=0.25):
    """Goal tuples made by forward kinematics of random configurations near rest: reachable."""
    from optgesture.goals.goalset import GoalSet

    rng = np.random.default_rng(seed)
    pos, rot = np.empty((M, 2, 3)), np.empty((M, 2, 3, 3))
    for m in range(M):
        a = robot.clip(robot.rest + rng.uniform(-spread, spread, robot.nv))
        for e, T in enumerate(robot.frame_poses(a)):
            pos[m, e], rot[m, e] = T.translation, T.rotation
    normals = -np.einsum("mnij,nj->mni", rot, robot.approach_axes)
    return GoalSet(pos, rot, normals, np.arange(2 * M).reshape(M, 2))


def tracking_errors(robot, angles, goals, knots):
    """Each goal's position [m] and rotation [rad] errors at its knot (Pinocchio's FK)."""
    perr, aerr = [], []
    for m, k in enumerate(knots):
        for e, T in enumerate(robot.frame_poses(angles[k])):
            perr.append(np.linalg.norm(T.translation - goals.positions[m, e]))
            aerr.append(rotation_angle(T.rotation, goals.rotations[m, e]))
    return np.array(perr), np.array(aerr)


def nlp_context(robot, knots=3, tuples=(0, 2), orientation="axis", **structure):
    """The shared symbols of a small NLP (2 hands): its context, parameter layout and vector.

    Returns ``(context, layout, P)``: a term's expression is a function of
    ``ca.vec(context.angles)`` and ``P``, evaluated at ``layout.pack(...)``.
    """
    from optgesture.nlp.structure import Structure, parameter_layout
    from optgesture.nlp.terms import context

    s = Structure(str(robot.config_path), knots, 2, tuples, orientation, **structure)
    layout = parameter_layout(s, robot.nv)
    P, params = layout.symbols("p")
    return context(robot, s, params), layout, P
