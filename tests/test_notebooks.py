"""The notebooks run from top to bottom, and what they print is what they claim."""

import json

import nbformat
import pytest
from nbclient import NotebookClient

from .utils import ROOT

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def run(path):
    nb = nbformat.read(path, as_version=4)
    NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}
    ).execute()
    text = []
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            assert out.get("output_type") != "error", out.get("evalue")
            if out.get("name") == "stdout":
                text.append(out["text"])
    lines = [ln for ln in "".join(text).splitlines() if ln.startswith("SUMMARY ")]
    assert len(lines) == 1, "the notebook prints one SUMMARY line"
    return json.loads(lines[0][len("SUMMARY ") :]), nb


def test_there_are_notebooks():
    assert {p.stem for p in NOTEBOOKS} >= {"quickstart", "tuning", "batch"}


def test_quickstart():
    summary, nb = run(ROOT / "notebooks" / "quickstart.ipynb")
    assert summary["verified"] is True
    assert summary["targets"] == 32
    assert summary["free_max_mm"] <= 1.0
    assert 0 < summary["html_mb"] <= 15
    assert summary["plots"] == ["joints.png", "paths.png", "speed.png", "viewer.png"]  # sorted
    images = [o for c in nb.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert images, "the viewer plot is displayed"


def test_tuning():
    summary, _ = run(ROOT / "notebooks" / "tuning.ipynb")
    err, length = summary["orientation_error_deg"], summary["joint_path_rad"]
    assert err[2] < err[1] < err[0]
    assert length[2] < length[1] < length[0]
    # the bundled weights (second of each sweep) verify
    assert summary["verified"][1] and summary["verified"][4]


def test_batch():
    summary, _ = run(ROOT / "notebooks" / "batch.ipynb")
    assert summary["problems"] == 4 and summary["verified"] == 4
    assert summary["skipped_again"] == 4  # the second run solved nothing
    # the sweep's stroke durations, each twice (two orientation weights)
    assert summary["strokes"] == pytest.approx([5.0, 5.0, 7.0, 7.0], abs=0.02)
    assert summary["trials"] == 4
    assert summary["reference_score"] == pytest.approx(1.0)
    assert summary["best_score"] <= 1.0
    first = "ball.n-12.duration-5.orientation-1"
    assert summary["warm_from"] == [None, first, first, first]
    assert summary["warm_verified"] == 4
    assert summary["iterations_warm"] < summary["iterations_cold"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_stored_without_outputs(path):
    """Notebooks are committed clean: outputs come from running them, not from the file."""
    nb = nbformat.read(path, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code")
