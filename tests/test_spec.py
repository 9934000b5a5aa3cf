"""The gesture problem spec: defaults, JSON Schema, loading, YAML details and key paths."""

import importlib.util
import json
import math
from pathlib import Path

import pytest
import yaml

import optgesture
from optgesture.errors import SpecError
from optgesture.spec import (
    GestureSpec,
    LoadedSpec,
    json_schema,
    load_spec,
    spec_from_dict,
    spec_from_yaml,
)
from optgesture.spec.load import key_path
from optgesture.spec.object import ObjectSpec, SamplingSpec
from optgesture.spec.optimization import GoalsSpec, OptimizationSpec, WeightsSpec
from optgesture.spec.timing import TimingSpec
from optgesture.spec.verify import VerifySpec
from tests.utils import PROBLEMS, write_yaml

SPHERE = {"object": {"primitive": "sphere"}}
JSON_TYPES = {"object", "array", "string", "number", "integer", "boolean", "null"}
SUBMODELS = {
    "ObjectSpec": ObjectSpec,
    "SamplingSpec": SamplingSpec,
    "GoalsSpec": GoalsSpec,
    "OptimizationSpec": OptimizationSpec,
    "WeightsSpec": WeightsSpec,
    "TimingSpec": TimingSpec,
    "VerifySpec": VerifySpec,
}


def _error(data) -> SpecError:
    with pytest.raises(SpecError) as info:
        spec_from_dict(data)
    return info.value


# --- defaults -------------------------------------------------------------------------------


def test_defaults_fill_in():
    spec = GestureSpec.model_validate(SPHERE)
    assert spec.name is None
    assert spec.robot == "pr2"
    assert spec.object == ObjectSpec(primitive="sphere")
    assert spec.object.mesh is None and spec.object.params == {}
    assert spec.object.size is None and spec.object.centre is None
    assert spec.object.rotation_deg is None  # the viewpoint search turns it
    s = spec.sampling
    assert (s.mode, s.n, s.seed, s.view_direction) == (None, 32, 0, None)  # audience's
    assert spec.depiction.technique is None and spec.technique == "auto"
    g = spec.goals
    assert (g.grouping, g.tuples, g.order) == ("auto", None, "auto")
    o = spec.optimization
    assert o.knots is None and o.min_effector_distance is None
    assert (o.orientation, o.warm_start) == ("axis", "rest")
    assert o.weights == WeightsSpec()
    # solver tuning (weights, margins, tolerance) is checked against the model's own defaults
    for field, info in OptimizationSpec.model_fields.items():
        assert getattr(o, field) == info.get_default(call_default_factory=True), field
    assert (spec.timing.duration, spec.timing.rate) == (None, 200.0)
    assert (spec.verify.position_mm, spec.verify.orientation_deg) == (5.0, None)
    assert spec.verify.rate == 500.0
    for name in ("sampling", "goals", "optimization", "timing", "verify"):
        assert getattr(spec, name) == type(getattr(spec, name))()


def test_partial_sections_keep_other_defaults():
    spec = spec_from_dict({**SPHERE, "optimization": {"weights": {"rest": 0.5}}}).spec
    assert spec.optimization.weights.rest == 0.5
    assert spec.optimization.weights.position == WeightsSpec().position
    assert spec.optimization.max_iterations == OptimizationSpec().max_iterations


def test_spec_is_frozen():
    spec = GestureSpec.model_validate(SPHERE)
    with pytest.raises(Exception):  # noqa: B017 - pydantic's frozen-instance error
        spec.sampling.n = 4  # type: ignore[misc]


def test_resolved_spec_round_trips_through_json():
    spec = spec_from_dict(
        {**SPHERE, "goals": {"order": [1, 0]}, "sampling": {"view_direction": [0, 2, 0]}}
    ).spec
    dumped = json.loads(json.dumps(spec.model_dump(mode="json")))
    assert spec_from_dict(dumped).spec == spec


# --- JSON Schema ----------------------------------------------------------------------------


def _resolve(schema: dict, node: dict) -> dict:
    ref = node.get("$ref")
    if ref is None:
        return node
    assert ref.startswith("#/$defs/"), ref
    return schema["$defs"][ref.removeprefix("#/$defs/")]


