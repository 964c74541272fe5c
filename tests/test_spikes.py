"""A workspace boundary that runs out to a winch and back (a *spike*) still holds the winch (§V, §VI).

Two neighbouring boundary paths can share their last and first segments: the loop runs out to the
anchor and straight back, enclosing nothing there.  The winch lies on the boundary, so it is in
the closed workspace, and so are the segments its cable runs along.  Before the fix the tracker
and the tour called such a winch "outside the workspace"; on 20-obstacle rooms with the cables'
own workspace that happened for 11 of 12 seeds.

Oracles, independent of :func:`cablebot.core.motion.spikes`: the closed region is the enclosed
faces united with the loop line itself (shapely); in-region distances come from Dijkstra over the
region's own corners joined where shapely covers the segment; tours are checked by Held-Karp over
those distances; cable classes by the h-augmented search (``shortest_in_class``).
"""

from __future__ import annotations

import heapq
import itertools
import math
import random

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString

from cablebot.core.boundary import Boundary, loop_region
from cablebot.core.environment import Environment
from cablebot.core.level import Level
from cablebot.core.motion import WorkspaceMotion, spikes, workspace_region
from cablebot.core.search import shortest_in_class, shortest_path
from cablebot.core.tour import plan_tour
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import boundary_from_cables, valid_boundaries
from tests.scenes import random_environment
from tests.test_tour import held_karp

TOL = 1e-6


def closed_region(b: Boundary) -> shapely.Geometry:
    """Oracle: the faces the loop encloses and the loop itself (every boundary point is in)."""
    return shapely.unary_union([b.polygon, LineString(b.closed())])


def region_distances(region: shapely.Geometry, pts: list[tuple[float, float]]) -> list[list[float]]:
    """Shortest in-region distances between ``pts`` over the region's corners (vectorised covers)."""
    grown = region.buffer(1e-7)
    shapely.prepare(grown)
    corners = sorted({(float(x), float(y)) for x, y in shapely.get_coordinates(region)} - set(pts))
    nodes = np.asarray([*pts, *corners], float)
    i, j = np.triu_indices(len(nodes), 1)
    ok = shapely.covers(grown, shapely.linestrings(np.stack([nodes[i], nodes[j]], axis=1)))
    adj: list[list[tuple[int, float]]] = [[] for _ in nodes]
    for a, b in zip(i[ok].tolist(), j[ok].tolist(), strict=True):
        d = math.dist(nodes[a], nodes[b])
        adj[a].append((b, d))
        adj[b].append((a, d))
    return [_dijkstra(adj, s)[: len(pts)] for s in range(len(pts))]


def _dijkstra(adj: list[list[tuple[int, float]]], s: int) -> list[float]:
    dist = [math.inf] * len(adj)
    dist[s] = 0.0
    heap = [(0.0, s)]
    while heap:
        d, v = heapq.heappop(heap)
        if d <= dist[v]:
            for w, c in adj[v]:
                if d + c < dist[w]:
                    dist[w] = d + c
                    heapq.heappush(heap, (d + c, w))
    return dist


def free_points(region: shapely.Geometry, env: Environment, k: int, seed: int) -> list[tuple[float, float]]:
    rng = random.Random(seed)
    out: list[tuple[float, float]] = []
    while len(out) < k:
        p = (float(rng.randint(1, int(env.width) - 1)), float(rng.randint(1, int(env.height) - 1)))
        if region.contains(shapely.Point(p)) and env.contains_free(p):
            out.append(p)
    return out


def check_cables(m: WorkspaceMotion, region: shapely.Geometry, robots: list[tuple[float, float]]) -> None:
    """Tracker cables = the paper's (class from the walk, then the h-augmented search) = the oracle."""
    for r in robots:
        fast = m.tracker.cables(r)
        words = m.cable_words(r)
        d = region_distances(region, [r, *m.anchors])[0]
        for i, c in enumerate(fast):
            assert c.word == words[i], (r, i)
            assert c.length == pytest.approx(shortest_in_class(m.graph, m.anchors[i], r, words[i]).length, abs=TOL)
            assert c.length == pytest.approx(d[i + 1], abs=TOL), (r, i)
            assert region.buffer(1e-6).covers(LineString(c.points))


