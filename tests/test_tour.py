"""Multi-task tours (§VI): the augmented-graph A* against Held-Karp over in-workspace distances.

The distances fed to Held-Karp come from the polygon oracle of ``test_motion`` (shapely covers on
the workspace polygon's own corners), not from the planner's graph.
"""

from __future__ import annotations

import itertools
import json
import math
import random
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString

from cablebot.core.errors import CablebotError
from cablebot.core.level import Level, load_level
from cablebot.core.motion import OutsideWorkspaceError
from cablebot.core.tour import plan_tour, tour_search, workspace_graph
from cablebot.sandbox.cli import main
from tests.test_motion import (  # noqa: F401  (fixtures)
    ANCHORS,
    covered,
    fig7,
    fig7_env,
    inside_points,
    polygon_shortest,
    random_workspaces,
)


def held_karp(d: list[list[float]]) -> float:
    """Shortest walk 0 -> all of 2..k+1 -> 1 over the metric ``d`` (node 0 start, 1 goal)."""
    tasks = list(range(2, len(d)))
    m = len(tasks)
    dp: dict[tuple[int, int], float] = {}
    for i, t in enumerate(tasks):
        dp[(1 << i, i)] = d[0][t]
    for mask in range(1, 1 << m):
        for i in range(m):
            if not mask >> i & 1 or (mask, i) not in dp:
                continue
            base = dp[(mask, i)]
            for j in range(m):
                if mask >> j & 1:
                    continue
                key = (mask | 1 << j, j)
                val = base + d[tasks[i]][tasks[j]]
                if val < dp.get(key, math.inf):
                    dp[key] = val
    if m == 0:
        return d[0][1]
    full = (1 << m) - 1
    return min(dp[(full, i)] + d[tasks[i]][1] for i in range(m))


def oracle_distances(poly, pts) -> list[list[float]]:
    n = len(pts)
    d = [[0.0] * n for _ in range(n)]
    for i, j in itertools.combinations(range(n), 2):
        if pts[i] != pts[j]:
            d[i][j] = d[j][i] = polygon_shortest(poly, pts[i], pts[j])
    return d


def fig7_level(tasks, robot=(100.0, 60.0)) -> Level:
    return Level("fig7-tasks", "", "", fig7_env(), tuple(ANCHORS), robot=robot, tasks=tuple(tasks), limit=1000)


@pytest.mark.parametrize(("m", "seed"), [(0, 1), (1, 2), (3, 3), (5, 4), (7, 5), (8, 6), (10, 7), (10, 8)])
def test_tour_equals_held_karp(fig7, m, seed):  # noqa: F811
    env, b, mo = fig7
    rng = random.Random(seed)
    start = inside_points(mo, env, 1, seed=100 + seed)[0]
    goal = start if rng.random() < 0.5 else inside_points(mo, env, 1, seed=200 + seed)[0]
    tasks = inside_points(mo, env, m, seed=seed)
    wg = workspace_graph(env, b.polygon, [start, goal, *tasks])
    tour = tour_search(wg, wg.query[0], wg.query[1], wg.query[2:])
    expected = held_karp(oracle_distances(b.polygon, [start, goal, *tasks]))
    assert tour.length == pytest.approx(expected, abs=1e-6)
    # the walk itself: right ends, every task on it, inside the workspace, length recomputed
    assert tour.points[0] == start and tour.points[-1] == goal
    assert sorted(tour.order) == list(range(m))
    assert all(t in tour.points for t in tasks)
    assert covered(b.polygon, tour.points)
    recomputed = sum(math.dist(p, q) for p, q in itertools.pairwise(tour.points))
    assert recomputed == pytest.approx(tour.length, abs=1e-9)
    # visiting in the reported order along in-workspace shortest paths costs the same
    seq = [start, *(tasks[i] for i in tour.order), goal]
    d = oracle_distances(b.polygon, seq)
    assert sum(d[i][i + 1] for i in range(len(seq) - 1)) == pytest.approx(tour.length, abs=1e-6)