def _walk(node, path=()):
    """Every schema node (dict) with its path; property names are not schema keywords."""
    if isinstance(node, dict):
        yield path, node
        for k, v in node.items():
            if k in ("properties", "$defs"):
                for name, sub in v.items():
                    yield from _walk(sub, (*path, k, name))
            elif k not in ("default", "const", "enum"):  # data, not schema
                yield from _walk(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _walk(v, (*path, i))


def test_json_schema_is_json_and_covers_every_property():
    schema = json_schema()
    assert optgesture.json_schema() == schema
    assert json.loads(json.dumps(schema, allow_nan=False)) == schema
    assert schema["type"] == "object"
    assert schema["additionalProperties"] is False
    assert set(schema["properties"]) == set(GestureSpec.model_fields)
    assert schema["required"] == ["object"]
    for name, info in GestureSpec.model_fields.items():
        node = _resolve(schema, schema["properties"][name])
        model = info.annotation
        if isinstance(model, type) and issubclass(model, optgesture.GestureSpec.__base__):
            assert set(node["properties"]) == set(model.model_fields), name
            assert node["additionalProperties"] is False
    for name, model in SUBMODELS.items():
        assert set(schema["$defs"][name]["properties"]) == set(model.model_fields)


def test_json_schema_structure():
    schema = json_schema()
    keywords = {
        "$defs", "$ref", "additionalProperties", "anyOf", "const", "default", "description",
        "enum", "exclusiveMinimum", "items", "maxItems", "maximum", "minItems", "minimum",
        "oneOf", "prefixItems", "properties", "required", "title", "type",
    }  # fmt: skip
    for path, node in _walk(schema):
        assert set(node) <= keywords, (path, set(node) - keywords)  # no pydantic-only "ge"
        if "$ref" in node:
            _resolve(schema, node)
        if "type" in node:
            types = node["type"] if isinstance(node["type"], list) else [node["type"]]
            assert set(types) <= JSON_TYPES
    defs = schema["$defs"]
    n = defs["SamplingSpec"]["properties"]["n"]
    assert (n["type"], n["minimum"], n["maximum"], n["default"]) == ("integer", 1, 4096, 32)
    mode = defs["SamplingSpec"]["properties"]["mode"]
    assert {"enum": ["surface", "outline"], "type": "string"} in mode["anyOf"]
    assert {"type": "null"} in mode["anyOf"] and mode["default"] is None  # unset: technique
    size = defs["ObjectSpec"]["properties"]["size"]
    assert {"type": "number", "exclusiveMinimum": 0, "maximum": 5.0} in size["anyOf"]
    order = defs["GoalsSpec"]["properties"]["order"]
    assert order["default"] == "auto"
    assert {"const": "auto", "type": "string"} in (order.get("oneOf") or order.get("anyOf"))
    # defaults in the schema are the model's defaults
    for name, model in SUBMODELS.items():
        for field, info in model.model_fields.items():
            prop = defs[name]["properties"][field]
            if not info.is_required() and "default" in prop:
                default = info.get_default()
                if hasattr(default, "model_dump"):
                    default = default.model_dump(mode="json")
                elif isinstance(default, tuple):
                    default = list(default)
                assert prop["default"] == default, (name, field)


@pytest.mark.skipif(importlib.util.find_spec("jsonschema") is None, reason="needs jsonschema")
def test_json_schema_validates_specs():
    import jsonschema

    schema = json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    # (not the raw YAML: PyYAML reads 1.0e5 as a string, which the spec model converts)
    reference = load_spec(PROBLEMS / "pr2_ball.yaml").spec.model_dump(mode="json")
    validator.validate(reference)
    validator.validate(SPHERE)
    validator.validate({**SPHERE, "goals": {"order": [1, 0], "tuples": [[0, 1], [2, 3]]}})
    for bad in (
        {},
        {**SPHERE, "robott": "pr2"},
        {**SPHERE, "sampling": {"n": 0}},
        {**SPHERE, "optimization": {"wieghts": {}}},
        {"object": {"primitive": "sphere", "size": -1}},
        {**SPHERE, "goals": {"order": "random"}},
    ):
        assert not validator.is_valid(bad), bad


# --- normalization and validation -------------------------------------------------------------


def test_view_direction_is_normalized():
    spec = spec_from_dict({**SPHERE, "sampling": {"view_direction": [3, 4, 0]}}).spec
    assert spec.sampling.view_direction == pytest.approx((0.6, 0.8, 0.0))
    assert math.isclose(sum(c * c for c in spec.sampling.view_direction), 1.0)
    spec = spec_from_dict({**SPHERE, "sampling": {"view_direction": [0, 0, -1e-3]}}).spec
    assert spec.sampling.view_direction == pytest.approx((0.0, 0.0, -1.0))


def test_zero_view_direction_rejected():
    exc = _error({**SPHERE, "sampling": {"view_direction": [0, 0, 0]}})
    assert exc.key == "sampling.view_direction"
    assert "non-zero" in exc.reason and "[0, 0, 0]" in exc.reason


@pytest.mark.parametrize(
    "data, key",
    [
        ({**SPHERE, "sampling": {"n": True}}, "sampling.n"),
        ({**SPHERE, "sampling": {"n": 3.5}}, "sampling.n"),
        ({**SPHERE, "sampling": {"seed": False}}, "sampling.seed"),
        ({"object": {"primitive": "sphere", "size": True}}, "object.size"),
        ({"object": {"primitive": "sphere", "size": float("inf")}}, "object.size"),
        ({"object": {"primitive": "sphere", "centre": [0, float("nan"), 1]}}, "object.centre[1]"),
        ({**SPHERE, "goals": {"tuples": [[True, 1]]}}, "goals.tuples[0][0]"),
        ({**SPHERE, "timing": {"duration": float("inf")}}, "timing.duration"),
        ({**SPHERE, "timing": {"rate": 50}}, "timing.rate"),
        ({**SPHERE, "verify": {"rate": 10_000}}, "verify.rate"),
        ({**SPHERE, "optimization": {"knots": 1}}, "optimization.knots"),
        ({**SPHERE, "optimization": {"orientation": "roll"}}, "optimization.orientation"),
        (
            {**SPHERE, "optimization": {"weights": {"position": -1}}},
            "optimization.weights.position",
        ),
        (
            {**SPHERE, "optimization": {"weights": {"phase_path": -1}}},
            "optimization.weights.phase_path",
        ),
        ({**SPHERE, "sampling": {"mode": "volume"}}, "sampling.mode"),
        ({**SPHERE, "goals": {"grouping": "random"}}, "goals.grouping"),
        ({**SPHERE, "robot": 5}, "robot"),
        ({"object": None}, "object"),
        ({"object": {"mesh": "a.obj", "params": {"x": 1}}}, "object"),
    ],
)
def test_invalid_values(data, key):
    exc = _error(data)
    assert exc.key == key
    assert "\n" not in str(exc)


def test_numbers_are_numbers():
    spec = spec_from_dict({"object": {"primitive": "box", "size": 1, "params": {"x": 2}}}).spec
    assert spec.object.size == 1.0 and isinstance(spec.object.size, float)
    assert spec.object.params == {"x": 2.0}


# --- loading --------------------------------------------------------------------------------


def test_load_reference_problem():
    loaded = load_spec(PROBLEMS / "pr2_ball.yaml")
    assert isinstance(loaded, LoadedSpec)
    assert loaded.source == str(PROBLEMS / "pr2_ball.yaml")
    assert loaded.base_dir == PROBLEMS.resolve()
    assert loaded.name == "pr2_ball"
    s = loaded.spec
    assert (s.robot, s.object.primitive, s.object.size) == ("pr2", "sphere", 0.30)
    assert s.object.centre == (0.60, 0.0, 0.79)
    assert (s.sampling.mode, s.sampling.n, s.sampling.seed) == (None, 32, 0)
    assert (s.depiction.technique, s.technique) == (None, "auto")
    assert s.verify.position_mm == 5.0


def test_name_defaults_to_file_stem(tmp_path):
    path = write_yaml(tmp_path, "object: {primitive: sphere}\n", name="my_gesture.yaml")
    assert load_spec(path).name == "my_gesture"
    assert load_spec(str(path)).source == str(path)
    assert spec_from_dict(SPHERE).name == "gesture"
    assert spec_from_dict({**SPHERE, "name": "wave"}, source="x.yaml").name == "wave"


def test_spec_from_yaml_and_dict():
    text = "name: ball\nobject: {primitive: sphere, size: 0.2}\nsampling: {n: 8}\n"
    a = spec_from_yaml(text)
    b = spec_from_dict(yaml.safe_load(text))
    assert a.spec == b.spec
    assert a.source == b.source == "<spec>"
    assert a.base_dir == b.base_dir == Path.cwd()
    c = spec_from_yaml(text, source="inline.yaml", base_dir=Path("/tmp"))
    assert (c.source, c.base_dir, c.spec) == ("inline.yaml", Path("/tmp"), a.spec)
    assert optgesture.spec_from_yaml is spec_from_yaml
    assert optgesture.spec_from_dict is spec_from_dict


@pytest.mark.parametrize(
    "text, reason",
    [("", "empty"), ("# only a comment\n", "empty"), ("- 1\n", "mapping"), ("42\n", "mapping")],
)
def test_spec_from_yaml_needs_a_mapping(text, reason):
    with pytest.raises(SpecError) as info:
        spec_from_yaml(text, source="inline.yaml")
    assert (info.value.source, info.value.key) == ("inline.yaml", "")
    assert reason in info.value.reason


# --- YAML details ---------------------------------------------------------------------------


def test_duplicate_top_level_key_rejected():
    with pytest.raises(SpecError) as info:
        spec_from_yaml("object: {primitive: sphere}\nobject: {primitive: box}\n")
    assert info.value.key == "object"
    assert "duplicate key" in info.value.reason and "line 2" in info.value.reason


def test_duplicate_nested_key_rejected():
    text = (
        "object: {primitive: sphere}\noptimization:\n  weights:\n    position: 1\n    position: 2\n"
    )
    with pytest.raises(SpecError) as info:
        spec_from_yaml(text)
    assert info.value.key == "optimization.weights.position"
    assert info.value.reason == "duplicate key (line 5; first given on line 4)"


def test_duplicate_key_in_a_list_item_rejected():
    with pytest.raises(SpecError) as info:
        spec_from_yaml("object: {primitive: sphere}\ngoals:\n  tuples: [[0, 1], {a: 1, a: 2}]\n")
    assert info.value.key == "goals.tuples[1].a"


def test_same_key_in_different_mappings_is_fine():
    spec = spec_from_yaml(
        "object: {primitive: sphere}\ntiming: {rate: 300}\nverify: {rate: 600}\n"
    ).spec
    assert (spec.timing.rate, spec.verify.rate) == (300.0, 600.0)


def test_yaml_anchors_and_merge_keys():
    # '<<' merges are standard YAML; an explicit key overrides a merged one (not a duplicate)
    text = "object: {primitive: sphere}\ntiming: &t {rate: 300}\nverify:\n  <<: *t\n  rate: 600\n"
    spec = spec_from_yaml(text).spec
    assert (spec.timing.rate, spec.verify.rate) == (300.0, 600.0)


def test_yaml_is_loaded_safely():
    with pytest.raises(SpecError) as info:
        spec_from_yaml("object: !!python/object/apply:os.system ['true']\n")
    assert "malformed YAML" in info.value.reason


# --- key paths ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "loc, key",
    [
        (("optimization", "weights", "position"), "optimization.weights.position"),
        (("goals", "tuples", 1, 0), "goals.tuples[1][0]"),
        (("sampling", "view_direction", 2), "sampling.view_direction[2]"),
        (("object",), "object"),
        ((), ""),
    ],
)
def test_key_path_rendering(loc, key):
    assert key_path(loc) == key


