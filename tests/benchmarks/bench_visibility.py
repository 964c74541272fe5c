"""Visibility-graph build and shortest-path queries, ours against peers in the same process.

Run: ``cablebot bench visibility [--write]``: the peers (``PEERS``; extremitypathfinder pins
numpy < 2) run in their own virtual environment, which ``cablebot bench`` creates once and reuses,
so the user's numpy stays as it is.  Prints (and with ``--write`` records) the ``untangled``,
``pruning`` and ``visibility`` sections of RESULTS.md.
Same seeded environments for everyone (tests/scenes.py); query pairs are free points.
"""

from __future__ import annotations

import itertools
import math
import random
import sys

import numpy as np
import shapely
from shapely.geometry import LineString

from cablebot.core.search import SearchStats, shortest_path, successive_classes
from cablebot.core.visibility import VisibilityGraph
from tests.benchmarks._results import machine, median_time, note, table, write_section
from tests.scenes import random_environment

PEERS = ["pyvisgraph>=0.2", "extremitypathfinder>=2.7"]
"""What this script needs beyond cablebot: ``cablebot bench`` installs it in the peers' environment."""

SIZES = (3, 10, 30, 100)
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


def naive_build(env):
    """Baseline: every pair of obstacle vertices tested with shapely against the obstacle union."""
    pts = [p for o in env.obstacles for p in o.points]
    solid = env.solid
    shapely.prepare(solid)
    segs = [LineString([a, b]) for a, b in itertools.combinations(pts, 2)]
    return int((~shapely.relate_pattern(segs, solid, "T********")).sum())


def ours_query(g, s, t):
    return shortest_path(g, s, t).length


def bench_visibility():
    rows = []
    for n in SIZES:
        env = random_environment(n, seed=n)
        nv = sum(len(o.points) for o in env.obstacles)
        rep = 5 if n < 100 else 3
        ours_g = VisibilityGraph(env)
        t_ours = median_time(lambda: VisibilityGraph(env), rep)
        qs = list(zip(free_points(env, QUERIES, 1), free_points(env, QUERIES, 2), strict=True))
        t_q_ours = median_time(lambda: [ours_query(ours_g, s, t) for s, t in qs], 3) / QUERIES
        ours_len = [ours_query(ours_g, s, t) for s, t in qs]
        row = {"obstacles": n, "vertices": nv, "ours build s": t_ours, "ours query ms": 1e3 * t_q_ours,
               "ours edges": ours_g.n_edges}
        for name, (build, query) in peers(env).items():
            t_b = median_time(build, 1 if n == 100 else 3)
            pg = build()
            t_q = median_time(lambda: [query(pg, s, t) for s, t in qs], 1) / QUERIES
            lens = [query(pg, s, t) for s, t in qs]
            diff = max((b - a) / a for a, b in zip(ours_len, lens, strict=True) if a > 0)
            row[f"{name} build s"] = t_b
            row[f"{name} query ms"] = 1e3 * t_q
            row[f"{name} max rel. longer"] = diff
        if n <= 30:
            row["naive build s"] = median_time(lambda: naive_build(env), 1)
        else:
            row["naive build s"] = "-"
        rows.append(row)
        note(row)
    header = list(rows[-1].keys())
    body = table(header, [[r.get(h, "-") for h in header] for r in rows])
    ratio_rows = []
    for r in rows:
        best_b = min(r["pyvisgraph build s"], r["extremitypathfinder build s"])
        best_q = min(r["pyvisgraph query ms"], r["extremitypathfinder query ms"])
        ratio_rows.append([r["obstacles"], best_b / r["ours build s"], best_q / r["ours query ms"]])
    ratios = table(["obstacles", "build: best peer / ours", "query: best peer / ours"], ratio_rows)
    write_section("visibility", f"""## Visibility graph build and shortest-path query

Command: `cablebot bench visibility --write` ({machine()}, 2 cores; medians).
Seeded environments from `tests/scenes.py` (30 % concave L/U/T shapes). Queries: {QUERIES} random
free start/goal pairs, our time includes inserting both points into the graph. "max rel. longer":
how much longer the peer's path was than ours at worst (negative would mean ours is longer).

{body}

Speed-up of ours over the best peer (higher is better):

{ratios}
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


if __name__ == "__main__":
    require_peers()
    np.random.seed(0)
    bench_untangled()
    bench_pruning()
    bench_visibility()
