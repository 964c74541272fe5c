"""Benchmark: the 12-task tour of ``paper-fig15`` (§VI).  Run: ``python -m tests.benchmarks.bench_tour``.

Times the augmented-graph search alone (A* with the MST heuristic, and plain Dijkstra for
comparison), the in-workspace graph, and the whole ``plan_tour`` (search plus cable samples),
with the number of augmented states expanded.  Goal: the 12-task tour under 1 s.
"""

from __future__ import annotations

from typing import Any

from cablebot.core.level import load_level
from cablebot.core.motion import WorkspaceMotion
from cablebot.core.tour import plan_tour, tour_search, workspace_graph
from cablebot.core.workspace import level_workspaces

from ._results import cpu_time, machine, median_time, table, write_section


def main() -> None:
    level = load_level("paper-fig15")
    boundaries = level_workspaces(level)
    motion = WorkspaceMotion.of(level.environment, boundaries[0])
    pts = [level.robot, level.robot, *level.tasks]
    wg = workspace_graph(level.environment, motion.polygon, pts)
    q = wg.query
    rows = []
    def graph() -> Any:
        return workspace_graph(level.environment, motion.polygon, pts)

    rows.append(["in-workspace graph", len(wg.points), "-", median_time(graph) * 1e3, cpu_time(graph) * 1e3])
    for name, heur in (("A* (MST heuristic)", True), ("Dijkstra (no heuristic)", False)):
        res = tour_search(wg, q[0], q[1], q[2:], heuristic=heur)
        def search(heur: bool = heur) -> Any:
            return tour_search(wg, q[0], q[1], q[2:], heuristic=heur)

        rows.append([f"tour search, {name}", len(wg.points) * 2 ** len(level.tasks), res.expanded,
                     median_time(search, repeat=3) * 1e3, cpu_time(search) * 1e3])
    plan = plan_tour(level, boundaries=boundaries)
    for name, fast in (("paper: boundary-walk class + h-augmented search", False), ("CableTracker", True)):
        def sampling(fast: bool = fast) -> Any:
            return motion.samples(plan.path, 40.0, 0.1, fast=fast)

        rows.append([f"{len(plan.samples)} cable samples, {name}", "-", "-",
                     median_time(sampling, repeat=3) * 1e3, cpu_time(sampling) * 1e3])
    def whole() -> Any:
        return plan_tour(level, boundaries=boundaries)

    rows.append([f"plan_tour (search + {len(plan.samples)} cable samples)", "-", plan.expanded,
                 median_time(whole, repeat=3) * 1e3, cpu_time(whole) * 1e3])
    body = (
        "### Multi-task tour (paper-fig15, 12 tasks)\n\n"
        "`python -m tests.benchmarks.bench_tour` -- " + machine() + "\n\n"
        + table(["step", "states V x 2^M", "expanded", "wall ms", "CPU ms"], rows)
        + f"\n\nTour length {plan.length:.3f}, order {list(plan.order)}.  Goal: under 1 s.  Medians; "
        "CPU time is the fair figure on a shared machine (wall time includes waiting for a core)."
    )
    write_section("tour", body)


if __name__ == "__main__":
    main()