def spiked_workspace() -> tuple[Environment, Boundary]:
    """Two obstacles; the third workspace runs out to the winch (144, 144) and back past (124, 121)."""
    env = random_environment(2, 0, concave=0.5)
    s = env.width
    b = valid_boundaries(env, [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)], 4.6 * s)[2]
    return env, b


def test_spikes_are_the_loops_out_and_back_runs() -> None:
    env, b = spiked_workspace()
    assert spikes(b.ring) == [((144.0, 144.0), (124.0, 121.0))]
    assert spikes([(0.0, 0.0), (0.0, 10.0), (10.0, 10.0), (10.0, 0.0)]) == []
    assert b.connected and b.polygon.distance(shapely.Point(144, 144)) > 1  # the faces alone miss the winch
    region = workspace_region(b.ring)
    assert region.equals(closed_region(b))
    assert region.area == pytest.approx(loop_region(b.ring).area)  # a spike adds no area


def test_a_winch_at_a_spike_is_inside_and_its_cable_runs_along_the_spike() -> None:
    env, b = spiked_workspace()
    m = WorkspaceMotion.of(env, b)
    assert all(m.contains(a) for a in m.anchors)
    region = closed_region(b)
    robots = free_points(b.polygon, env, 5, seed=1)
    check_cables(m, region, robots)
    cable = m.tracker.cables(robots[0])[2]
    assert cable.points[:2] == ((144.0, 144.0), (124.0, 121.0))


@pytest.mark.parametrize("m", [1, 4, 6])
def test_spiked_workspace_tour_equals_held_karp(m: int) -> None:
    env, b = spiked_workspace()
    start, *tasks = free_points(b.polygon, env, m + 1, seed=10 + m)
    level = Level("spike", "", "", env, tuple(p.points[0] for p in b.paths), start, (), tuple(tasks), 1000.0)
    plan = plan_tour(level, boundaries=[b], dt=0.5)
    region = closed_region(b)
    assert plan.length == pytest.approx(held_karp(region_distances(region, [start, start, *tasks])), abs=TOL)
    assert b.polygon.buffer(1e-6).covers(LineString(plan.path))  # the robot never needs the spike
    cables = [s.cables for s in plan.samples]
    assert all(c.points[-1] == (144.0, 144.0) and (124.0, 121.0) in c.points for cs in cables for c in cs[2:3])


def cables_scene(seed: int) -> tuple[Environment, Boundary, Level]:
    """The cluttered-20 recipe: 20 obstacles, corner winches, cables the shortest paths to the robot."""
    env = random_environment(20, seed, size=200, radius=(6, 14))
    anchors = [(0.0, 0.0), (0.0, 200.0), (200.0, 200.0), (200.0, 0.0)]
    g = VisibilityGraph(env, anchors)
    solid = shapely.unary_union([o.polygon for o in env.obstacles]).buffer(2)
    grid = [(float(x), float(y)) for x, y in itertools.product(range(80, 121, 4), repeat=2)]
    robot = min((p for p in grid if not solid.covers(shapely.Point(p))), key=lambda p: math.dist(p, (100, 100)))
    cables = tuple(shortest_path(g, robot, a).points for a in anchors)
    b = boundary_from_cables(env, anchors, robot, cables, graph=g)
    tasks = tuple(free_points(b.polygon, env, 5, seed=seed))
    return env, b, Level(f"cables-{seed}", "", "", env, tuple(anchors), robot, cables, tasks, 2000.0)


@pytest.mark.parametrize("seed", range(12))
def test_cluttered_cable_workspaces_plan_tours(seed: int) -> None:
    env, b, level = cables_scene(seed)
    plan = plan_tour(level, boundaries=[b], dt=0.5)
    region = closed_region(b)
    pts = [level.robot, level.robot, *level.tasks]
    assert plan.length == pytest.approx(held_karp(region_distances(region, pts)), abs=TOL)
    assert region.buffer(1e-6).covers(LineString(plan.path))
    m = WorkspaceMotion.of(env, b)
    check_cables(m, region, [plan.samples[k].robot for k in (0, len(plan.samples) // 2)])
