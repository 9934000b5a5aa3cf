"""How human the hands' motion is: the power law, SPARC, limit shares on the bundled problems.

Solves every ``problems/*.yaml`` (``--quick``: pr2_ball, pr2_box_outline, pr2_torus) with each
timing profile asked for, round-robin per problem so that a change in load affects them alike,
and "This is a ball, round and smooth." through :func:`optgesture.front.say.choose` and
:func:`optgesture.front.say.gesture_spec` (PR2). Per solve it prints the motion figures of
:mod:`optgesture.timing.motion` (``verification.metrics``, the worst hand's): the stroke's
duration, the power-law exponent and r, SPARC, speed peaks, the corner stops, the stroke's
peak joint velocity and acceleration as shares of the limits, the whole trajectory's peak
acceleration share, the comfort limits (``comfort_velocity`` / ``comfort_acceleration``, the
fractions of the limits a human profile keeps to, where the result has them), the
dimensionless jerk and the retime stage's wall time; a profile other than ``optimal`` also
gets its stroke duration and retime time as ratios of ``optimal``'s on the same problem, in
the same run.

Then issue 17's targets, per profile, with met / missed:

- the power-law exponent in [-0.40, -0.25] with |r| >= 0.7 on the tracing strokes (the
  ``trace`` technique's; an ill-posed fit is listed apart);
- SPARC >= -2.0 on the strokes without corner stops (``Result.samples.stops`` empty);
- the peak acceleration within the comfort limit (where the result names one);
- the say gesture traced with the technique's full curve set (``Result.degradation`` empty);
- problems/pr2_ball.yaml's stroke (the 0.3 m ball, PR2) <= 2.0 s;
- the retime stage of the default profile <= 1.5x ``optimal``'s, summed over the problems.

``--profile human`` / ``optimal`` solve with ``timing.profile`` set; ``both`` (the default)
solves with each. Before ``TimingSpec`` has the ``profile`` field, the override is not passed
(every solve is today's optimal timing, the rows say ``as written``) and ``both`` solves each
problem twice: the retime ratio is then the run-to-run noise.

Usage::

    python benchmarks/timing_targets.py [--profile human|optimal|both] [--quick]
        [--repeats N] [--cache-dir DIR]

One untimed warm-up solve first (imports, first calls: the first retime took 0.7 s, the
next 0.05 s). ``--repeats N`` solves each N times and takes the retime time's median (the
figures are deterministic). About 1-8 s per solve on a shared 2-core machine (a default run:
2 x 12 solves, about a minute and a half). Exit code 0 whatever the figures.
"""

from __future__ import annotations

import argparse
import logging
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402
from common import cache_folder, machine, print_footer, run_main  # noqa: E402

import optgesture  # noqa: E402
from optgesture.errors import OptGestureError  # noqa: E402
from optgesture.front.say import choose, gesture_spec  # noqa: E402
from optgesture.robot.model import load_robot  # noqa: E402
from optgesture.spec import spec_from_dict  # noqa: E402
from optgesture.spec.timing import TimingSpec  # noqa: E402

QUICK = ("pr2_ball", "pr2_box_outline", "pr2_torus")
SAY = "This is a ball, round and smooth."
EXPONENT = (-0.40, -0.25)
MIN_R = 0.7
MIN_SPARC = -2.0
BALL_STROKE = 2.0  # [s]
RETIME_RATIO = 1.5
HAS_PROFILE = "profile" in TimingSpec.model_fields
DEFAULT = str(TimingSpec.model_fields["profile"].default) if HAS_PROFILE else "optimal"


def with_profile(data: dict[str, Any], profile: str) -> dict[str, Any]:
    """The spec with ``timing.profile`` set, where the schema has it (else as written)."""
    if not HAS_PROFILE:
        return data
    return {**data, "timing": {**(data.get("timing") or {}), "profile": profile}}


def problems(quick: bool, folder: Path) -> list[tuple[str, dict[str, Any], Path]]:
    """(name, spec data, folder) of each problem measured; the say gesture last.

    Args:
        quick: only :data:`QUICK`'s problems (and the say gesture).
        folder: where the say gesture's spec writes an outline's mesh, if it has one.

    """
    out = []
    for path in sorted((ROOT / "problems").glob("*.yaml")):
        if not quick or path.stem in QUICK:
            out.append((path.stem, yaml.safe_load(path.read_text()), path.parent))
    robot = load_robot("pr2")
    out.append(("say: ball", gesture_spec(choose(SAY, robot), robot, folder=folder), folder))
    return out