def test_random_scene_tours_equal_held_karp(random_workspaces):  # noqa: F811
    for seed, env, b, m in random_workspaces:
        start, *tasks = inside_points(m, env, 7, seed=seed + 50)
        wg = workspace_graph(env, b.polygon, [start, start, *tasks])
        tour = tour_search(wg, wg.query[0], wg.query[1], wg.query[2:])
        expected = held_karp(oracle_distances(b.polygon, [start, start, *tasks]))
        assert tour.length == pytest.approx(expected, abs=1e-6), seed
        assert covered(b.polygon, tour.points)


def test_duplicate_tasks_and_task_at_start(fig7):  # noqa: F811
    env, b, mo = fig7
    start = (100.0, 60.0)
    tasks = [(30.0, 40.0), (30.0, 40.0), start, (120.0, 185.0)]
    wg = workspace_graph(env, b.polygon, [start, start, *tasks])
    tour = tour_search(wg, wg.query[0], wg.query[1], wg.query[2:])
    assert sorted(tour.order) == [0, 1, 2, 3]
    assert tour.order[0] == 2  # the task at the start is done at once
    expected = held_karp(oracle_distances(b.polygon, [start, start, (30.0, 40.0), (120.0, 185.0)]))
    assert tour.length == pytest.approx(expected, abs=1e-6)


def test_twelve_tasks_are_solved(fig7):  # noqa: F811
    env, b, mo = fig7
    tasks = inside_points(mo, env, 12, seed=12)
    plan = plan_tour(fig7_level(tasks), boundaries=[b])
    assert sorted(plan.order) == list(range(12))
    assert plan.path[0] == plan.path[-1] == (100.0, 60.0)
    assert covered(b.polygon, plan.path)
    assert plan.expanded > 0 and plan.samples[0].t == 0.0
    assert plan.samples[-1].robot == plan.path[-1]


def test_plan_tour_goal_and_samples(fig7):  # noqa: F811
    env, b, mo = fig7
    tasks = [(30.0, 40.0), (60.0, 170.0)]
    plan = plan_tour(fig7_level(tasks), boundaries=[b], goal=(120.0, 185.0), speed=25.0, dt=0.2)
    assert plan.path[-1] == (120.0, 185.0)
    assert plan.samples[-1].t == pytest.approx(plan.length / 25.0)
    assert all(len(s.cables) == 4 for s in plan.samples)
    for s in plan.samples:
        for c in s.cables:
            assert c.points[0] == s.robot and c.points[-1] == ANCHORS[c.anchor]


def test_tasks_outside_the_workspace_are_named(fig7):  # noqa: F811
    _, b, _ = fig7
    level = fig7_level([(30.0, 40.0), (170.0, 150.0), (10.0, 100.0)])
    outside = r"tasks t2 \(170, 150\), t3 \(10, 100\) are outside workspace #1 \(--workspace 1\)"
    with pytest.raises(OutsideWorkspaceError, match=outside):
        plan_tour(level, boundaries=[b], workspace=0)
    with pytest.raises(OutsideWorkspaceError, match=r"task t2 \(170, 150\), task t3 \(10, 100\) are in no workspace"):
        plan_tour(level, boundaries=[b])
    with pytest.raises(CablebotError, match="workspace index 3 does not exist"):
        plan_tour(level, boundaries=[b], workspace=3)
    with pytest.raises(CablebotError, match="no robot"):
        plan_tour(replace(level, robot=None), boundaries=[b])
    with pytest.raises(OutsideWorkspaceError, match="goal"):
        plan_tour(fig7_level([]), boundaries=[b], workspace=0, goal=(170.0, 150.0))


# ---------------------------------------------------------------------------- the level and CLI


@pytest.fixture(scope="module")
def fig15():
    from cablebot.core.workspace import level_workspaces

    level = load_level("paper-fig15")
    return level, level_workspaces(level)


