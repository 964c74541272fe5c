"""Seeded random environments for property tests and benchmarks (integer coordinates).

Convex obstacles are rounded random polygons; concave ones are L-, U- and T-shapes.  Obstacles
are placed by rejection so that they keep a small gap (``gap=0``: they may touch).
"""

from __future__ import annotations

import math
import random

from shapely.geometry import Polygon

from cablebot.core.environment import Environment, Obstacle


def _convex(rng: random.Random, cx: int, cy: int, r: int) -> list[tuple[int, int]]:
    k = rng.randint(3, 8)
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(k))
    pts = [(round(cx + r * math.cos(a)), round(cy + r * math.sin(a))) for a in angles]
    hull = Polygon(pts).convex_hull
    if hull.geom_type != "Polygon" or hull.area < 4:
        return [(cx - r, cy - r), (cx + r, cy - r), (cx + r, cy + r), (cx - r, cy + r)]
    return [(int(x), int(y)) for x, y in list(hull.exterior.coords)[:-1]]


def _concave(rng: random.Random, cx: int, cy: int, r: int) -> list[tuple[int, int]]:
    w, t = r, max(1, r // 2)
    x0, y0 = cx - w, cy - w
    kind = rng.choice(["L", "U", "T"])
    if kind == "L":
        pts = [(0, 0), (2 * w, 0), (2 * w, t), (t, t), (t, 2 * w), (0, 2 * w)]
    elif kind == "U":
        pts = [(0, 0), (2 * w, 0), (2 * w, 2 * w), (2 * w - t, 2 * w),
               (2 * w - t, t), (t, t), (t, 2 * w), (0, 2 * w)]
    else:
        pts = [(0, 2 * w - t), (0, 2 * w), (2 * w, 2 * w), (2 * w, 2 * w - t), (w + t // 2 + 1, 2 * w - t),
               (w + t // 2 + 1, 0), (w - t // 2 - 1, 0), (w - t // 2 - 1, 2 * w - t)]
    rot = rng.randint(0, 3)
    out = []
    for x, y in pts:
        for _ in range(rot):
            x, y = 2 * w - y, x
        out.append((x0 + x, y0 + y))
    return out


def _place(obstacles: list[Obstacle], placed: list[Polygon], poly: Polygon, pts: list[tuple[int, int]]) -> None:
    """Add ``poly`` as the next obstacle; its representative point's x is kept apart from the others'."""
    rep = poly.representative_point()
    rx, ry = rep.x, rep.y
    while any(abs(rx - o.rep[0]) < 1e-9 for o in obstacles):
        rx += 0.001
    placed.append(poly)
    obstacles.append(Obstacle.make(f"o{len(obstacles)}", pts, (rx, ry)))


def _clash(p: Polygon, q: Polygon, gap: float) -> bool:
    """Too close (``gap > 0``), or overlapping (``gap == 0``: touching is allowed)."""
    if gap > 0:
        return p.distance(q) < gap
    return p.overlaps(q) or p.within(q) or q.within(p)


def random_environment(
    n: int, seed: int, *, size: int | None = None, concave: float = 0.3, gap: float = 2.0,
    radius: tuple[int, int] = (4, 12),
) -> Environment:
    """``n`` disjoint obstacles in a square of side ``size`` (default grows with ``n``)."""
    rng = random.Random(seed)
    size = size or int(60 * math.sqrt(max(n, 1)) + 60)
    placed: list[Polygon] = []
    obstacles: list[Obstacle] = []
    tries = 0
    while len(obstacles) < n and tries < 200 * n:
        tries += 1
        r = rng.randint(*radius)
        cx, cy = rng.randint(r + 3, size - r - 3), rng.randint(r + 3, size - r - 3)
        pts = _concave(rng, cx, cy, r) if rng.random() < concave else _convex(rng, cx, cy, r)
        poly = Polygon(pts)
        if not poly.is_valid or poly.area <= 0:
            continue
        if any(_clash(poly, q, gap) for q in placed):
            continue
        _place(obstacles, placed, poly, pts)
    return Environment(float(size), float(size), tuple(obstacles))


# One square, four corner winches, straight cables: the small level the front-end tests share.
SQUARE = {
    "format": 1, "name": "one-square-test", "title": "One obstacle",
    "description": "Four corner winches and a square.",
    "bounds": [200, 200],
    "obstacles": [{"id": "a", "points": [[80, 80], [120, 80], [120, 120], [80, 120]], "rep": [100, 100]}],
    "anchors": [[0, 0], [200, 0], [200, 200], [0, 200]],
    "robot": [100, 40],
    "cables": [[[100, 40], [0, 0]], [[100, 40], [200, 0]], [[100, 40], [200, 200]], [[100, 40], [0, 200]]],
    "tasks": [[60, 40], [150, 40]],
    "limit": 1000,
}


def _snapped(rng: random.Random, pts: list[tuple[int, int]], placed: list[Polygon], size: int):
    """Translate ``pts`` so that it stands on a wall or meets a placed obstacle corner to corner."""
    xs, ys = [x for x, _ in pts], [y for _, y in pts]
    mode = rng.random()
    if mode < 0.35:
        wall = rng.randrange(4)
        dx = (-min(xs), 0, size - max(xs), 0)[wall]
        dy = (0, -min(ys), 0, size - max(ys))[wall]
    elif placed:
        other = rng.choice(placed)
        wx, wy = rng.choice(list(other.exterior.coords)[:-1])
        vx, vy = rng.choice(pts)
        dx, dy = int(wx - vx), int(wy - vy)
    else:
        return pts
    return [(x + dx, y + dy) for x, y in pts]


def touching_environment(n: int, seed: int, *, size: int = 100, concave: float = 0.3) -> Environment:
    """``n`` obstacles that stand on walls and touch each other (edges, parts of edges, corners).

    Obstacles are snapped to a wall or to a corner of an earlier one; overlaps are rejected, so
    every contact is a touch.  Contacts are solid (docs/design.md §3), so pockets may be sealed off.
    """
    rng = random.Random(seed)
    placed: list[Polygon] = []
    obstacles: list[Obstacle] = []
    tries = 0
    while len(obstacles) < n and tries < 300 * n:
        tries += 1
        r = rng.randint(4, 12)
        cx, cy = rng.randint(r + 3, size - r - 3), rng.randint(r + 3, size - r - 3)
        pts = _concave(rng, cx, cy, r) if rng.random() < concave else _convex(rng, cx, cy, r)
        pts = _snapped(rng, pts, placed, size)
        poly = Polygon(pts)
        if not poly.is_valid or poly.area <= 0:
            continue
        if not all(0 <= x <= size and 0 <= y <= size for x, y in pts):
            continue
        if any(poly.intersection(q).area > 0 for q in placed):
            continue
        _place(obstacles, placed, poly, pts)
    return Environment(float(size), float(size), tuple(obstacles))
