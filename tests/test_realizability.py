"""Which classes exist (§II-C, docs/design.md §3): the folded visibility graph against the search itself."""

from __future__ import annotations

import random

from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core.environment import Environment
from cablebot.core.errors import NoPathError
from cablebot.core.freegroup import Word
from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import builtin_levels, load_level
from cablebot.core.realizability import FoldedGraph
from cablebot.core.search import shortest_in_class
from cablebot.core.visibility import VisibilityGraph
from tests.scenes import random_environment, touching_environment


def free_points(env: Environment, k: int, seed: int) -> list[tuple[float, float]]:
    rng = random.Random(seed)
    out: list[tuple[float, float]] = []
    while len(out) < k:
        p = (rng.uniform(0, env.width), rng.uniform(0, env.height))
        if env.why_not_free(p) is None:
            out.append(p)
    return out


def random_word(env: Environment, rng: random.Random, most: int) -> Word:
    letters = [(o, rng.choice((1, -1))) for o in rng.choices(env.ids, k=rng.randint(0, most))]
    return Word(letters)


def has_path(g: VisibilityGraph, s: int, t: int, w: Word, states: int | None) -> bool:
    try:
        shortest_in_class(g, s, t, w, max_states=states)
    except NoPathError:  # SearchBudgetError is one
        return False
    return True


@settings(deadline=None, max_examples=30)
@given(st.integers(1, 12), st.integers(0, 10**6))
def test_among_disjoint_obstacles_every_word_is_a_class(n, seed):
    """The free group on the obstacles: the graph folds to one vertex with a loop per letter."""
    env = random_environment(n, seed, size=40 + 12 * n)
    g = VisibilityGraph(env, free_points(env, 2, seed))
    folded = FoldedGraph(g)
    rng = random.Random(seed)
    assert all(folded.realizable(g.n_corners, g.n_corners + 1, random_word(env, rng, 6)) for _ in range(20))


@settings(deadline=None, max_examples=15)
@given(st.integers(2, 6), st.integers(0, 10**6))
def test_touching_solids_the_search_finds_a_path_exactly_for_the_folded_classes(n, seed):
    """Obstacles standing on walls and touching each other: for random short words the search
    finds a path when the fold says the class exists, and gives up when it says it does not."""
    env = touching_environment(n, seed)
    g = VisibilityGraph(env, free_points(env, 2, seed))
    folded = FoldedGraph(g)
    rng = random.Random(seed)
    for _ in range(6):
        w = random_word(env, rng, 3)
        exists = folded.realizable(g.n_corners, g.n_corners + 1, w)
        assert has_path(g, g.n_corners, g.n_corners + 1, w, None if exists else 5_000) == exists, w


def test_a_square_on_the_floor_leaves_one_class_under_it_none():
    """Winches in the floor's corners: the cable goes over the square (a^-1), never under it,
    and cannot wind round it (it stands on the wall, so there is no loop)."""
    from cablebot.core.environment import Obstacle

    env = Environment(100, 100, (Obstacle.make("a", [(40, 0), (60, 0), (60, 20), (40, 20)], (50, 10)),))
    g = VisibilityGraph(env, [(0, 0), (100, 0)])
    folded = FoldedGraph(g)
    s, t = g.n_corners, g.n_corners + 1
    assert [folded.realizable(s, t, w) for w in ("(empty)", "a^-1", "a", "a^-1 a^-1")] == [False, True, False, False]


def test_every_cable_of_every_built_in_level_is_a_class():
    levels = [lv for lv in map(load_level, builtin_levels()) if lv.cables]
    assert len(levels) >= 5
    for level in levels:
        name = level.name
        env = level.environment
        g = VisibilityGraph(env, level.anchors)
        with g.temporary_points([level.robot]) as (r,):
            folded = FoldedGraph(g)
            assert level.cables and all(folded.realizable(r, g.n_corners + k, homotopy_word(c, env))
                                        for k, c in enumerate(level.cables)), name
