"""Workspace enumeration on paper-fig7 as the length limit grows (Alg. 1 + Alg. 2, §III-F..G).

Run ``python -m tests.benchmarks.bench_workspace [--budget SECONDS]``; with ``--scenes`` it
instead times every built-in level at its own limit (the "recompute while dragging" case);
with ``--growth`` it fills the cluttered-scene growth table of issue 12 (obstacles x slack,
random scenes, fast method against the reference, each seed in a fresh process).  For each L it times
the visibility graph, Alg. 1 (pair searches), the meet-in-the-middle join, the paper's nested
loop (only while its product of class counts stays small) and the pair searches in worker
processes.  Once one L's sequential run takes longer than the budget, larger L are not run.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import time

from cablebot.core.boundary import Boundary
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
        par_t = _ms(median_time(lambda: valid_boundaries(env, anchors, limit, parallel=True, method="reference"), 1))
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


GROWTH_OBSTACLES = [5, 10, 20, 40]
GROWTH_SLACK = [1.05, 1.1, 1.25, 1.5]
GROWTH_SEEDS = [0, 1, 2]
REFERENCE_TIMEOUT = 65.0  # CPU seconds for today's algorithm, as in the table
FAST_BUDGET = 30.0  # wall seconds: the fast method's own budget (a stopped run is reported as such)
WALL_TIMEOUT = 900.0  # wall seconds per child process, a safety net on a loaded machine


def cell(n: int, slack: float, seed: int, reference: bool) -> None:
    """Child process: one scene, the fast method, then (optionally) the reference; JSON lines."""
    from cablebot.core.enumeration import Budget, enumerate_workspaces
    from tests.scenes import random_environment

    env = random_environment(n, seed)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    limit = slack * 4 * s
    c, w = time.process_time(), time.perf_counter()
    run = enumerate_workspaces(env, anchors, limit, budget=Budget(seconds=FAST_BUDGET))
    fast = {"method": "fast", "cpu": time.process_time() - c, "wall": time.perf_counter() - w,
            "valid": len(run.workspaces), "complete": run.complete,
            "classes": "/".join(map(str, run.progress.classes)), "digest": _digest(run.workspaces)}
    print(json.dumps(fast), flush=True)
    if reference:
        import resource

        # today's algorithm gets REFERENCE_TIMEOUT seconds of CPU (SIGXCPU ends the process)
        used = math.ceil(time.process_time())
        resource.setrlimit(resource.RLIMIT_CPU, (used + int(REFERENCE_TIMEOUT), used + int(REFERENCE_TIMEOUT) + 5))
        c, w = time.process_time(), time.perf_counter()
        ref = valid_boundaries(env, anchors, limit, method="reference")
        same = [(b.words, round(b.area, 6)) for b in ref] == [(b.words, round(b.area, 6)) for b in run.workspaces]
        print(json.dumps({"method": "reference", "cpu": time.process_time() - c, "wall": time.perf_counter() - w,
                          "valid": len(ref), "same": same}), flush=True)


def _digest(workspaces: list[Boundary]) -> str:
    """A short hash of a list (words, areas, lengths, path points): equal lists, equal digests."""
    import hashlib

    key = [(b.words, round(b.area, 6), round(b.length, 6), tuple(p.points for p in b.paths)) for b in workspaces]
    return hashlib.sha1(repr(key).encode()).hexdigest()[:12]


def _child(n: int, slack: float, seed: int, reference: bool) -> list[dict[str, object]]:
    cmd = [sys.executable, "-m", "tests.benchmarks.bench_workspace", "--cell", str(n), str(slack), str(seed)]
    if reference:
        cmd.append("--reference")
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=WALL_TIMEOUT)
        out = done.stdout
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
    return [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def _run_reference(n: int, slack: float) -> bool:
    """The issue measured these cells at > 65 s for today's code: do not run them again."""
    return not ((n >= 20 and slack >= 1.25) or (n >= 40) or (n >= 10 and slack > 1.5))


