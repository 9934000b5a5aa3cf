"""The object catalog: bundled entries, measures, user catalogs and their errors."""

from pathlib import Path

import numpy as np
import pytest

from optgesture.errors import CatalogError, UnknownNameError
from optgesture.front.catalog.catalog import BUNDLED, build_catalog, load_catalog
from optgesture.front.catalog.lexicon import lexicon_words

from .utils import DATA, write_yaml

EXTRA = DATA / "catalog" / "extra.yaml"


def test_bundled_catalog():
    c = load_catalog()
    assert len(c.entries) >= 12 and len(c.categories) >= 5
    reps = {r for e in c.entries for r in e.meshes}
    assert reps == {"form", "outline"}  # 3D meshes and 2D outlines
    for e in c.entries:
        for rep in e.representations:
            if rep.mesh is not None:  # unit size; e.spec.size is the real one
                assert np.isclose(rep.mesh.extents.max(), 1.0)
                assert rep.samples.shape == (24, 3)
            assert 0.0 <= rep.complexity <= 1.0
            assert not rep.samples.flags.writeable  # the catalog is cached


def test_complexity_orders_shapes():
    c = load_catalog()
    comp = {e.name: max(r.complexity for r in e.representations) for e in c.entries}
    assert comp["cube"] < comp["basketball"] < comp["star"]  # corners, curves, concavity
    assert comp["star"] > 0.3  # 10 corners and half its hull empty


def test_outlines_face_the_viewer():
    star = load_catalog().names["star"]
    slab = star.meshes["outline"]
    assert slab.extents[0] < 0.05  # a thin slab along x, the default view direction
    assert np.isclose(slab.extents[1:].max(), 1.0)


def test_user_catalog_merges():
    c = load_catalog([EXTRA])
    assert {"badge", "bangle", "giant ring", "pebble"} <= {e.name for e in c.entries}
    assert c.names["medal"].name == "badge" and set(c.names["badge"].meshes) == {"form", "outline"}
    assert c.names["bangle"].representation("form").complexity == 0.30  # given, not measured
    assert len(c.entries) == len(load_catalog().entries) + 4


def _bad(tmp_path: Path, text: str, files=()) -> CatalogError:
    for name, content in files:
        (tmp_path / name).write_text(content)
    path = write_yaml(tmp_path, text, "cat.yaml")
    with pytest.raises(CatalogError) as exc:
        build_catalog([BUNDLED, path])
    assert str(path) in str(exc.value) and "\n" not in str(exc.value)
    return exc.value


def test_duplicate_name(tmp_path):
    e = _bad(
        tmp_path,
        "objects:\n  - {name: ring2, category: x, form: {primitive: sphere}, "
        "size: 0.2, aliases: [basketball]}\n",
    )
    assert e.key == "objects[0].aliases[0]" and "basketball" in str(e)


def test_missing_mesh(tmp_path):
    e = _bad(tmp_path, "objects:\n  - {name: a, category: x, form: {mesh: nope.obj}, size: 0.2}\n")
    assert e.key == "objects[0].form.mesh" and "not found" in str(e)


def test_bad_size(tmp_path):
    e = _bad(
        tmp_path, "objects:\n  - {name: a, category: x, form: {primitive: sphere}, size: -1}\n"
    )
    assert e.key == "objects[0].size"


def test_unknown_primitive(tmp_path):
    e = _bad(tmp_path, "objects:\n  - {name: a, category: x, form: {primitive: blob}, size: 0.2}\n")
    assert e.key == "objects[0].form.primitive" and "sphere" in str(e)


def test_no_shape(tmp_path):
    e = _bad(tmp_path, "objects:\n  - {name: a, category: x, size: 0.2}\n")
    assert e.key.startswith("objects[0]") and "form" in str(e)


def test_unreadable_outline(tmp_path):
    e = _bad(
        tmp_path,
        "objects:\n  - {name: a, category: x, outline: o.svg, size: 0.2}\n",
        files=[("o.svg", "<svg xmlns='http://www.w3.org/2000/svg'></svg>")],
    )
    assert e.key == "objects[0].outline"


def test_dxf_outline(tmp_path):
    """A user's outline as DXF (written here by trimesh from the bundled star)."""
    import trimesh

    star = trimesh.load(BUNDLED.parent / "star.svg")
    (tmp_path / "star.dxf").write_bytes(trimesh.path.exchange.dxf.export_dxf(star).encode())
    path = write_yaml(
        tmp_path,
        "objects:\n  - {name: dxf star, category: star, outline: star.dxf, size: 0.3}\n",
        "cat.yaml",
    )
    c = build_catalog([BUNDLED, path])
    mine, bundled = c.names["dxf star"], c.names["star"]
    mine_c, bundled_c = (e.representation("outline").complexity for e in (mine, bundled))
    assert np.isclose(mine_c, bundled_c, atol=0.05)


def test_ragged_keyframes(tmp_path):
    # two hands in one keyframe, one in the next: numpy's ragged array was a traceback
    e = _bad(
        tmp_path,
        "objects:\n  - {name: a, category: x, size: 0.2, "
        "use: {keyframes: [[[0, 0, 0], [0, 0, 0]], [[0, 0, 0]]]}}\n",
    )
    assert e.key == "objects[0].use.keyframes" and "as many positions" in str(e)


def test_cached_catalog_is_read_only():
    c = load_catalog()
    with pytest.raises(TypeError):
        c.names["ball"] = c.names["basketball"]  # type: ignore[index]
    with pytest.raises(TypeError):
        c.words["orb"] = "box"  # type: ignore[index]
    assert load_catalog().words["orb"] == "ball"


def test_representation_of_an_unknown_kind():
    star = load_catalog().names["star"]
    assert [r.kind for r in star.representations] == ["outline"]
    with pytest.raises(UnknownNameError) as exc:
        star.representation("form")
    assert "catalog object 'star'" in str(exc.value) and "outline" in str(exc.value)


def test_lexicon_words_name_bundled_categories():
    words = lexicon_words()
    assert words["orb"] == "ball" and words["crate"] == "box"
    assert set(words.values()) <= set(load_catalog().categories)
    with pytest.raises(TypeError):
        words["orb"] = "box"  # type: ignore[index]
