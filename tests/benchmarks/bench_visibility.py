"""Visibility-graph build and shortest-path queries, ours against peers in the same process.

Run: ``cablebot bench visibility [--write]``: the peers (``PEERS``; extremitypathfinder pins
numpy < 2) run in their own virtual environment, which ``cablebot bench`` creates once and reuses,
so the user's numpy stays as it is (by hand: that environment's python, ``-m
tests.benchmarks.bench_visibility [--sizes ...] [--runs 3] [--only-build]``).  Every timing is a
fresh process that builds our graph, today's original build (``method="reference"``) and the peers
in turn, so ratios compare builds in one process; peak memory comes from one more fresh process per
build.  The default sizes reach 1,000 obstacles, where the original build alone takes minutes.
Prints (and with ``--write`` records) the ``untangled``, ``pruning`` and ``visibility`` sections of
RESULTS.md.  Same seeded environments for everyone (tests/scenes.py); query pairs are free points.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import random
import statistics
import sys

import numpy as np
import shapely

from cablebot.core.search import SearchStats, shortest_path, successive_classes
from cablebot.core.visibility import VisibilityGraph
from tests.benchmarks._fresh_process import measure_once, run_fresh, summary
from tests.benchmarks._results import machine, median_time, note, table, write_section
from tests.scenes import random_environment

PEERS = ["pyvisgraph>=0.2", "extremitypathfinder>=2.7"]
"""What this script needs beyond cablebot: ``cablebot bench`` installs it in the peers' environment."""

SIZES = (3, 10, 30, 100, 300, 1000)
QUERIES = 20


def free_points(env, k, seed):
    rng = random.Random(seed)
    out = []
    while len(out) < k:
        p = (round(rng.uniform(0, env.width), 1), round(rng.uniform(0, env.height), 1))
        if env.why_not_free(p) is None and not env.solid.buffer(1e-6).contains(shapely.Point(p)):
            out.append(p)
    return out


def require_peers():
    """Stop at once, with what to run, when the peers are missing (not after minutes of our own timings)."""
    import importlib.util

    missing = [m for m in ("pyvisgraph", "extremitypathfinder") if importlib.util.find_spec(m) is None]
    if missing:
        print(f"bench_visibility: {', '.join(missing)} not installed here; run `cablebot bench visibility`, "
              "which installs the peers in their own virtual environment", file=sys.stderr)
        sys.exit(2)


def peers(env):
    import pyvisgraph as vg
    from extremitypathfinder import PolygonEnvironment

    polys = [[vg.Point(x, y) for x, y in o.points] for o in env.obstacles]

    def build_pvg():
        g = vg.VisGraph()
        g.build(polys, status=False)
        return g

    def build_epf():
        e = PolygonEnvironment()
        box = [(0, 0), (env.width, 0), (env.width, env.height), (0, env.height)]
        e.store(box, [list(o.points)[::-1] for o in env.obstacles], validate=False)
        if hasattr(e, "prepare"):
            e.prepare()
        return e

    def q_pvg(g, s, t):
        path = g.shortest_path(vg.Point(*s), vg.Point(*t))
        return sum(math.dist((a.x, a.y), (b.x, b.y)) for a, b in itertools.pairwise(path))

    def q_epf(e, s, t):
        path, length = e.find_shortest_path(s, t)
        return length if length is not None else math.inf

    return {"pyvisgraph": (build_pvg, q_pvg), "extremitypathfinder": (build_epf, q_epf)}


def ours_query(g, s, t):
    return shortest_path(g, s, t).length


def builders(env):
    """Every build by name: ours (edge grid), today's original (``reference``), the peers."""
    out = {"ours": lambda: VisibilityGraph(env), "reference": lambda: VisibilityGraph(env, method="reference")}
    for name, (build, _) in peers(env).items():
        out[name] = build
    return out


def child_time(n: int, kinds: list[str]) -> dict:
    """One fresh process: each build of ``kinds`` timed once, in turn, then the queries (n <= 300)."""
    env = random_environment(n, seed=n)
    _ = env.solid, env.reps  # shared by every build (cached): computed before any is timed
    for make in builders(random_environment(3, seed=3)).values():
        make()  # first-call costs (imports, caches) outside the timings
    build = builders(env)
    out: dict = {"vertices": sum(len(o.points) for o in env.obstacles)}
    graphs = {}
    inner = 5 if n <= 100 else 1  # millisecond builds: the median of a few in this process
    for kind in kinds:
        runs = [measure_once(build[kind]) for _ in range(inner)]
        graphs[kind] = runs[-1]["result"]
        out[kind] = {"cpu": statistics.median(r["cpu"] for r in runs),
                     "wall": statistics.median(r["wall"] for r in runs)}
    out["edges"] = graphs["ours"].n_edges if "ours" in graphs else None
    if n <= 300 and "ours" in graphs:
        qs = list(zip(free_points(env, QUERIES, 1), free_points(env, QUERIES, 2), strict=True))
        lengths = {}
        queries = {"ours": ours_query, **{k: q for k, (_, q) in peers(env).items()}}
        for kind in (k for k in kinds if k in queries):
            run = measure_once(lambda kind=kind: [queries[kind](graphs[kind], s, t) for s, t in qs])
            lengths[kind] = run.pop("result")
            out[kind]["query_cpu"] = run["cpu"] / QUERIES
        ref = lengths["ours"]
        for kind, lens in lengths.items():
            out[kind]["longer"] = max((b - a) / a for a, b in zip(ref, lens, strict=True) if a > 0)
    return out