def test_paper_fig15_expectations(fig15):
    """The level's ``expect`` block: tour length and order, the workspace is non-convex."""
    level, boundaries = fig15
    exp = level.expect
    plan = plan_tour(level, boundaries=boundaries)
    assert plan.workspace == exp["tour_workspace"]
    assert plan.length == pytest.approx(exp["tour_length"], abs=1e-3)
    # a closed tour run backwards is just as short: accept either direction
    assert list(plan.order) in (exp["tour_order"], exp["tour_order"][::-1])
    poly = boundaries[plan.workspace].polygon
    assert poly.convex_hull.area > poly.area + 1  # non-convex
    assert len(level.tasks) == 12 and plan.path[0] == plan.path[-1] == level.robot
    pts = [level.robot, level.robot, *level.tasks]
    assert plan.length == pytest.approx(held_karp(oracle_distances(poly, pts)), abs=1e-6)


def test_cli_tour_json(capsys):
    assert main(["tour", "paper-fig15", "--json", "--speed", "80"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {"workspace", "order", "length", "path", "samples"}
    assert sorted(out["order"]) == list(range(12))
    s = out["samples"][0]
    assert set(s) >= {"t", "robot", "cables"} and len(s["cables"]) == 4
    assert set(s["cables"][0]) >= {"length", "velocity", "points"}
    assert out["path"][0] == out["path"][-1] == [100, 100]
    assert out["samples"][-1]["t"] == pytest.approx(out["length"] / 80, abs=1e-6)


def test_cli_tour_table_and_errors(capsys):
    assert main(["tour", "paper-fig15", "--goal", "100,60"]) == 0
    text = capsys.readouterr().out
    assert "order" in text and "length" in text
    assert main(["tour", "paper-fig15", "--workspace", "99"]) == 2
    assert "--workspace 99: the level has" in capsys.readouterr().err
    assert main(["tour", "paper-fig15", "--workspace", "0"]) == 2
    assert "counts from 1" in capsys.readouterr().err
    assert main(["tour", "paper-fig15", "--speed", "-1"]) == 2
    assert "speed" in capsys.readouterr().err
    assert main(["tour", "paper-fig15", "--goal", "100,30"]) == 2  # inside obstacle a
    assert "the goal (100, 30) is in no workspace" in capsys.readouterr().err


def test_segments_of_tour_stay_inside(fig15):
    level, boundaries = fig15
    plan = plan_tour(level, boundaries=boundaries, dt=1.0)
    grown = boundaries[plan.workspace].polygon.buffer(1e-6)
    assert all(grown.covers(LineString([p, q])) for p, q in itertools.pairwise(plan.path))


def test_lazy_heuristic_path_agrees(fig7, monkeypatch):  # noqa: F811
    """Without the precomputed tables (used for large M) the search gives the same optimum."""
    import cablebot.core.tour

    env, b, mo = fig7
    start = (100.0, 60.0)
    tasks = inside_points(mo, env, 8, seed=21)
    wg = workspace_graph(env, b.polygon, [start, start, *tasks])
    q = wg.query
    with_tables = tour_search(wg, q[0], q[1], q[2:], method="reference")
    monkeypatch.setattr(cablebot.core.tour, "_TABLE_LIMIT", 0)
    lazy = tour_search(wg, q[0], q[1], q[2:], method="reference")
    plain = tour_search(wg, q[0], q[1], q[2:], heuristic=False, method="reference")
    assert tour_search(wg, q[0], q[1], q[2:]).length == pytest.approx(with_tables.length, abs=1e-9)
    assert lazy.length == pytest.approx(with_tables.length, abs=1e-9)
    assert plain.length == pytest.approx(with_tables.length, abs=1e-9)
    assert with_tables.expanded < plain.expanded


def test_no_tasks_is_the_plain_path(fig7):  # noqa: F811
    _, b, mo = fig7
    stay = plan_tour(fig7_level([]), boundaries=[b])
    assert stay.length == 0 and stay.path == ((100.0, 60.0),) and stay.order == ()
    assert len(stay.samples) == 1 and stay.samples[0].t == 0
    go = plan_tour(fig7_level([]), boundaries=[b], goal=(60.0, 170.0))
    assert go.length == pytest.approx(mo.path((100.0, 60.0), (60.0, 170.0)).length, abs=1e-9)


def test_cli_gif_option_calls_the_gif_writer(monkeypatch, tmp_path, capsys):
    import sys
    import types

    calls = []
    fake = types.ModuleType("cablebot.sandbox.render.gif")
    fake.write_tour_gif = lambda level, plan, path: calls.append((level.name, plan.length, path)) or Path(path)
    monkeypatch.setitem(sys.modules, "cablebot.sandbox.render.gif", fake)
    out = tmp_path / "tour.gif"
    assert main(["tour", "paper-fig15", "--gif", str(out), "--dt", "1"]) == 0
    assert calls == [("paper-fig15", pytest.approx(770.565, abs=1e-3), str(out))]
    assert f"wrote {out}" in capsys.readouterr().err.splitlines()  # says where the GIF went
    monkeypatch.setitem(sys.modules, "cablebot.sandbox.render.gif", None)  # as if the module were missing
    assert main(["tour", "paper-fig15", "--gif", str(out), "--dt", "1"]) == 2
    assert "GIF export is unavailable" in capsys.readouterr().err


def test_in_workspace_edges_give_the_paper_class_paths(fig7):  # noqa: F811
    """Distances over the restricted graph equal P(v, v', h(v' v'')) of §V-A, pair by pair."""
    from cablebot.core.workspace_graph import dijkstra as _dijkstra

    env, b, mo = fig7
    pts = inside_points(mo, env, 6, seed=31)
    wg = workspace_graph(env, b.polygon, pts)
    for i, j in itertools.combinations(range(len(pts)), 2):
        d = _dijkstra(wg.adjacency, wg.query[i])[wg.query[j]]
        assert d == pytest.approx(mo.path(pts[i], pts[j]).length, abs=1e-9)


def test_tasks_on_the_workspace_boundary(fig7):  # noqa: F811
    """Tasks at obstacle corners of the boundary and on its edges (the top edge, a wrapped side)."""
    env, b, mo = fig7
    tasks = [(55.0, 140.0), (65.0, 100.0), (100.0, 200.0), (127.5, 20.0), (27.5, 57.5)]
    start = (100.0, 60.0)
    wg = workspace_graph(env, b.polygon, [start, start, *tasks])
    tour = tour_search(wg, wg.query[0], wg.query[1], wg.query[2:])
    expected = held_karp(oracle_distances(b.polygon, [start, start, *tasks]))
    assert tour.length == pytest.approx(expected, abs=1e-6)
    plan = plan_tour(fig7_level(tasks), boundaries=[b], dt=0.5)
    assert plan.length == pytest.approx(expected, abs=1e-6)


def test_tasks_split_between_workspaces_are_reported():
    from cablebot.core.workspace import level_workspaces

    level = load_level("paper-fig7")
    ws = level_workspaces(level)[:2]
    grid = [(float(x), float(y)) for x in range(5, 200, 10) for y in range(5, 200, 10)]
    only = [[p for p in grid if ws[k].polygon.contains(shapely.Point(p))
             and not ws[1 - k].polygon.buffer(1e-3).contains(shapely.Point(p))] for k in (0, 1)]
    both = [p for p in grid if all(w.polygon.contains(shapely.Point(p)) for w in ws)]
    assert only[0] and only[1] and both
    split = replace(level, robot=both[0], cables=(), tasks=(only[0][0], only[1][0]))  # no cables: no class to keep
    t1, t2 = (f"task t{i + 1} ({p[0]:g}, {p[1]:g})" for i, p in enumerate(split.tasks))
    with pytest.raises(OutsideWorkspaceError, match="no workspace holds the robot, the goal and all tasks together: "
                       rf"the best, #1, leaves out {re.escape(t2)}"):
        plan_tour(split, boundaries=ws)
    assert t1


# ---------------------------------------------------------------------------- Held-Karp at scale


def brute_force(d: list[list[float]]) -> float:
    """Every order of the tasks (node 0 start, 1 goal): the oracle for small instances."""
    tasks = range(2, len(d))
    return min(
        sum(d[a][b] for a, b in itertools.pairwise([0, *perm, 1])) for perm in itertools.permutations(tasks)
    )


@given(st.integers(1, 7), st.integers(0, 2**32 - 1), st.booleans())
@settings(deadline=None)
def test_held_karp_equals_brute_force_on_random_metrics(k, seed, closed):
    """Random graph metrics (shortest paths over random edge weights): the DP against every order."""
    from cablebot.core.tour import held_karp as dp

    rng = random.Random(seed)
    n = k + 2
    d = [[0.0 if i == j else rng.uniform(1, 100) for j in range(n)] for i in range(n)]
    for i, j in itertools.combinations(range(n), 2):
        d[j][i] = d[i][j]
    for m, i, j in itertools.product(range(n), repeat=3):  # metric closure (Floyd-Warshall)
        d[i][j] = min(d[i][j], d[i][m] + d[m][j])
    if closed:
        d[1] = list(d[0])
        for row in d:
            row[1] = row[0]
    arr = np.asarray(d)
    length, order = dp(arr[2:, 2:], arr[0, 2:], arr[2:, 1])
    assert length == pytest.approx(brute_force(d), abs=1e-9)
    assert sorted(order) == list(range(k))
    walk = [0, *(i + 2 for i in order), 1]
    assert sum(d[a][b] for a, b in itertools.pairwise(walk)) == pytest.approx(length, abs=1e-9)


def test_held_karp_and_reference_agree_on_random_workspaces(random_workspaces):  # noqa: F811
    """The default DP and today's augmented-graph A* give the same optimum (and the plain DP oracle)."""
    for seed, env, b, m in random_workspaces:
        for k in (4, 9):
            start, goal, *tasks = inside_points(m, env, k + 2, seed=seed + 70 + k)
            wg = workspace_graph(env, b.polygon, [start, goal, *tasks])
            q = wg.query
            fast = tour_search(wg, q[0], q[1], q[2:])
            ref = tour_search(wg, q[0], q[1], q[2:], method="reference")
            assert fast.length == pytest.approx(ref.length, abs=1e-9), seed
            expected = held_karp(oracle_distances(b.polygon, [start, goal, *tasks]))
            assert fast.length == pytest.approx(expected, abs=1e-6), seed
            assert fast.points[0] == start and fast.points[-1] == goal and covered(b.polygon, fast.points)
            recomputed = sum(math.dist(p, r) for p, r in itertools.pairwise(fast.points))
            assert recomputed == pytest.approx(fast.length, abs=1e-9)


@pytest.mark.parametrize("seed", [1])
def test_twenty_tasks_on_a_circle(seed):
    """20 tasks in convex position in an empty room: the optimal closed tour is the polygon itself."""
    from shapely.geometry import box

    from cablebot.core.environment import Environment

    rng = random.Random(seed)
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(21))
    pts = [(round(50 + 40 * math.cos(a), 6), round(50 + 40 * math.sin(a), 6)) for a in angles]
    start, tasks = pts[0], pts[1:]
    rng.shuffle(tasks)
    wg = workspace_graph(Environment(100, 100), box(0, 0, 100, 100), [start, start, *tasks])
    tour = tour_search(wg, wg.query[0], wg.query[1], wg.query[2:])
    perimeter = sum(math.dist(p, r) for p, r in itertools.pairwise([*pts, pts[0]]))
    assert tour.length == pytest.approx(perimeter, abs=1e-9)
    visited = [tasks[i] for i in tour.order]
    assert visited in (pts[1:], pts[1:][::-1])


def test_unknown_tour_method_is_named(fig7):  # noqa: F811
    env, b, _ = fig7
    wg = workspace_graph(env, b.polygon, [(100.0, 60.0)])
    with pytest.raises(CablebotError, match="unknown tour method 'fast'"):
        tour_search(wg, 0, 0, [], method="fast")


def test_too_many_tasks_are_refused(fig7):  # noqa: F811
    env, b, mo = fig7
    pts = inside_points(mo, env, 21, seed=5)
    wg = workspace_graph(env, b.polygon, [pts[0], *pts])
    with pytest.raises(CablebotError, match="21 tasks: at most 20"):
        tour_search(wg, wg.query[0], wg.query[0], wg.query[1:])
