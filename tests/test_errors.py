"""short_repr: a user value in a message, cut without rendering the whole of it."""

import random

import pytest

from optgesture.errors import short_repr


def _random_value(rng: random.Random, depth: int = 0):
    kind = rng.choice(["int", "float", "str", "none"] + ["list", "tuple", "dict"] * (depth < 4))
    if kind == "int":
        return rng.randint(-1000, 1000)
    if kind == "float":
        return rng.uniform(-10, 10)
    if kind == "str":
        return "".join(rng.choice("abc xyz[]{}:,") for _ in range(rng.randint(0, 12)))
    if kind == "none":
        return None
    items = [_random_value(rng, depth + 1) for _ in range(rng.randint(0, 5))]
    if kind == "list":
        return items
    if kind == "tuple":
        return tuple(items)
    return {f"k{i}": v for i, v in enumerate(items)}


@pytest.mark.parametrize("limit", [8, 20, 80])
def test_short_repr_is_repr_cut_at_the_limit(limit):
    rng = random.Random(limit)
    for _ in range(500):
        value = _random_value(rng)
        full = repr(value)
        expected = full if len(full) <= limit else full[: limit - 3] + "..."
        assert short_repr(value, limit) == expected


def test_short_repr_of_shared_nesting_does_not_expand_it():
    # what nine levels of nine YAML aliases construct: 9^9 leaves, 400 bytes of YAML
    value = ["x"] * 9
    for _ in range(8):
        value = [value] * 9
    shown = short_repr(value)  # repr(value) would be 3 GB
    assert len(shown) == 80 and shown.endswith("...")
    assert shown.startswith("[" * 9 + "'x', 'x'")


def test_short_repr_of_a_value_that_contains_itself():
    loop: list = [1]
    loop.append(loop)
    assert short_repr(loop) == repr(loop) == "[1, [...]]"
    d: dict = {}
    d["d"] = d
    assert short_repr(d) == repr(d)


def _bomb():
    value = ["x"] * 9
    for _ in range(8):
        value = [value] * 9
    return value


def test_library_messages_show_a_shared_structure_cut():
    """The library's own checks quote what they were given through short_repr."""
    import trimesh

    from optgesture.errors import OptGestureError
    from optgesture.goals.build import _check_manual_tuples
    from optgesture.shapes import make_primitive, normalize

    calls = [
        lambda: make_primitive("box", {"x": _bomb()}),
        lambda: normalize(trimesh.creation.box(), _bomb()),
        lambda: _check_manual_tuples([[_bomb(), 1]], 4, 2),
    ]
    for call in calls:
        with pytest.raises(OptGestureError) as info:
            call()
        text = str(info.value)
        assert "\n" not in text and len(text) < 200 and "[[[[" in text, text