def growth(cells: list[tuple[int, float]] | None = None, previous: list[list[object]] | None = None) -> None:
    """The table; ``cells`` restricts the run, ``previous`` rows (from a log) are kept in it."""
    rows: list[list[object]] = list(previous or [])
    for n in GROWTH_OBSTACLES:
        for slack in GROWTH_SLACK:
            if cells is not None and (n, slack) not in cells:
                continue
            runs = [_child(n, slack, seed, _run_reference(n, slack)) for seed in GROWTH_SEEDS]
            rows.append(_growth_row(n, slack, runs))
            print(rows[-1], flush=True)
    rows.sort(key=lambda r: (r[0], r[1]))  # type: ignore[arg-type, return-value]
    header = ["obstacles", "L / P", "valid (per seed)", "fast CPU s (median)", "fast CPU spread",
              "fast wall s", "complete", "reference CPU s (median)", "ratio ref/fast (median)", "same"]
    body = (
        "## Cluttered scenes: growth (issue 12)\n\n"
        "`python -m tests.benchmarks.bench_workspace --growth` (" + machine() + "; a shared 2-core machine). "
        "`random_environment(n, seed)` of `tests/scenes.py` (30 % concave), 4 corner anchors, "
        f"L = slack x room perimeter P, seeds {GROWTH_SEEDS}, each seed in a fresh process: the fast "
        "method (visibility graph + Alg. 1 + 2), then today's algorithm (`method=\"reference\"`) in the same "
        f"process, stopped after {REFERENCE_TIMEOUT:g} s of CPU (\"> 65\"); cells the issue already measured above "
        "65 s are not re-run (\"not run\"). Medians over the seeds; spread = min-max; ratio = median of the "
        "per-seed CPU ratios; same = identical workspaces (words, areas) in every seed that finished.\n\n"
        + table(header, rows)
    )
    write_section("workspace-growth", body)


def _growth_row(n: int, slack: float, runs: list[list[dict[str, object]]]) -> list[object]:
    fast = [r[0] for r in runs if r]
    refs = [r[1] if len(r) > 1 else None for r in runs]
    cpu = [float(f["cpu"]) for f in fast]  # type: ignore[arg-type]
    ratios = [float(r["cpu"]) / float(f["cpu"]) for f, r in zip(fast, refs, strict=False) if r]  # type: ignore[arg-type]
    ref_cpu: object
    if not _run_reference(n, slack):
        ref_cpu = "not run"
    elif all(r is not None for r in refs):
        ref_cpu = round(statistics.median(float(r["cpu"]) for r in refs if r), 3)  # type: ignore[arg-type]
    else:
        ref_cpu = f"> {REFERENCE_TIMEOUT:g} ({sum(r is None for r in refs)} of {len(refs)})"
    return [
        n, slack, "/".join(str(f["valid"]) for f in fast),
        round(statistics.median(cpu), 3) if cpu else "-",
        f"{min(cpu):.3g}-{max(cpu):.3g}" if cpu else "-",
        round(statistics.median(float(f["wall"]) for f in fast), 3) if fast else "-",  # type: ignore[arg-type]
        "yes" if all(f["complete"] for f in fast) else "no",
        ref_cpu,
        f"{statistics.median(ratios):.1f}x" if ratios else "-",
        "yes" if all(r["same"] for r in refs if r) and any(refs) else "-",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--budget", type=float, default=60.0, help="stop after an L slower than this (s)")
    parser.add_argument("--scenes", action="store_true", help="time the built-in levels at their own L")
    parser.add_argument("--growth", action="store_true", help="the cluttered-scene growth table (issue 12)")
    parser.add_argument("--cells", nargs="*", metavar="N:SLACK", help="only these growth cells, e.g. 40:1.05")
    parser.add_argument("--keep", metavar="LOG", help="rows of an earlier --growth run (its printed lines) to keep")
    parser.add_argument("--cell", nargs=3, metavar=("N", "SLACK", "SEED"), help=argparse.SUPPRESS)
    parser.add_argument("--reference", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.cell:
        cell(int(args.cell[0]), float(args.cell[1]), int(args.cell[2]), args.reference)
        return
    if args.growth:
        import ast
        from pathlib import Path

        cells = [(int(c.split(":")[0]), float(c.split(":")[1])) for c in args.cells] if args.cells else None
        previous = [ast.literal_eval(line) for line in Path(args.keep).read_text().splitlines()
                    if line.startswith("[")] if args.keep else None
        growth(cells, previous)
        return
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
