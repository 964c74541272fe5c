"""What solid contacts cost: visibility-graph build, today's code against the code before them.

Run: ``python -m tests.benchmarks.bench_contacts [BASE]`` where ``BASE`` is a folder holding the
older tree as ``BASE/cablebot/{core,sandbox,levels}`` (for instance
``git archive d0a6cc8 core sandbox levels | tar -x -C BASE/cablebot``).  Each measurement is a
fresh process (median of 3 CPU and wall times, with the spread).  Writes the ``contacts``
section of RESULTS.md.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys

from tests.benchmarks._results import machine, table, write_section

CASES = [("disjoint", 10), ("disjoint", 40), ("touching", 10), ("touching", 40)]
CHILD = """
import json, sys, time
sys.path.insert(0, {root!r})
from tests.scenes import random_environment, touching_environment
from cablebot.core.environment import Environment
from cablebot.core.visibility import VisibilityGraph
kind, n = {kind!r}, {n}
env = random_environment(n, 1, gap=2.0) if kind == "disjoint" else touching_environment(n, 1, size=300)
env = Environment(env.width, env.height, env.obstacles)  # nothing cached
t0, c0 = time.perf_counter(), time.process_time()
g = VisibilityGraph(env)
print(json.dumps([time.perf_counter() - t0, time.process_time() - c0, len(g), g.n_edges]))
"""


def measure(kind: str, n: int, base: str | None) -> tuple[list[float], list[float], int, int]:
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    env = dict(os.environ, PYTHONPATH=base) if base else dict(os.environ)
    walls, cpus = [], []
    for _ in range(3):
        out = subprocess.run([sys.executable, "-c", CHILD.format(root=root, kind=kind, n=n)], env=env,
                             capture_output=True, text=True, check=True).stdout
        wall, cpu, nv, ne = json.loads(out)
        walls.append(wall)
        cpus.append(cpu)
    return walls, cpus, nv, ne


def _fmt(xs: list[float]) -> str:
    return f"{statistics.median(xs) * 1000:.1f} ({min(xs) * 1000:.1f}-{max(xs) * 1000:.1f})"


def main() -> None:
    base = sys.argv[1] if len(sys.argv) > 1 else None
    rows = []
    for kind, n in CASES:
        now = measure(kind, n, None)
        before = measure(kind, n, base) if base else None
        ratio = statistics.median(now[1]) / statistics.median(before[1]) if before else float("nan")
        rows.append([kind, n, now[2], now[3], _fmt(now[1]), _fmt(now[0]),
                     _fmt(before[1]) if before else "-", f"{before[2]}/{before[3]}" if before else "-",
                     f"{ratio:.2f}"])
    body = ("## Solid contacts: visibility-graph build (`python -m tests.benchmarks.bench_contacts BASE`)\n\n"
            f"{machine()}; fresh process per run, median (min-max) of 3, milliseconds. `before` is the tree "
            "before contacts were solid (d0a6cc8); on touching scenes it lets paths through the contacts, "
            "so its graph differs.\n\n"
            + table(["scene", "n", "vertices", "edges", "CPU now", "wall now", "CPU before",
                     "vertices/edges before", "CPU now / before"], rows))
    write_section("contacts", body)
    print(body)


if __name__ == "__main__":
    main()
