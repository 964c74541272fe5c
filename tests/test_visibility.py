"""The visibility-graph build (§II-A): the edge-grid walk against the original build and shapely."""

from __future__ import annotations

import itertools
import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.visibility import VisibilityGraph
from tests.oracles import segment_free
from tests.scenes import random_environment


def edges(g: VisibilityGraph) -> list[tuple[int, int, float, tuple[int, ...]]]:
    return sorted((u, w, ln, c) for u, adj in enumerate(g.adjacency) for w, ln, c in adj)


@settings(deadline=None)
@given(st.integers(1, 40), st.integers(0, 10**6), st.floats(0, 1), st.booleans(), st.integers(0, 6))
def test_grid_build_equals_the_reference(n, seed, concave, touching, extra):
    """Same edges, lengths and codes as the original all-pairs build, with anchors and query points."""
    env = random_environment(n, seed, size=40 + 12 * n, concave=concave, gap=0 if touching else 2)
    rng = random.Random(seed)
    pts = [(0.0, 0.0), (env.width, 0.0), (env.width, env.height)]
    while len(pts) < 3 + extra:
        p = (float(rng.randint(0, int(env.width))), float(rng.randint(0, int(env.height))))
        if env.why_not_free(p) is None:
            pts.append(p)
    grid = VisibilityGraph(env, pts[:3])
    ref = VisibilityGraph(env, pts[:3], method="reference")
    for p in pts[3:]:
        grid.add_point(p)
        ref.add_point(p)
    assert grid.points == ref.points
    assert edges(grid) == edges(ref)


def test_grid_visible_equals_the_reference_on_collinear_corners():
    """Grid coordinates put many corners on one line: the degenerate contacts of the exact test."""
    env = Environment(60, 60, tuple(
        Obstacle.make(f"o{k}", [(x, y), (x + 4, y), (x + 4, y + 4), (x, y + 4)], (x + 2, y + 2))
        for k, (x, y) in enumerate(itertools.product((8, 20, 32, 44), (8, 20, 32, 44)))
    ))
    grid, ref = VisibilityGraph(env), VisibilityGraph(env, method="reference")
    assert edges(grid) == edges(ref)
    pts = [(float(x), float(y)) for x in range(0, 61, 4) for y in range(0, 61, 4) if env.why_not_free((x, y)) is None]
    rng = random.Random(3)
    for a, b in (rng.sample(pts, 2) for _ in range(400)):
        assert grid.visible(a, b) == ref.visible(a, b) == segment_free(env, a, b), (a, b)


def test_unknown_method_is_named():
    with pytest.raises(ValueError, match="unknown visibility method 'fast'"):
        VisibilityGraph(Environment(10, 10), method="fast")


def test_build_at_scale_against_shapely():
    """300 obstacles (1,600 corners): sampled edges are free, sampled bitangent non-edges blocked (shapely)."""
    env = random_environment(300, seed=300)
    g = VisibilityGraph(env)
    rng = random.Random(300)
    pairs = [(u, w) for u, adj in enumerate(g.adjacency) for w, _, _ in adj if u < w]
    assert len(pairs) > 30_000
    for u, w in rng.sample(pairs, 300):
        assert segment_free(env, g.points[u], g.points[w]), (u, w)
    linked = set(pairs)
    pts = np.asarray(g.points)
    tried = 0
    while tried < 300:
        u, w = sorted(rng.sample(range(g.n_corners), 2))
        d = pts[w] - pts[u]
        if (u, w) in linked or not (g._tangent(np.array([u]), d[None]) & g._tangent(np.array([w]), -d[None]))[0]:
            continue
        tried += 1
        assert not segment_free(env, g.points[u], g.points[w]), (u, w)


@pytest.mark.parametrize(("seed", "n"), [(7, 7), (14, 5), *((s, 2 + s % 6) for s in range(20, 32))])
def test_grid_equals_the_reference_among_touching_obstacles(seed, n):
    """Pinches (solids meeting at a point): same edges, and the same answer on lines through them.

    (7, 7) and (14, 5) put a pinch near a cell border, where a cell lists only some of its visits.
    """
    from tests.test_contacts import touching_environment

    env = touching_environment(n, seed)
    grid, ref = VisibilityGraph(env), VisibilityGraph(env, method="reference")
    assert edges(grid) == edges(ref)
    pts = [(x + dx, y + dy) for x, y in sorted(env.pinches)
           for dx, dy in ((3, 3), (-3, -3), (3, -3), (-3, 3), (4, 0), (-4, 0), (0, 4), (0, -4), (2, -6), (-2, 6))]
    pts = [p for p in pts if env.why_not_free(p) is None]
    for a, b in itertools.combinations(pts, 2):
        assert grid.visible(a, b) == ref.visible(a, b), (a, b)
