"""Benchmark: multi-task tours (§VI).  Run: ``python -m tests.benchmarks.bench_tour [--quick]``.

Two tables.  paper-fig15's 12-task tour: the search alone (Held-Karp over in-workspace distances,
the default; today's augmented-graph A* with the MST heuristic, kept as ``method="reference"``;
plain Dijkstra), the in-workspace graph and the whole ``plan_tour``.  Then growth in the number of
tasks: M random tasks inside paper-fig15's tour workspace (closed tour from the robot), three
seeds, each search in fresh processes (median of 3 for Held-Karp, of ``--ref-repeat`` for the
reference), CPU time beside wall time, peak RSS of the process, and the reference over ours in the
same run.  Goal: 16 tasks <= 0.5 s, 20 tasks <= 5 s and <= 500 MB.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from typing import Any

from cablebot.core.level import load_level
from cablebot.core.motion import WorkspaceMotion
from cablebot.core.tour import plan_tour, tour_search, workspace_graph
from cablebot.core.workspace import level_workspaces

from ._fresh_process import measure_once, run_fresh, summary
from ._results import cpu_time, machine, median_time, table, write_section

TASKS = (8, 12, 16, 20)
SEEDS = (1, 2, 3)


def scene(m: int, seed: int) -> tuple[Any, list[int]]:
    """paper-fig15's tour workspace graph with ``m`` random inside tasks; the query vertices."""
    level = load_level("paper-fig15")
    env = level.environment
    motion = WorkspaceMotion.of(env, level_workspaces(level)[level.expect["tour_workspace"]])
    rng = random.Random(seed)
    tasks: list[tuple[float, float]] = []
    while len(tasks) < m:
        p = (round(rng.uniform(0, env.width), 3), round(rng.uniform(0, env.height), 3))
        if motion.contains(p) and env.contains_free(p):
            tasks.append(p)
    wg = workspace_graph(env, motion.polygon, [level.robot, level.robot, *tasks])
    return wg, list(wg.query)


def child(m: int, seed: int, method: str) -> None:
    """One search in this (fresh) process; prints a JSON line."""
    wg, q = scene(m, seed)
    run = measure_once(lambda: tour_search(wg, q[0], q[1], q[2:], method=method))
    tour = run.pop("result")
    print(json.dumps({**run, "length": tour.length, "expanded": tour.expanded, "vertices": len(wg.points)}))


def growth(ref_repeat: int, tasks: tuple[int, ...]) -> str:
    rows = []
    for m in tasks:
        for seed in SEEDS:
            ours = run_fresh("tests.benchmarks.bench_tour", ["--child", str(m), str(seed), "held-karp"], 3)
            ref = run_fresh("tests.benchmarks.bench_tour", ["--child", str(m), str(seed), "reference"], ref_repeat)
            if abs(ours[0]["length"] - ref[0]["length"]) > 1e-6:
                raise AssertionError(f"{m} tasks, seed {seed}: lengths differ {ours[0]['length']} {ref[0]['length']}")
            oc, ow, orss = summary(ours, "cpu"), summary(ours, "wall"), summary(ours, "rss_peak")
            rc, rw, rrss = summary(ref, "cpu"), summary(ref, "wall"), summary(ref, "rss_peak")
            rows.append([m, seed, ours[0]["vertices"], ours[0]["length"], oc[0], f"{oc[1]:.3g}-{oc[2]:.3g}", ow[0],
                         orss[0], ours[0]["rss_before"], ref[0]["expanded"], rc[0], rw[0], rrss[0], rc[0] / oc[0]])
            print(rows[-1], file=sys.stderr)
    return table(["tasks", "seed", "graph vertices", "length", "HK CPU s", "HK CPU spread", "HK wall s",
                  "HK peak RSS MB", "RSS before MB", "ref expanded", "ref CPU s", "ref wall s",
                  "ref peak RSS MB", "ref / HK (CPU)"], rows)


def fig15_rows() -> list[list[Any]]:
    level = load_level("paper-fig15")
    boundaries = level_workspaces(level)
    motion = WorkspaceMotion.of(level.environment, boundaries[0])
    pts = [level.robot, level.robot, *level.tasks]
    wg = workspace_graph(level.environment, motion.polygon, pts)
    q = wg.query

    def graph() -> Any:
        return workspace_graph(level.environment, motion.polygon, pts)

    rows: list[list[Any]] = [["in-workspace graph", len(wg.points), "-",
                              median_time(graph) * 1e3, cpu_time(graph) * 1e3]]
    for name, method, heur in (("Held-Karp (default)", "held-karp", True),
                               ("reference A* (MST heuristic)", "reference", True),
                               ("reference, Dijkstra (no heuristic)", "reference", False)):
        res = tour_search(wg, q[0], q[1], q[2:], method=method, heuristic=heur)

        def search(method: str = method, heur: bool = heur) -> Any:
            return tour_search(wg, q[0], q[1], q[2:], method=method, heuristic=heur)

        rows.append([f"tour search, {name}", len(wg.points) * 2 ** len(level.tasks), res.expanded,
                     median_time(search, repeat=3) * 1e3, cpu_time(search) * 1e3])
    plan = plan_tour(level, boundaries=boundaries)

    def whole() -> Any:
        return plan_tour(level, boundaries=boundaries)

    rows.append([f"plan_tour (search + {len(plan.samples)} cable samples)", "-", plan.expanded,
                 median_time(whole, repeat=3) * 1e3, cpu_time(whole) * 1e3])
    rows.append(["tour length / order", f"{plan.length:.3f}", str(list(plan.order)), "-", "-"])
    return rows


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--child", nargs=3, metavar=("TASKS", "SEED", "METHOD"))
    ap.add_argument("--ref-repeat", type=int, default=3, help="fresh runs of the reference per scene")
    ap.add_argument("--tasks", type=int, nargs="*", default=list(TASKS))
    args = ap.parse_args()
    if args.child:
        child(int(args.child[0]), int(args.child[1]), args.child[2])
        return
    fig15 = table(["step", "states", "expanded / DP states", "wall ms", "CPU ms"], fig15_rows())
    grow = growth(args.ref_repeat, tuple(args.tasks))
    body = (
        "### Multi-task tours (§VI)\n\n"
        f"`python -m tests.benchmarks.bench_tour --ref-repeat {args.ref_repeat}` -- {machine()}, 2 shared cores\n\n"
        "paper-fig15, 12 tasks (in-process medians of 3):\n\n" + fig15 + "\n\n"
        "Growth in tasks: random tasks inside paper-fig15's tour workspace, closed tour from the robot. "
        f"Each search in fresh processes: Held-Karp (HK) median of 3 (spread = min-max CPU), the reference "
        f"A* (today's code, `method=\"reference\"`) median of {args.ref_repeat}; both lengths checked equal. "
        "Peak RSS is the whole process (Python, numpy, shapely and the scene: see \"RSS before\"). "
        "Goal: 16 tasks <= 0.5 s, 20 tasks <= 5 s and <= 500 MB.\n\n" + grow
    )
    write_section("tour", body)


if __name__ == "__main__":
    main()
