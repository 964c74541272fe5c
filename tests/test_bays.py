"""Simple workspaces of a corner rig as convex bays (core/bays.py) against the full enumeration:
the theorem of its docstring says the branch and bound lists exactly the workspaces whose loop is
simple; shapely (LinearRing.is_simple) tells which of the full list those are."""

from __future__ import annotations

import itertools

import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cablebot.core import Environment, Obstacle, bay_sides, corner_rig, simple_workspaces
from cablebot.core.best import SearchBudget, best_workspaces_in, stream_best
from cablebot.core.enumeration import enumerate_workspaces
from cablebot.core.freegroup import Word, reduce_codes
from cablebot.core.homotopy import polyline_codes
from cablebot.core.workspace import covering
from tests.scenes import random_environment


@st.composite
def corner_scenes(draw: st.DrawFn) -> tuple[Environment, list[tuple[float, float]], float]:
    n = draw(st.integers(0, 7))
    env = random_environment(n, draw(st.integers(0, 10_000)), size=draw(st.sampled_from([100, 140, 180])))
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    turn = draw(st.integers(0, 3))
    anchors = anchors[turn:] + anchors[:turn]
    if draw(st.booleans()):
        anchors.reverse()
    return env, anchors, 4 * s * draw(st.floats(1.0, 1.4))


def _simple(workspaces: list) -> list:
    return [w for w in workspaces if shapely.LinearRing(w.ring).is_simple]


def _key(area: float, length: float) -> tuple[float, float]:
    return (-round(area, 6), round(length, 6))


@given(corner_scenes())
@settings(max_examples=25, deadline=None)
def test_the_bays_are_exactly_the_simple_workspaces_of_the_full_list(scene: tuple) -> None:
    env, anchors, limit = scene
    assume(corner_rig(env, anchors))
    full = enumerate_workspaces(env, anchors, limit)
    assert full.complete
    want = sorted(_key(w.area, w.length) for w in _simple(full.workspaces))
    got = [_key(b.area, b.length) for b in simple_workspaces(env, anchors, limit + 1e-9, 100_000)]
    assert got == sorted(got)  # best first
    assert sorted(got) == want


@pytest.mark.parametrize(("n", "seed"), [(2, 22), (6, 3), (10, 0)])
def test_the_bays_are_the_simple_workspaces_on_fixed_scenes(n: int, seed: int) -> None:
    """Fixed scenes at a generous L = 1.5 P; in the first, two hulls overlap without either
    cutting into the other's obstacle, so only the overlap test rules that share out."""
    env = random_environment(n, seed)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    full = enumerate_workspaces(env, anchors, 6 * s)
    assert full.complete and corner_rig(env, anchors)
    want = sorted(_key(w.area, w.length) for w in _simple(full.workspaces))
    assert [_key(b.area, b.length) for b in simple_workspaces(env, anchors, 6 * s + 1e-9, 100_000)] == want


@given(corner_scenes())
@settings(max_examples=15, deadline=None)
def test_the_bays_sides_have_the_words_of_the_full_lists_workspace(scene: tuple) -> None:
    """Each side round a hull is the taut path the class search finds: the same words, length, area."""
    env, anchors, limit = scene
    assume(corner_rig(env, anchors))
    listed = _simple(enumerate_workspaces(env, anchors, limit).workspaces)
    full = {(tuple(str(x) for x in w.words), *_key(w.area, w.length)) for w in listed}
    for b in itertools.islice(simple_workspaces(env, anchors, limit + 1e-9, 100_000), 20):
        words = tuple(str(Word.from_codes(reduce_codes(polyline_codes(side, env.reps)), env.ids))
                      for side in bay_sides(env, anchors, b))
        assert (words, *_key(b.area, b.length)) in full


@given(corner_scenes(), st.lists(st.tuples(st.floats(0.05, 0.95), st.floats(0.05, 0.95)), min_size=1, max_size=3))
@settings(max_examples=15, deadline=None)
def test_the_bays_holding_the_tasks_are_the_simple_covering_workspaces(scene: tuple, fractions: list) -> None:
    env, anchors, limit = scene
    assume(corner_rig(env, anchors))
    tasks = [(round(fx * env.width) + 0.5, round(fy * env.height) + 0.5) for fx, fy in fractions]
    tasks = [t for t in tasks if env.contains_free(t)] or [(0.5, 0.5)]
    listed = covering(enumerate_workspaces(env, anchors, limit).workspaces, tasks)
    want = sorted(_key(w.area, w.length) for w in _simple(listed))
    got = [_key(b.area, b.length) for b in simple_workspaces(env, anchors, limit + 1e-9, 100_000, tasks=tasks)]
    assert sorted(got) == want


def test_corner_rig_only_with_the_four_corners_and_obstacles_strictly_inside_apart() -> None:
    sq = Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100))
    env = Environment(200, 200, (sq,))
    corners = [(0, 0), (0, 200), (200, 200), (200, 0)]
    assert corner_rig(env, corners) and corner_rig(env, corners[::-1]) and corner_rig(env, corners[1:] + corners[:1])
    assert not corner_rig(env, [corners[0], corners[2], corners[1], corners[3]])  # not in order round the room
    assert not corner_rig(env, [(0, 0), (0, 200), (200, 200), (150, 0)])
    assert not corner_rig(env, corners[:3])
    wall = Obstacle.make("w", [(0, 10), (10, 10), (10, 20), (0, 20)], (5, 15))
    touching = Obstacle.make("t", [(120, 100), (140, 100), (140, 110), (120, 110)], (130, 105))
    for bad in (Environment(200, 200, (sq, wall)), Environment(200, 200, (sq, touching))):
        assert not corner_rig(bad, corners)
        with pytest.raises(ValueError, match="corners"):
            next(simple_workspaces(bad, corners, 1000))


def test_the_branch_and_bound_stops_when_its_tick_raises() -> None:
    env = random_environment(20, 0)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    calls = []

    def tick() -> None:
        calls.append(1)
        if len(calls) > 5:
            raise TimeoutError("budget")

    with pytest.raises(TimeoutError):
        list(simple_workspaces(env, anchors, 6 * s, 100_000, tick=tick))
    assert len(calls) == 6


def test_a_cluttered_corner_rig_has_its_best_simple_workspace_before_any_class_is_found() -> None:
    """20 obstacles at 1.5 perimeters: the first report already holds the best simple workspace
    (the proven best of this scene, 47,924: the full search takes minutes), found by the bays
    before any pair's class search ran; the run is not called complete for it."""
    env = random_environment(20, 0)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    first = next(r for r in stream_best(env, anchors, 6 * s, 1, interval=0.0) if r.best)
    assert first.best[0].value == 47924.0 and first.classes == (0, 0, 0, 0) and not first.complete
    run = best_workspaces_in(env, anchors, 6 * s, 1, budget=SearchBudget(seconds=3.0))
    assert not run.complete and run.best[0].value == 47924.0 and run.gap > 0