def measure(
    name: str, data: dict[str, Any], folder: Path, profile: str, repeats: int = 1
) -> dict[str, Any]:
    """One solve's motion figures (or why it has none); the retime time the median of repeats."""
    loaded = spec_from_dict(with_profile(data, profile), source=f"{name}.yaml", base_dir=folder)
    t0 = time.perf_counter()
    try:
        result = optgesture.solve(loaded)
        retimes = [result.stage_times.get("retime", math.nan)]
        for _ in range(repeats - 1):  # the same solve again (deterministic): its stage times
            retimes.append(optgesture.solve(loaded).stage_times.get("retime", math.nan))
    except OptGestureError as exc:
        return {"status": f"error: {str(exc).splitlines()[0][:120]}"}
    m = result.report.metrics
    row: dict[str, Any] = dict(m)
    row["status"] = "verified" if result.verified else "unverified"
    row["degraded"] = len(result.degradation)
    if result.degradation:
        row["status"] += " (degraded)"
    row["drew"] = (result.samples.depiction or "points").split(":")[0]
    row["stops"] = len(result.samples.stops)
    row["retime_s"] = statistics.median(retimes)
    row["time_s"] = (time.perf_counter() - t0) / repeats
    row["profile"] = getattr(result.loaded.spec.timing, "profile", "as written")
    return row


def _f(v: Any, spec: str = ".2f") -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return format(v, spec)


def table(rows: list[tuple[str, str, dict]], base: dict[str, dict]) -> str:
    """The per-solve table (markdown); ratios against ``base`` (the optimal rows by problem)."""
    head = (
        "| problem | profile | status | drew | stroke [s] | x optimal | exponent | r | SPARC "
        "| peaks | stops | stroke vel | stroke acc | peak acc | comfort vel / acc | DLJ "
        "| retime [s] | x optimal |"
    )
    lines = [head, "|" + "---|" * 18]
    for name, profile, r in rows:
        b = base.get(name) if profile != "optimal" else None

        def ratio(key: str, r: dict = r, b: dict | None = b) -> str:
            if not b or key not in r or key not in b or not b[key]:
                return ""
            return f"{r[key] / b[key]:.2f}x"

        lines.append(
            f"| {name} | {r.get('profile', profile)} | {r['status']} | {r.get('drew', '-')} "
            f"| {_f(r.get('stroke_s'))} | {ratio('stroke_s')} "
            f"| {_f(r.get('power_law_exponent'), '+.2f')} | {_f(r.get('power_law_r'), '+.2f')} "
            f"| {_f(r.get('stroke_sparc'))} | {_f(r.get('stroke_speed_peaks'), 'd')} "
            f"| {_f(r.get('stops'), 'd')} | {_f(r.get('stroke_velocity_ratio'), '.0%')} "
            f"| {_f(r.get('stroke_acceleration_ratio'), '.0%')} "
            f"| {_f(r.get('peak_acceleration_ratio'), '.0%')} "
            f"| {_f(r.get('comfort_velocity'), '.0%')} / "
            f"{_f(r.get('comfort_acceleration'), '.0%')} "
            f"| {_f(r.get('dimensionless_jerk'), '.3g')} | {_f(r.get('retime_s'), '.3f')} "
            f"| {ratio('retime_s')} |"
        )
    return "\n".join(lines)