def child_memory(n: int, kind: str) -> dict:
    """One fresh process, one build: its peak resident set."""
    env = random_environment(n, seed=n)
    run = measure_once(builders(env)[kind])
    return {"rss_before": run["rss_before"], "rss_peak": run["rss_peak"]}


PEER_NAMES = ("pyvisgraph", "extremitypathfinder")


def kinds_for(n: int, reference_max: int, peers_max: int) -> list[str]:
    return ["ours", *(["reference"] if n <= reference_max else []), *(PEER_NAMES if n <= peers_max else [])]


def bench_visibility(sizes, runs, reference_max, peers_max):
    module = "tests.benchmarks.bench_visibility"
    rows, ratio_rows, grow = [], [], []
    for n in sizes:
        kinds = kinds_for(n, reference_max, peers_max)
        res = run_fresh(module, ["--child-time", str(n), *kinds], runs, timeout=3600)
        mem = {k: run_fresh(module, ["--child-memory", str(n), k], 1, timeout=3600)[0] for k in kinds}
        nv = res[0]["vertices"]
        for k in kinds:
            cpu, wall = summary([r[k] for r in res], "cpu"), summary([r[k] for r in res], "wall")
            q = summary([r[k] for r in res], "query_cpu")[0] * 1e3 if "query_cpu" in res[0][k] else "-"
            longer = res[0][k].get("longer", "-")
            rows.append([n, nv, k, cpu[0], f"{cpu[1]:.3g}-{cpu[2]:.3g}", wall[0], mem[k]["rss_peak"],
                         mem[k]["rss_before"], q, longer])
            note(rows[-1])
        ours = statistics.median(r["ours"]["cpu"] for r in res)
        ratio = [n, nv, len(res)]
        for k in ("reference", *PEER_NAMES):
            ratio.append(statistics.median(r[k]["cpu"] for r in res) / ours if k in kinds else "-")
        present = [k for k in PEER_NAMES if k in kinds]
        per_run = [min(r[k]["cpu"] for k in present) / r["ours"]["cpu"] for r in res] if present else []
        ratio.append(f"{min(per_run):.3g}-{max(per_run):.3g}" if per_run else "-")
        ratio_rows.append(ratio)
        grow.append((n, nv, ours, mem["ours"]["rss_peak"]))
    return rows, ratio_rows, grow


def exponents(grow):
    """Growth exponent of CPU time in the vertex count between consecutive sizes (log-log slope)."""
    out = []
    for (n0, v0, t0, _), (n1, v1, t1, m1) in itertools.pairwise(grow):
        out.append([f"{n0} -> {n1}", f"{v0} -> {v1}", math.log(t1 / t0) / math.log(v1 / v0), m1])
    return out


def write_visibility(rows, ratio_rows, grow, runs):
    body = table(["obstacles", "vertices", "build", "CPU s (median)", "CPU spread", "wall s", "peak RSS MB",
                  "RSS before MB", "query CPU ms", "max rel. longer"], rows)
    ratios = table(["obstacles", "vertices", "runs", "reference / ours", "pyvisgraph / ours",
                    "extremitypathfinder / ours", "best peer / ours, per run (min-max)"], ratio_rows)
    growth = table(["obstacles", "vertices", "CPU exponent (t ~ V^k)", "peak RSS MB at the larger"],
                   exponents(grow))
    write_section("visibility", f"""## Visibility graph build and shortest-path query

Command: `cablebot bench visibility --write` ({machine()}, shapely {shapely.__version__}; 2 cores
shared with other sessions, so wall time includes waiting for a core: CPU time is the figure to
compare). Seeded environments from `tests/scenes.py`
(30 % concave L/U/T shapes). Each timing row: {runs} fresh processes, each building every graph of
its row in turn (the median of 5 builds up to 100 obstacles, one build beyond): ours, today's
original build kept as `method="reference"`, the peers; so ratios compare builds in the same
process. Medians over the processes and the min-max spread of CPU time. Peak RSS: one more fresh
process per build (the whole process, with Python, numpy and shapely: see "RSS before").
Queries: {QUERIES} random free start/goal pairs, ours including inserting both points into the graph;
"max rel. longer": how much longer the build's paths were than ours at worst.

{body}

Build-time ratios (CPU, medians over the runs; higher means ours is faster):

{ratios}

Growth of our build:

{growth}

How the build stays bounded (issue 12): corner pairs come a block of rows at a time (about
260,000 pairs), a dense tangent test keeps the bitangent ones, from 1,000 corners on occlusion
horizons drop those a near obstacle surely blocks (`core/occlusion.py`: three in four at 1,000
obstacles), and each remaining pair walks a grid of obstacle edges (about two edges a cell) from
one end, stopping at the first edge it enters; the edges of a convex ring supported at an end
corner are skipped.  The exact segment/edge test is the
reference's own (tests compare edges, lengths and codes with the reference on random scenes, and
sample shapely at 300 obstacles).  Ray crossings come from a binary search over the rays sorted by
x, and every word shares one int object per letter: at 1,000 obstacles the ~11 M crossings were
most of the memory.
""")
HEADER = ["obstacles", "k", "expanded (taut)", "expanded (plain)", "transitions (taut)", "transitions (plain)",
          "transitions ratio", "time taut s", "time plain s", "speed-up"]


