"""Occlusion horizons (the visibility build's pruning, §II-A): what they call blocked, shapely agrees."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core import visibility
from cablebot.core.environment import Environment
from cablebot.core.occlusion import beyond_horizon, convex_pieces, horizons
from cablebot.core.visibility import VisibilityGraph
from tests.scenes import random_environment, touching_environment
from tests.test_visibility import edges


def hidden_pairs(env: Environment, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every pair of points, and which of them a horizon at either end calls blocked."""
    h = horizons(pts, convex_pieces([o.polygon for o in env.obstacles]))
    i, j = np.triu_indices(len(pts), 1)
    return i, j, beyond_horizon(h, i, pts[i], pts[j]) | beyond_horizon(h, j, pts[j], pts[i])


def crosses_an_obstacle(env: Environment, P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Shapely: does the open segment meet an obstacle's interior?"""
    lines = shapely.linestrings(np.stack([P, Q], axis=1))
    return shapely.relate_pattern(lines, shapely.union_all([o.polygon for o in env.obstacles]), "T********")


def corners(env: Environment) -> np.ndarray:
    g = VisibilityGraph(env)
    return np.asarray(g.points[: g.n_corners], float)


@settings(deadline=None)
@given(st.integers(2, 24), st.integers(0, 10**6), st.floats(0, 1), st.booleans())
def test_every_pair_beyond_a_horizon_crosses_an_obstacle(n, seed, concave, touching):
    """Corner pairs (every one, not only bitangent ones) on random scenes, touching or apart."""
    env = random_environment(n, seed, size=40 + 12 * n, concave=concave, gap=0 if touching else 2)
    pts = corners(env)
    i, j, hidden = hidden_pairs(env, pts)
    assert crosses_an_obstacle(env, pts[i[hidden]], pts[j[hidden]]).all()


def test_horizons_hide_most_blocked_pairs_in_clutter_and_no_free_one():
    """200 obstacles, 4,000 sampled corner pairs: most blocked ones are found without the exact test."""
    env = random_environment(200, seed=5)
    pts = corners(env)
    i, j, hidden = hidden_pairs(env, pts)
    pick = np.random.default_rng(5).choice(len(i), 4000, replace=False)
    i, j, hidden = i[pick], j[pick], hidden[pick]
    blocked = crosses_an_obstacle(env, pts[i], pts[j])
    assert not (hidden & ~blocked).any()
    assert hidden.sum() > 0.8 * blocked.sum()


def test_among_touching_obstacles_and_free_points():
    """Pinches, shared edges, walls; free points (anchors, queries) as well as corners."""
    rng = np.random.default_rng(3)
    for seed in range(12):
        env = touching_environment(6, seed)
        free = [p for p in rng.uniform(0, env.width, (40, 2)).tolist() if env.why_not_free(tuple(p)) is None]
        pts = np.concatenate([corners(env), np.asarray(free, float).reshape(-1, 2)])
        i, j, hidden = hidden_pairs(env, pts)
        assert crosses_an_obstacle(env, pts[i[hidden]], pts[j[hidden]]).all(), seed


def test_convex_pieces_tile_each_obstacle():
    """Convex obstacles stay whole; concave ones become triangles that fill them exactly."""
    env = random_environment(30, seed=2, concave=1.0)
    for o in env.obstacles:
        pieces = [shapely.Polygon(p) for p in convex_pieces([o.polygon])]
        assert all(p.is_valid and abs(p.convex_hull.area - p.area) < 1e-9 for p in pieces)
        assert all(o.polygon.buffer(1e-9).contains(p) for p in pieces)
        assert abs(sum(p.area for p in pieces) - o.polygon.area) < 1e-9 * o.polygon.area
    assert len(convex_pieces([o.polygon for o in env.obstacles])) > len(env.obstacles)


@pytest.fixture
def horizons_always(monkeypatch):
    """The build uses horizons from 1,000 corners on; these tests want them at every size."""
    monkeypatch.setattr(visibility, "_HORIZONS", 0)


def test_pruned_build_equals_the_reference_in_clutter(horizons_always):
    """150 obstacles, where the horizons hide most candidates: the same edges, lengths and codes."""
    env = random_environment(150, seed=11)
    grid, ref = VisibilityGraph(env), VisibilityGraph(env, method="reference")
    assert edges(grid) == edges(ref)


@settings(deadline=None, max_examples=30)
@given(st.integers(2, 30), st.integers(0, 10**6), st.floats(0, 1), st.booleans())
def test_pruned_build_equals_the_reference_on_random_scenes(n, seed, concave, touching):
    env = random_environment(n, seed, size=40 + 12 * n, concave=concave, gap=0 if touching else 2)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(visibility, "_HORIZONS", 0)
        assert edges(VisibilityGraph(env)) == edges(VisibilityGraph(env, method="reference"))
