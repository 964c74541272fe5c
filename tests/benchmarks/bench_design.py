"""Design sweeps (core/design.py): candidates evaluated per second, one process vs pools vs Dask.

Run ``python -m tests.benchmarks.bench_design [--repeat 3] [--candidates 240] [--minute 60]`` (or
``cablebot bench design``; ``--write`` records the section in RESULTS.md).
Each configuration runs in a fresh process (``--one CONFIG``), ``repeat`` times: the same
candidates (4 winches on paper-fig7's walls, every placement of a 40-unit grid, the first
``candidates`` of them) evaluated through

* ``here``: no executor, in the benchmark's process (the reference);
* ``pool-1`` / ``pool-2``: a local :class:`~concurrent.futures.ProcessPoolExecutor`;
* ``dask-2``: a 2-worker Dask ``LocalCluster`` (worker processes) through ``Client.get_executor()``.

Rates exclude starting the pool or cluster (reported beside); CPU is this process's time plus
its reaped children's.  Then the largest sweep that finishes in one minute: ``design_search``
with a budget of ``--minute`` seconds on 2 local workers, on finer and finer full grids.
"""

from __future__ import annotations

import argparse
import itertools
import json
import multiprocessing
import os
import resource
import statistics
import time
from collections.abc import Callable
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import ExitStack
from typing import Any

from cablebot.core.design import DesignProblem, evaluate, evaluate_all
from cablebot.core.design_search import design_search
from cablebot.core.level import load_level

from ._fresh_process import run_fresh
from ._results import machine, table, write_section

CONFIGS = ("here", "pool-1", "pool-2", "dask-2")
CHUNK = 4


def _problem() -> DesignProblem:
    return DesignProblem.from_level(load_level("paper-fig7"))


def _candidates(n: int) -> list[tuple[float, ...]]:
    p = _problem()
    return list(itertools.islice(itertools.combinations(p.positions(40), p.n_free), n))


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _executor(config: str, stack: ExitStack) -> tuple[Executor | None, Callable[[], float]]:
    """The executor, and a clock of its workers' CPU seconds (read after the sweep)."""
    if config == "here":
        return None, lambda: 0.0
    if config.startswith("pool-"):
        ctx = multiprocessing.get_context("fork")
        return stack.enter_context(ProcessPoolExecutor(int(config[5:]), mp_context=ctx)), lambda: 0.0
    from distributed import Client, LocalCluster

    cluster = stack.enter_context(LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                               dashboard_address=None))
    client = stack.enter_context(Client(cluster))
    return client.get_executor(), lambda: sum(client.run(time.process_time).values())


def one(config: str, n: int) -> dict[str, Any]:
    """One fresh-process run: start-up seconds, sweep wall and CPU seconds, a checksum of the values.

    CPU counts this process, the pool's workers (reaped children, after the pool shuts down) and
    the Dask workers (their own process clocks, read through the client before and after).
    """
    problem, cands = _problem(), _candidates(n)
    t0 = time.perf_counter()
    with ExitStack() as stack:
        executor, workers_cpu = _executor(config, stack)
        if executor is not None:  # warm the workers: imports and the first graph are start-up, not sweep
            list(executor.map(evaluate, [problem] * 4, cands[-4:]))
        cpu0, kids0, w0, t1 = time.process_time(), _children_cpu(), workers_cpu(), time.perf_counter()
        evs, complete = evaluate_all(problem, cands, executor=executor, in_flight=4, chunk=CHUNK)
        t2 = time.perf_counter()
        cpu = time.process_time() - cpu0 + workers_cpu() - w0
    cpu += _children_cpu() - kids0
    assert complete and len(evs) == n
    return {"startup": t1 - t0, "wall": t2 - t1, "cpu": cpu, "check": sum(e.value or 0 for e in evs)}


def rates(repeat: int, n: int) -> list[list[object]]:
    runs = {c: run_fresh("tests.benchmarks.bench_design", ["--one", c, "--candidates", str(n)], repeat)
            for c in CONFIGS}
    checks = {r["check"] for rs in runs.values() for r in rs}
    assert len(checks) == 1, f"configurations disagree: {checks}"
    base = statistics.median(r["wall"] for r in runs["pool-1"])
    rows: list[list[object]] = []
    for c, rs in runs.items():
        walls = [r["wall"] for r in rs]
        wall = statistics.median(walls)
        rows.append([c, n, round(n / wall, 1), round(wall, 2), f"{min(walls):.2f}-{max(walls):.2f}",
                     round(statistics.median(r["cpu"] for r in rs), 2),
                     round(statistics.median(r["startup"] for r in rs), 2), round(base / wall, 2),
                     round(1000 * statistics.median(r["cpu"] for r in rs) / n, 1)])
    return rows


def minute(budget: float) -> list[list[object]]:
    """Full-grid sweeps (no refinement) on 2 local workers, finer until one misses the budget."""
    problem = _problem()
    rows: list[list[object]] = []
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(2, mp_context=ctx) as pool:
        for step in (160, 80, 50, 40, 20):
            t = time.perf_counter()
            r = design_search(problem, step=step, coarse=step, executor=pool, budget=budget, in_flight=4, chunk=CHUNK)
            wall = time.perf_counter() - t
            size = len(list(itertools.combinations(problem.positions(step), problem.n_free)))
            best = r.best[0].value if r.best else None
            rows.append([step, size, len(r.landscape), "yes" if r.complete else "no", round(wall, 1), best])
            if not r.complete:
                break
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--candidates", type=int, default=240)
    parser.add_argument("--minute", type=float, default=60.0)
    parser.add_argument("--one", choices=CONFIGS, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(one(args.one, args.candidates)))
        return
    load = os.getloadavg()[0]
    rate_rows = rates(args.repeat, args.candidates)
    minute_rows = minute(args.minute)
    load = max(load, os.getloadavg()[0])
    body = (
        "## Design sweeps: candidates per second, one process, local pools, a Dask LocalCluster\n\n"
        f"Command: `python -m tests.benchmarks.bench_design` ({machine()}; {os.cpu_count()} cores, load average "
        f"{load:.1f} while it ran: wall-clock speed-ups mean little when other jobs hold the cores, CPU per "
        "candidate is the fair comparison). "
        f"paper-fig7, 4 winches, the first {args.candidates} placements of the 40-unit grid, each evaluated exactly "
        f"(every valid workspace up to L = 1000), {CHUNK} candidates a task, 4 tasks in flight. Each configuration in "
        f"a fresh process, {args.repeat} runs: median wall of the sweep (start-up and worker warm-up excluded, shown "
        "apart), the spread, median CPU (this process plus the workers': reaped pool processes, Dask workers' own "
        "clocks), speed-up against `pool-1` and the CPU seconds a candidate costs. All runs return the same "
        "values (checked).\n\n"
        + table(["executor", "candidates", "per second", "wall s", "spread s", "CPU s", "start-up s",
                 "speed-up vs pool-1", "CPU ms / candidate"], rate_rows)
        + f"\n\nThe largest sweep that finishes in one minute: full grids (no refinement) on 2 local workers, "
        f"budget {args.minute:g} s, finer until one does not finish.\n\n"
        + table(["grid step", "placements", "evaluated", "finished", "wall s", "best area"], minute_rows)
    )
    write_section("design", body)


if __name__ == "__main__":
    main()