def bench_pruning():
    rows = []
    for n, k in ((3, 30), (10, 30), (30, 20)):
        env = random_environment(n, seed=n)
        g = VisibilityGraph(env)
        s, t = free_points(env, 2, 7)
        res = {}
        for taut in (True, False):
            st = SearchStats()

            def run(st=st, taut=taut):
                st.expanded = st.pushed = st.scanned = 0
                return list(itertools.islice(successive_classes(g, s, t, taut=taut, stats=st), k))

            tm = median_time(run, 3)
            paths = run()
            res[taut] = (tm, st.expanded, [round(p.length, 6) for p in paths], st.scanned)
        assert res[True][2] == res[False][2], "pruning changed the answer"
        rows.append([n, k, res[True][1], res[False][1], res[True][3], res[False][3],
                     res[False][3] / res[True][3], res[True][0], res[False][0], res[False][0] / res[True][0]])
        note(rows[-1])
    write_section("pruning", f"""## k-class enumeration: tautness pruning on and off

Command: `cablebot bench visibility --write` ({machine()}). The first k homotopy
classes between two free points; both searches return the same lengths (checked).

{table(HEADER, rows)}

Expanded states are nearly equal *by a theorem*, not by accident: among polygonal obstacles a
locally shortest (taut) path is the unique shortest path of its homotopy class, and Dijkstra over
`(vertex, word)` already expands each class's geodesic once.  What tautness pruning removes is the
non-taut *transitions*: the edges examined per expansion.
""")


def bench_untangled():
    """Expanded states of Alg. 1's pair search on paper-fig7, with and without simple-path pruning."""
    from cablebot.core.level import load_level

    level = load_level("paper-fig7")
    g = VisibilityGraph(level.environment, level.anchors)
    s, t = g.n_corners, g.n_corners + 1
    rows = []
    for limit in (600, 800, 1000):
        res = {}
        for simple in (False, True):
            st = SearchStats()

            def run(st=st, simple=simple):
                st.expanded = st.pushed = st.scanned = 0
                return list(successive_classes(g, s, t, limit=limit, simple=simple, stats=st))

            tm = median_time(run, 3)
            paths = run()
            res[simple] = (len(paths), st.expanded, tm)
        rows.append([limit, res[False][0], res[True][0], res[False][1], res[True][1],
                     res[False][1] / res[True][1], res[False][2], res[True][2], res[False][2] / res[True][2]])
        note(rows[-1])
    write_section("untangled", f"""## Alg. 1 pair search: all classes vs untangled classes only

Command: `cablebot bench visibility --write` ({machine()}). paper-fig7, pair c1 -> c2, every class
up to the length limit (`successive_classes(..., simple=False)`) against only the classes whose shortest
path is a simple polyline (`simple=True`, what Alg. 2 can use; tests check that it returns exactly the
untangled subset). This is the pruning that makes the workspace enumeration fast at large L.

{table(["limit", "classes (all)", "classes (untangled)", "expanded (all)", "expanded (untangled)",
        "ratio", "time all s", "time untangled s", "speed-up"], rows)}
""")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--child-time", nargs="+", metavar="N KIND")
    ap.add_argument("--child-memory", nargs=2, metavar=("N", "KIND"))
    ap.add_argument("--sizes", type=int, nargs="*", default=list(SIZES))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--reference-max", type=int, default=1000, help="largest obstacle count for the original build")
    ap.add_argument("--peers-max", type=int, default=300, help="largest obstacle count for the peers")
    ap.add_argument("--only-build", action="store_true", help="skip the pruning and untangled sections")
    args = ap.parse_args()
    if args.child_time:
        print(json.dumps(child_time(int(args.child_time[0]), args.child_time[1:])))
        return
    if args.child_memory:
        print(json.dumps(child_memory(int(args.child_memory[0]), args.child_memory[1])))
        return
    np.random.seed(0)
    require_peers()
    if not args.only_build:
        bench_untangled()
        bench_pruning()
    write_visibility(*bench_visibility(args.sizes, args.runs, args.reference_max, args.peers_max), args.runs)


if __name__ == "__main__":
    main()
