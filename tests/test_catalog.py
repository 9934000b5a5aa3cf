"""The object catalog: bundled entries, measures, user catalogs and their errors."""

from pathlib import Path

import numpy as np
import pytest

from optgesture.errors import CatalogError
from optgesture.front.catalog import load_catalog
from optgesture.front.catalog.catalog import BUNDLED, build_catalog

from .utils import DATA, write_yaml

EXTRA = DATA / "catalog" / "extra.yaml"


def test_bundled_catalog():
    c = load_catalog()
    assert len(c.entries) >= 12 and len(c.categories) >= 5
    reps = {r for e in c.entries for r in e.meshes}
    assert reps == {"form", "outline"}  # 3D meshes and 2D outlines
    for e in c.entries:
        for rep, mesh in e.meshes.items():
            assert np.isclose(mesh.extents.max(), 1.0)  # unit size; e.spec.size is the real one
            assert 0.0 <= e.complexity[rep] <= 1.0 and e.samples[rep].shape == (24, 3)


def test_complexity_orders_shapes():
    c = load_catalog()
    comp = {e.name: max(e.complexity.values()) for e in c.entries}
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
    assert c.names["bangle"].complexity["form"] == 0.30  # given, not measured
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
    assert np.isclose(mine.complexity["outline"], bundled.complexity["outline"], atol=0.05)
