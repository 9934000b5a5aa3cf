"""The language front and the salience ranking: time from utterance to chosen object.

100 utterances (presentatives, determiners, adjectives, plurals, compounds, synonyms), each
through :func:`optgesture.front.say.choose` (noun phrases, category, candidates, the four factors,
the ranking) with the catalog and the robot loaded once before; the trajectory solve is not
included. Issue 6's target: <= 5 ms each, so the front never delays the gesture.

    python benchmarks/say_bench.py
"""

from __future__ import annotations

import os
import statistics
import time
from pathlib import Path

from optgesture.front.catalog.catalog import load_catalog
from optgesture.front.salience.context import Context
from optgesture.front.say import choose
from optgesture.robot.model import load_robot

UTTERANCES = Path(__file__).with_name("utterances.tsv")


def utterances() -> list[str]:
    """The 100 utterances (first column of utterances.tsv)."""
    rows = UTTERANCES.read_text(encoding="utf-8").splitlines()
    return [r.split("\t")[0] for r in rows if r and not r.startswith("#")]


def main() -> None:
    catalog = load_catalog()
    robot = load_robot("pr2")
    texts = utterances()
    contexts = [Context(), Context(viewers=5, setting="public", importance=0.2)]
    print("optgesture say benchmark: utterance -> chosen object (no solve)")
    print(
        f"load average {os.getloadavg()[0]:.2f}; {len(texts)} utterances x {len(contexts)} contexts"
    )
    for ctx in contexts:
        for t in texts:  # warm
            choose(t, robot, ctx, catalog=catalog)
        times = []
        for t in texts:
            t0 = time.perf_counter()
            choose(t, robot, ctx, catalog=catalog)
            times.append(time.perf_counter() - t0)
        ms = [1e3 * x for x in times]
        print(
            f"context {ctx.setting or 'none'}: median {statistics.median(ms):.3f} ms, "
            f"max {max(ms):.3f} ms (target 5 ms: {'PASS' if max(ms) <= 5 else 'MISS'})"
        )


if __name__ == "__main__":
    main()