def test_key_path_follows_the_data():
    data = {"goals": {"order": [0, "x"]}, "object": {"params": {1: 2.0}}}
    assert key_path(("goals", "order", "list", 1), data) == "goals.order[1]"
    assert key_path(("goals", "order", "literal['auto']"), data) == "goals.order"
    assert key_path(("object", "params", 1), data) == "object.params.1"
    assert key_path(("goals", "tuples"), data) == "goals.tuples"  # missing: rendered as is


@pytest.mark.parametrize(
    "data, key",
    [
        (
            {**SPHERE, "optimization": {"weights": {"position": -1.0}}},
            "optimization.weights.position",
        ),
        ({**SPHERE, "goals": {"tuples": [[0, 1], [-1, 2]]}}, "goals.tuples[1][0]"),
        ({**SPHERE, "goals": {"tuples": [[0, 1], [2, "x"]]}}, "goals.tuples[1][1]"),
        ({**SPHERE, "goals": {"order": [0, "x", 1]}}, "goals.order[1]"),
        ({**SPHERE, "goals": {"order": "random"}}, "goals.order"),
        ({**SPHERE, "goals": {"order": 5}}, "goals.order"),
        ({**SPHERE, "sampling": {"view_direction": [1, 0]}}, "sampling.view_direction[2]"),
        ({"object": {"primitive": "box", "params": {"x": "wide"}}}, "object.params.x"),
        ({**SPHERE, "optimization": {"weights": {"speed": 1}}}, "optimization.weights.speed"),
    ],
)
def test_error_key_paths(data, key):
    exc = _error(data)
    assert exc.key == key
    assert str(exc).startswith(f"<spec>: {key}: ")


def test_every_number_of_the_schema_is_bounded():
    """Every number a spec holds has a lower and an upper bound (size: 1e308 is refused at
    object.size, not where it overflows)."""
    unbounded = []

    def walk(node, path):
        if isinstance(node, dict):
            if node.get("type") in ("number", "integer"):
                low = "minimum" in node or "exclusiveMinimum" in node
                high = "maximum" in node or "exclusiveMaximum" in node
                if not (low and high):
                    unbounded.append(path)
            for key, value in node.items():
                walk(value, f"{path}/{key}")
        elif isinstance(node, list):
            for i, value in enumerate(node):
                walk(value, f"{path}[{i}]")

    walk(json_schema(), "")
    assert unbounded == []
