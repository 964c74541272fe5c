"""Independent oracles for tests: shapely-only geometry, brute force, no planner code."""

from __future__ import annotations

import heapq
import itertools
import math

import shapely
from shapely.geometry import LineString, Point

from cablebot.core.environment import Environment


def walled_solid(env: Environment):
    """Shapely: the obstacles and everything outside the room, as one geometry."""
    w, h = env.width, env.height
    outside = shapely.box(-w, -h, 2 * w, 2 * h).difference(shapely.box(0, 0, w, h))
    return shapely.unary_union([outside, *(o.polygon for o in env.obstacles)])


def segment_free(env: Environment, a, b, *, r: float = 1e-4) -> bool:
    """Shapely: the open segment misses the interior of the obstacles and walls, and passes no
    contact between two solids (docs/design.md §3: contacts are solid).

    At every obstacle corner on the open segment, a small disc is cut in two by the segment's
    line: when both halves hold some solid, the segment runs between two touching solids.
    """
    if a == b or not env.obstacles:
        return True
    solid = walled_solid(env)
    line = LineString([a, b])
    if solid.relate_pattern(line, "T********"):
        return False
    (ax, ay), (bx, by) = a, b
    nx, ny = -(by - ay), bx - ax
    big = 4 * (env.width + env.height)
    for o in env.obstacles:
        for v in o.points:
            if v in (tuple(a), tuple(b)) or line.distance(Point(v)) > 1e-12:
                continue
            disc = Point(v).buffer(r)
            halves = [shapely.Polygon([(ax - big * (bx - ax), ay - big * (by - ay)),
                                       (bx + big * (bx - ax), by + big * (by - ay)),
                                       (bx + big * (bx - ax) + s * big * nx, by + big * (by - ay) + s * big * ny),
                                       (ax - big * (bx - ax) + s * big * nx, ay - big * (by - ay) + s * big * ny)])
                      for s in (1, -1)]
            if all(solid.intersection(disc.intersection(hp)).area > 1e-3 * r * r for hp in halves):
                return False
    return True


def sealed_shortest_length(env: Environment, s, t, *, eps: float = 1e-6) -> float:
    """Shortest path length with every obstacle grown by ``eps`` (mitred): a gap of width zero
    closes, so contacts are solid without any knowledge of them.  Exact up to O(eps) per bend."""
    w, h = env.width, env.height
    grown = shapely.unary_union([o.polygon.buffer(eps, join_style="mitre") for o in env.obstacles])
    free = shapely.box(0, 0, w, h).difference(grown)
    pts = [tuple(map(float, s)), tuple(map(float, t))]
    for poly in getattr(free, "geoms", [free]):
        for ring in [poly.exterior, *poly.interiors]:
            pts += [tuple(c) for c in ring.coords[:-1]]
    room = free.buffer(1e-9)
    shapely.prepare(room)
    return visibility_distance(pts, lambda a, b: room.contains(LineString([a, b])))


def path_valid(env: Environment, points) -> bool:
    """Every segment free, every point in the rectangle."""
    inside = all(0 <= x <= env.width and 0 <= y <= env.height for x, y in points)
    return inside and all(segment_free(env, a, b) for a, b in itertools.pairwise(points))


def visibility_distance(pts, joinable) -> float:
    """Dijkstra from ``pts[0]`` to ``pts[1]`` over the pairs of ``pts`` that ``joinable(a, b)`` allows."""
    n = len(pts)
    adj: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    for i, j in itertools.combinations(range(n), 2):
        if pts[i] == pts[j] or joinable(pts[i], pts[j]):
            d = math.dist(pts[i], pts[j])
            adj[i].append((j, d))
            adj[j].append((i, d))
    dist = [math.inf] * n
    dist[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, v = heapq.heappop(heap)
        if v == 1:
            return d
        if d > dist[v]:
            continue
        for w, c in adj[v]:
            if d + c < dist[w]:
                dist[w] = d + c
                heapq.heappush(heap, (d + c, w))
    return math.inf


def naive_shortest_length(env: Environment, s, t) -> float:
    """Dijkstra over ALL obstacle vertices with shapely visibility (no bitangent filter)."""
    pts = [tuple(map(float, s)), tuple(map(float, t))]
    pts += [p for o in env.obstacles for p in o.points]
    if env.obstacles:
        shapely.prepare(env.solid)
    return visibility_distance(pts, lambda a, b: segment_free(env, a, b))


def crossing_word(env: Environment, points) -> list[tuple[str, int]]:
    """h-signature by shapely: intersect each segment with each ray as a closed vertical segment.

    Follows docs/design.md §3 independently of core.homotopy: only crossings above the representative
    point; a point with x == ray x counts as right of the ray (half-open rule).
    """
    letters: list[tuple[float, str, int]] = []
    pos = 0.0
    for a, b in itertools.pairwise(points):
        seg_len = math.dist(a, b)
        for o in env.obstacles:
            zx, zy = o.rep
            a_right, b_right = a[0] >= zx, b[0] >= zx
            if a_right == b_right:
                continue
            ray = LineString([(zx, zy), (zx, env.height + 1.0)])
            x = LineString([a, b]).intersection(ray)
            if x.is_empty:
                continue
            p = x if x.geom_type == "Point" else x.centroid
            if p.y <= zy:
                continue
            along = pos + Point(a).distance(p)
            letters.append((along, o.id, 1 if a_right else -1))
        pos += seg_len
    letters.sort(key=lambda t: t[0])
    out: list[tuple[str, int]] = []
    for _, name, e in letters:
        if out and out[-1] == (name, -e):
            out.pop()
        else:
            out.append((name, e))
    return out


def locally_taut(env: Environment, points, eps: float = 1e-3) -> bool:
    """At every bend, the shortcut between points just before and after it enters an obstacle."""
    for u, v, w in zip(points, points[1:], points[2:]):
        du, dw = math.dist(u, v), math.dist(v, w)
        a = (v[0] + (u[0] - v[0]) * eps / du, v[1] + (u[1] - v[1]) * eps / du)
        b = (v[0] + (w[0] - v[0]) * eps / dw, v[1] + (w[1] - v[1]) * eps / dw)
        cross = (v[0] - u[0]) * (w[1] - v[1]) - (v[1] - u[1]) * (w[0] - v[0])
        if abs(cross) < 1e-12 * du * dw:
            return False  # straight-through or reversal at a vertex: not a bend
        if segment_free(env, a, b):
            return False
    return True