def targets(rows: list[tuple[str, dict]], base: list[tuple[str, dict]] | None) -> str:
    """Issue 17's targets for one profile's rows (markdown); ``base``: optimal's rows."""
    done = [(n, r) for n, r in rows if "stroke_s" in r]
    traced = [(n, r) for n, r in done if r["drew"] == "trace"]
    fitted = [(n, r) for n, r in traced if math.isfinite(r["power_law_exponent"])]
    lo, hi = EXPONENT

    def law_ok(r: dict) -> bool:
        return lo <= r["power_law_exponent"] <= hi and abs(r["power_law_r"]) >= MIN_R

    law = [n for n, r in fitted if law_ok(r)]
    ill = [n for n, r in traced if not math.isfinite(r["power_law_exponent"])]
    round_ = [(n, r) for n, r in done if r["stops"] == 0]
    smooth = [n for n, r in round_ if r["stroke_sparc"] >= MIN_SPARC]
    comfort = [(n, r) for n, r in done if r.get("comfort_acceleration") is not None]
    within = [
        n for n, r in comfort if r["peak_acceleration_ratio"] <= r["comfort_acceleration"] + 1e-6
    ]
    say = dict(rows).get("say: ball", {})
    ball = dict(rows).get("pr2_ball", {})
    checks = [
        (f"power law in [{lo}, {hi}], |r| >= {MIN_R} (tracing strokes)", "all",
         f"{len(law)} of {len(fitted)}" + (f" (ill-posed, left out: {', '.join(ill)})"
                                           if ill else ""),
         bool(fitted) and len(law) == len(fitted)),
        (f"SPARC >= {MIN_SPARC} (no corner stops)", "all", f"{len(smooth)} of {len(round_)}",
         bool(round_) and len(smooth) == len(round_)),
        ("peak acceleration <= comfort limit", "all",
         f"{len(within)} of {len(comfort)}" if comfort else "no comfort limit in the results",
         len(within) == len(comfort) if comfort else None),
        (f"'{SAY}' traced, no degradation", "trace, 0 steps",
         f"{say.get('drew', '-')}, {say.get('degraded', '-')} steps ({say.get('status', '-')})",
         say.get("drew") == "trace" and say.get("degraded") == 0
         and say.get("status") == "verified"),
        ("pr2_ball stroke", f"<= {BALL_STROKE} s",
         f"{_f(ball.get('stroke_s'))} s" if ball else "not run",
         bool(ball) and ball.get("stroke_s", math.inf) <= BALL_STROKE),
    ]  # fmt: skip
    if base is not None:
        ref = dict(base)
        both = [(r, ref[n]) for n, r in done if "retime_s" in ref.get(n, {})]
        mine = sum(r["retime_s"] for r, _ in both)
        theirs = sum(b["retime_s"] for _, b in both)
        ratio = mine / theirs if theirs > 0 else math.nan
        checks.append(
            (f"retime time vs optimal (sum over {len(both)} problems)",
             f"<= {RETIME_RATIO}x", f"{mine:.2f} s / {theirs:.2f} s = {ratio:.2f}x",
             ratio <= RETIME_RATIO)
        )  # fmt: skip
    lines = ["| target | wanted | measured | met |", "|---|---|---|---|"]
    met = {True: "yes", False: "MISSED", None: "n/a"}
    lines += [f"| {a} | {b} | {c} | {met[ok]} |" for a, b, c, ok in checks]
    return "\n".join(lines)


def main() -> int:
    """Solve, measure, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", choices=("human", "optimal", "both"), default="both")
    ap.add_argument("--quick", action="store_true", help=f"{', '.join(QUICK)} and the say ball")
    ap.add_argument("--cache-dir", type=Path, default=None, help="compiled NLPs' folder")
    ap.add_argument(
        "--repeats", type=int, default=1, help="solves per figure; the retime time's median"
    )
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    started = time.perf_counter()
    profiles = ["human", "optimal"] if args.profile == "both" else [args.profile]
    rows: dict[str, list[tuple[str, dict]]] = {p: [] for p in profiles}
    print(f"timing.profile in the schema: {HAS_PROFILE} (default {DEFAULT})")
    with (
        cache_folder(args.cache_dir, "optgesture-timing-"),
        tempfile.TemporaryDirectory(prefix="timing-targets-") as tmp,
    ):
        todo = problems(args.quick, Path(tmp))
        name, data, folder = todo[0]
        measure(name, data, folder, profiles[0])  # warm-up, untimed: imports, first calls
        for i, (name, data, folder) in enumerate(todo):
            # round-robin: a problem's profiles back to back, the first in turn
            for p in profiles[i % len(profiles) :] + profiles[: i % len(profiles)]:
                r = measure(name, data, folder, p, max(1, args.repeats))
                rows[p].append((name, r))
                print(
                    f"{name} ({p}): {r['status']}, stroke {_f(r.get('stroke_s'))} s, "
                    f"SPARC {_f(r.get('stroke_sparc'))}, {_f(r.get('time_s'), '.1f')} s",
                    file=sys.stderr,
                )
    base = dict(rows.get("optimal", []))
    print()
    print(table([(n, p, r) for p in profiles for n, r in rows[p]], base))
    for p in profiles:
        print(f"\ntargets, profile {p}" + ("" if HAS_PROFILE else " (as written: optimal)"))
        print()
        print(targets(rows[p], rows["optimal"] if p != "optimal" and base else None))
    print()
    print(
        "exponent, r: the power-law fit of log hand speed on log curvature (humans -1/3); "
        "SPARC: spectral arc length of the hand speed (minimum jerk -1.41); each the worst "
        "hand's over its drawn part of the stroke (optgesture/timing/motion.py). stroke vel / "
        "acc: the stroke's peak joint velocity / acceleration over the limits; peak acc: the "
        "whole trajectory's; comfort vel / acc: the fractions of the limits a human profile "
        "keeps to; DLJ: dimensionless jerk; retime: Result.stage_times['retime'] (every attempt)"
    )
    print_footer(started, machine(("optgesture", "toppra", "casadi", "numpy", "scipy")))
    return 0


if __name__ == "__main__":
    run_main(main)
