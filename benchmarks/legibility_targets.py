"""How the gestures read: boundary F and identification on the bundled problems and real meshes.

Solves every ``problems/*.yaml`` as written, and every mesh of ``/work/shared/objects``
(or ``tests/data/objects``) as ``tests/test_real_meshes.py`` places it (PR2, 0.30 m, 24
points) in ``surface`` and ``outline`` mode, and prints per gesture the figures of
:mod:`optgesture.legibility.reading` (combined over the spec's audience): boundary F,
precision, recall (tolerance 5% of the projected size), the stroke's image-plane length over
the silhouette contour's, what the $P recognizer reads the trace as, the object's rank among
every candidate and among the primitives, and its margin.

Then the targets of issue 16 ("Gestures that read as the object"), as columns to judge later
work by: median F >= 0.85, no gesture below F 0.7, the object first among the primitives in
>= 90% of the gestures, the stroke at most 1.3x the traced contour's length. They are taken
over the gestures that draw the shape (trace, mold, the points and outline baselines): an
``enclose`` gesture shows the object's size, the hands still at two sides of its extent, so
its recall (and F) is low by design and it has no shape to identify; its row is judged by
the hands being on the outline (boundary precision >= 0.9), on a line of its own.

With ``--technique`` (repeatable, or ``all``), every problem and mesh is solved instead with
``depiction.technique`` set (``default``: as shipped, the problem as written and the mesh with
no technique, so ``auto``) (the problem's YAML otherwise as written; meshes with 24 targets),
where the technique applies: ``trace`` and ``auto`` always, ``enclose`` where ``auto`` would
choose it (silhouette narrower than the hands trace apart), ``mold`` for round or 3D objects
(sphere, cylinder, cone, torus, and the meshes in :data:`ROUND_MESHES`). Each row then adds the
share of all targets within ``verify.position_mm`` and the solve's wall time, and the targets
are given per technique, with the share of the targets within tolerance (>= 95%). ``--spec``
adds spec files to the problems (measured with ``--technique`` only).

Usage::

    python benchmarks/legibility_targets.py [--meshes DIR] [--no-meshes] [--only NAME ...]
        [--technique trace|enclose|mold|auto|all ...] [--spec FILE ...]

One solve per gesture (about 10-20 s each on a shared 2-core machine). Exit code 0 whatever
the figures.
"""

from __future__ import annotations

import argparse
import logging
import statistics
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402

import optgesture  # noqa: E402
from optgesture.depiction.choose import choose  # noqa: E402
from optgesture.errors import OptGestureError  # noqa: E402
from optgesture.pipeline.drawing import canvas_of  # noqa: E402
from optgesture.pipeline.scene import prepare_scene  # noqa: E402
from optgesture.spec import load_spec, spec_from_dict  # noqa: E402

SHARED = Path("/work/shared/objects")
TARGETS = {
    "median_f": 0.85,
    "min_f": 0.7,
    "first_share": 0.9,
    "length_ratio": 1.3,
    "held_precision": 0.9,
}
TECHNIQUES = ("default", "trace", "enclose", "mold", "auto")
#: Primitives and shared meshes with depth to mold (round or 3D, not flat or boxy).
ROUND = ("sphere", "cylinder", "cone", "torus")
ROUND_MESHES = ("sphere_smooth", "stone")


def gestures(meshes: Path | None) -> list[tuple[str, str, Any]]:
    """(name, mode, loaded spec) of every gesture measured."""
    out = []
    for path in sorted((ROOT / "problems").glob("*.yaml")):
        loaded = load_spec(path)
        s = loaded.spec
        out.append((loaded.name, s.depiction.technique or s.sampling.mode, loaded))
    for mesh in sorted(meshes.glob("*.obj")) if meshes else []:
        for mode in ("surface", "outline"):
            spec = {
                "robot": "pr2",
                "object": {"mesh": str(mesh), "size": 0.3},
                "sampling": {"mode": mode, "n": 24},
            }
            out.append((mesh.stem, mode, spec_from_dict(spec, source=mesh.name)))
    return out


def _applies(technique: str, loaded: Any, round_: bool) -> bool:
    """Whether the technique is measured on this gesture (see the module docstring)."""
    if technique == "default":
        return True
    if technique == "mold":
        return round_
    if technique != "enclose":
        return True
    try:
        scene = prepare_scene(loaded)  # the object turned to its view, as solve() draws it
        return choose(canvas_of(scene.loaded, scene.obj, scene.robot))[0] == "enclose"
    except OptGestureError:
        return True  # measured: its row shows the error


