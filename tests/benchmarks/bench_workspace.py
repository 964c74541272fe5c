"""Workspace enumeration on paper-fig7 as the length limit grows (Alg. 1 + Alg. 2, §III-F..G).

Run ``python -m tests.benchmarks.bench_workspace [--budget SECONDS]``; with ``--scenes`` it
instead times every built-in level at its own limit (the "recompute while dragging" case).  For each L it times
the visibility graph, Alg. 1 (pair searches), the meet-in-the-middle join, the paper's nested
loop (only while its product of class counts stays small) and the pair searches in worker
processes.  Once one L's sequential run takes longer than the budget, larger L are not run.
"""

from __future__ import annotations

import argparse
import math
import time

from cablebot.core.level import builtin_levels, load_level
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import _finish, _join_mitm, pair_classes, valid_boundaries

from ._results import machine, median_time, note, table, write_section

LIMITS = [900, 1000, 1100, 1200, 1300, 1400, 1600, 1800, 2000]
NESTED_MAX = 300_000  # combinations; the nested loop's cost is their number
PARALLEL_MAX = 20.0  # seconds of sequential pair search beyond which the parallel run is skipped


def _ms(seconds: float) -> float:
    return round(1000 * seconds, 2)


def measure(limit: float, repeat: int) -> tuple[list[object], float]:
    level = load_level("paper-fig7")
    env, anchors = level.environment, list(level.anchors)
    graph_t = median_time(lambda: VisibilityGraph(env, anchors), repeat)
    g = VisibilityGraph(env, anchors)
    t = time.perf_counter()
    classes = pair_classes(g, anchors, limit)
    pairs_t = time.perf_counter() - t
    counts = [len(c) for c in classes]
    if repeat > 1:
        pairs_t = median_time(lambda: pair_classes(g, anchors, limit), repeat)
    join_t = median_time(lambda: _finish(classes, _join_mitm(classes, env, limit)), repeat)
    n_valid = len(_finish(classes, _join_mitm(classes, env, limit)))
    combos = math.prod(counts)
    if combos <= NESTED_MAX:
        nested_t = _ms(median_time(lambda: valid_boundaries(env, anchors, limit, graph=g, method="nested"), 1))
    else:
        nested_t = f"skipped ({combos:.2g} combinations)"  # type: ignore[assignment]
    par_t: object = "skipped (slow)"
    if pairs_t < PARALLEL_MAX:
        par_t = _ms(median_time(lambda: valid_boundaries(env, anchors, limit, parallel=True), 1))
    row = [int(limit), "/".join(map(str, counts)), n_valid, _ms(graph_t), _ms(pairs_t),
           _ms(join_t), _ms(graph_t + pairs_t + join_t), nested_t, par_t]
    return row, graph_t + pairs_t + join_t


def scenes() -> None:
    """Each level with a limit: graph + full enumeration at its own L, as the sandbox redoes it."""
    rows: list[list[object]] = []
    for path in builtin_levels():
        level = load_level(path.stem)
        if level.limit is None or len(level.anchors) < 2:
            continue
        env, anchors, limit = level.environment, list(level.anchors), level.limit

        def run() -> int:
            return len(valid_boundaries(env, anchors, limit, graph=VisibilityGraph(env, anchors)))

        t = median_time(run, 7)
        rows.append([level.name, int(limit), len(env.obstacles), run(), _ms(t)])
    body = (
        "`python -m tests.benchmarks.bench_workspace --scenes` (" + machine() + ", shared machine):"
        " visibility graph + Alg. 1 + meet in the middle + checks, median of 7.\n\n"
        + table(["level", "L", "obstacles", "valid", "ms"], rows)
    )
    write_section("workspace-scenes", body)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--budget", type=float, default=60.0, help="stop after an L slower than this (s)")
    parser.add_argument("--scenes", action="store_true", help="time the built-in levels at their own L")
    args = parser.parse_args()
    if args.scenes:
        scenes()
        return
    rows: list[list[object]] = []
    skipped: list[int] = []
    for limit in LIMITS:
        if skipped or (rows and float(rows[-1][6]) / 1000 > args.budget):  # type: ignore[arg-type]
            skipped.append(limit)
            continue
        row, _ = measure(float(limit), 5 if limit <= 1200 else 1)
        note(row)
        rows.append(row)
    header = ["L", "classes per pair", "valid", "graph ms", "Alg. 1 ms", "join+checks ms",
              "total ms (graph + mitm)", "nested loop ms", "parallel pairs ms"]
    body = (
        "`python -m tests.benchmarks.bench_workspace` (" + machine() + "; a shared 2-core machine,"
        " so times are noisy). paper-fig7, four corner anchors. Alg. 1 = the four pair searches"
        " (`core/search.py`); join+checks = meet in the middle, tangles, crossings, sorting;"
        " total includes building the visibility graph. Nested loop: the paper's Alg. 2 on the"
        " same classes (skipped when the product of class counts is large). Parallel: the pairs"
        " in worker processes, each rebuilding the graph.\n\n" + table(header, rows)
    )
    if skipped:
        body += f"\n\nNot run (an earlier L exceeded the {args.budget:g} s budget): L = "
        body += ", ".join(map(str, skipped))
    write_section("workspace", body)


if __name__ == "__main__":
    main()