def technique_gestures(
    meshes: Path | None, techniques: list[str], extra: tuple[Path, ...] = ()
) -> list[tuple]:
    """(name, technique, loaded spec) of every gesture measured with a stroke technique."""
    specs = []
    for path in [*sorted((ROOT / "problems").glob("*.yaml")), *extra]:
        data = yaml.safe_load(path.read_text())
        prim = data.get("object", {}).get("primitive")
        specs.append((path.stem, data, path.name, path.parent, prim in ROUND))
    for mesh in sorted(meshes.glob("*.obj")) if meshes else []:
        data = {"robot": "pr2", "object": {"mesh": str(mesh), "size": 0.3}, "sampling": {"n": 24}}
        specs.append((mesh.stem, data, mesh.name, mesh.parent, mesh.stem in ROUND_MESHES))
    out = []
    for name, data, source, base, round_ in specs:
        for t in techniques:
            d = data  # default: as shipped (the problem as written; a mesh with no technique)
            if t != "default":
                d = {**data, "depiction": {**data.get("depiction", {}), "technique": t}}
            loaded = spec_from_dict(d, source=source, base_dir=base)
            if _applies(t, loaded, round_):
                out.append((name, t, loaded))
    return out


def measure(loaded: Any) -> dict[str, Any]:
    """The reading of one solved gesture (or why it has none)."""
    t0 = time.perf_counter()
    try:
        result = optgesture.solve(loaded)
    except OptGestureError as exc:
        return {"status": f"error: {str(exc)[:140]}"}
    m = result.report.metrics
    row = {k: m.get(k) for k in FIELDS}
    row["status"] = "verified" if result.verified else "unverified"
    if result.degradation:
        row["status"] += " (degraded)"
    row["time_s"] = time.perf_counter() - t0
    tol = result.loaded.spec.verify.position_mm
    errs = [t["position_error_mm"] for t in result.report.targets]
    row["n_targets"] = len(errs)
    row["within"] = sum(e <= tol for e in errs) / len(errs) if errs else None
    row["drew"] = (result.samples.depiction or "").split(":")[0]
    return row


FIELDS = (
    "boundary_f",
    "boundary_precision",
    "boundary_recall",
    "stroke_length_ratio",
    "identified_as",
    "true_rank",
    "true_rank_primitives",
    "identification_margin",
    "alike_shapes",
)


def _f(v: Any, spec: str = ".2f") -> str:
    return "-" if v is None else format(v, spec)


def table(rows: list[tuple[str, str, dict]], extra: bool = False) -> str:
    """The per-gesture table (markdown); ``extra``: targets within tolerance and wall time."""
    head = (
        f"| gesture | {'technique' if extra else 'mode'} | status | F | precision | recall "
        "| stroke / contour | reads as | rank (all) | rank (primitives) | margin | alike |"
    )
    head += " within tol | time [s] |" if extra else ""
    lines = [head, "|" + "---|" * (14 if extra else 12)]
    for name, mode, r in rows:
        if extra and r.get("drew") and r["drew"] != mode:
            mode = f"{mode} ({r['drew']})"
        line = (
            f"| {name} | {mode} | {r['status']} | {_f(r.get('boundary_f'))} "
            f"| {_f(r.get('boundary_precision'))} | {_f(r.get('boundary_recall'))} "
            f"| {_f(r.get('stroke_length_ratio'))} | {r.get('identified_as') or '-'} "
            f"| {_f(r.get('true_rank'), 'd')} | {_f(r.get('true_rank_primitives'), 'd')} "
            f"| {_f(r.get('identification_margin'), '+.2f')} | {r.get('alike_shapes') or ''} |"
        )
        if extra:
            line += f" {_f(r.get('within'), '.0%')} | {_f(r.get('time_s'), '.0f')} |"
        lines.append(line)
    return "\n".join(lines)


def targets(rows: list[dict], extra: bool = False) -> str:
    """The issue's targets against the measured figures (markdown); ``extra``: tolerance."""
    measured = [r for r in rows if r.get("boundary_f") is not None]
    if not measured:
        return "no gesture was measured"
    # a size gesture holds the extent (two points on the outline): it draws no shape to read
    held = [r for r in measured if r.get("drew") == "enclose"]
    done = [r for r in measured if r.get("drew") != "enclose"]
    ok = sum(r["status"] == "verified" for r in rows)
    checks = []
    if done:
        f = [r["boundary_f"] for r in done]
        first = sum(r["true_rank_primitives"] == 1 for r in done) / len(done)
        ratio = [r["stroke_length_ratio"] for r in done]
        short = sum(x <= TARGETS["length_ratio"] for x in ratio) / len(done)
        low = sum(x < TARGETS["min_f"] for x in f)
        checks += [
            ("median boundary F", f">= {TARGETS['median_f']}", f"{statistics.median(f):.2f}",
             statistics.median(f) >= TARGETS["median_f"]),
            ("gestures with F < 0.7", "0", f"{low} of {len(done)}", low == 0),
            ("object first among primitives", f">= {TARGETS['first_share']:.0%}", f"{first:.0%}",
             first >= TARGETS["first_share"]),
            ("stroke / contour length", f"<= {TARGETS['length_ratio']}x",
             f"median {statistics.median(ratio):.2f}x, max {max(ratio):.2f}x, {short:.0%} within",
             max(ratio) <= TARGETS["length_ratio"]),
            ("object first among all candidates", "(reported)",
             f"{sum(r['true_rank'] == 1 for r in done)} of {len(done)}", True),
            ("... and by a margin >= 0.05 (beyond the recognizer's noise)", "(reported)",
             f"{sum(r['identification_margin'] >= 0.05 for r in done)} of {len(done)}", True),
        ]  # fmt: skip
    if held:
        precision = [r["boundary_precision"] for r in held]
        checks.append(
            (f"enclose (size) gestures, {len(held)} (not in the shape rows): hands on the "
             "outline (boundary precision)", f">= {TARGETS['held_precision']}",
             f"min {min(precision):.2f}", min(precision) >= TARGETS["held_precision"])
        )  # fmt: skip
    if extra:
        within = [r["within"] for r in measured]
        share = sum(w * r["n_targets"] for w, r in zip(within, measured, strict=True))
        share /= sum(r["n_targets"] for r in measured)
        checks += [
            ("all targets within verify.position_mm", ">= 95%",
             f"{share:.1%} (worst gesture {min(within):.0%})", share >= 0.95),
            ("gestures solved and verified (no degradation)", "(reported)",
             f"{ok} of {len(rows)} ({len(rows) - len(measured)} not solved)", True),
        ]  # fmt: skip
    lines = ["| target | wanted | measured | met |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {'yes' if ok else 'no'} |" for a, b, c, ok in checks]
    return "\n".join(lines)


def main() -> None:
    """Solve, measure, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", type=Path, default=None, help="folder of OBJ meshes")
    ap.add_argument("--no-meshes", action="store_true", help="the bundled problems only")
    ap.add_argument("--only", nargs="*", default=None, help="gesture names to measure")
    ap.add_argument(
        "--spec",
        type=Path,
        action="append",
        default=[],
        help="a spec file measured as the problems are, with --technique (repeatable)",
    )
    ap.add_argument(
        "--technique",
        action="append",
        choices=(*TECHNIQUES, "all"),
        help="solve with this depiction.technique (repeatable; all: every one) instead",
    )
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    meshes = None
    if not args.no_meshes:
        meshes = args.meshes or (SHARED if SHARED.is_dir() else ROOT / "tests/data/objects")
    techniques = args.technique or []
    techniques = list(TECHNIQUES) if "all" in techniques else list(dict.fromkeys(techniques))
    if args.spec and not techniques:
        ap.error("--spec needs --technique")
    todo = (
        technique_gestures(meshes, techniques, tuple(args.spec)) if techniques else gestures(meshes)
    )
    rows = []
    for name, mode, loaded in todo:
        if args.only and name not in args.only:
            continue
        r = measure(loaded)
        rows.append((name, mode, r))
        print(f"{name} ({mode}): {r['status']}, F {_f(r.get('boundary_f'))}", file=sys.stderr)
    print(table(rows, extra=bool(techniques)))
    for t in techniques or [None]:
        print()
        if t is not None:
            print(f"targets, technique {t}:\n")
        print(targets([r for _, m, r in rows if t in (None, m)], extra=t is not None))


if __name__ == "__main__":
    main()
