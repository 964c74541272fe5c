"""Simple workspaces of a corner rig as convex bays (core/bays.py) against the full enumeration:
the theorem of its docstring says the branch and bound lists exactly the workspaces whose loop is
simple; shapely (LinearRing.is_simple) tells which of the full list those are."""

from __future__ import annotations

import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cablebot.core import Environment, Obstacle, VisibilityGraph, corner_rig, simple_boundaries, simple_workspaces
from cablebot.core.best import SearchBudget, best_workspaces_in, stream_best
from cablebot.core.enumeration import enumerate_workspaces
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


def _check(env: Environment, anchors: list, limit: float, tasks: list | None = None) -> list:
    """The bays against the full list: every workspace they give is one of the full list (its words,
    area and length), best first and each once; every *simple* one of the full list is among them
    (the theorem). A loop that only grazes itself (an obstacle's vertex exactly on another side's
    hull edge, so shapely calls it not simple) may be among them too: its bays are convex as well."""
    full = enumerate_workspaces(env, anchors, limit)
    assert full.complete
    listed = covering(full.workspaces, tasks) if tasks else full.workspaces
    every = {(tuple(str(x) for x in w.words), *_key(w.area, w.length)) for w in listed}
    simple = {(tuple(str(x) for x in w.words), *_key(w.area, w.length)) for w in _simple(listed)}
    g = VisibilityGraph(env, anchors)
    got = [(tuple(str(x) for x in b.words), *_key(b.area, b.length))
           for b in simple_boundaries(g, anchors, limit, 100_000, tasks=tasks or ())]
    assert [k[1:] for k in got] == sorted(k[1:] for k in got)  # best first
    assert len(set(got)) == len(got) and set(got) <= every and simple <= set(got)
    return got


@given(corner_scenes())
@settings(max_examples=25, deadline=None)
def test_the_bays_give_every_simple_workspace_of_the_full_list_and_only_workspaces_of_it(scene: tuple) -> None:
    env, anchors, limit = scene
    assume(corner_rig(env, anchors))
    _check(env, anchors, limit)


def test_a_loop_that_grazes_itself_is_a_workspace_of_the_full_list_too() -> None:
    """Found by hypothesis: the top side's hull edge (60, 120)-(140, 140) passes exactly through
    o3's vertex (120, 135), where the right side turns: the loop touches itself there."""
    obstacles = (Obstacle.make("o0", [(113, 70), (107, 75), (107, 69)], (108.5, 72.5)),
                 Obstacle.make("o1", [(47, 87), (42, 88), (36, 82), (39, 74)], (39.48, 78.0)),
                 Obstacle.make("o2", [(60, 120), (63, 127), (59, 128), (56, 123), (59, 120)], (59.67, 125.0)),
                 Obstacle.make("o3", [(123, 134), (121, 135), (120, 135), (115, 123), (121, 121)], (119.72, 128.5)))
    env = Environment(140, 140, obstacles)
    got = _check(env, [(0.0, 0.0), (0.0, 140.0), (140.0, 140.0), (140.0, 0.0)], 700.0)
    assert (("o1", "o1^-1 o0^-1 o3^-1", "o3 o0", "(empty)"), -11851.5, 620.244319) in got


@pytest.mark.parametrize(("n", "seed"), [(2, 22), (6, 3), (10, 0)])
def test_the_bays_on_fixed_scenes(n: int, seed: int) -> None:
    """Fixed scenes at a generous L = 1.5 P; in the first, two hulls overlap without either
    cutting into the other's obstacle, so only the overlap test rules that share out."""
    env = random_environment(n, seed)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    assert corner_rig(env, anchors)
    got = _check(env, anchors, 6 * s)
    assert [_key(b.area, b.length) for b in simple_workspaces(env, anchors, 6 * s + 1e-9, 100_000)] == \
        [k[1:] for k in got]


@given(corner_scenes(), st.lists(st.tuples(st.floats(0.05, 0.95), st.floats(0.05, 0.95)), min_size=1, max_size=3))
@settings(max_examples=15, deadline=None)
def test_the_bays_holding_the_tasks_are_covering_workspaces_of_the_full_list(scene: tuple, fractions: list) -> None:
    env, anchors, limit = scene
    assume(corner_rig(env, anchors))
    tasks = [(round(fx * env.width) + 0.5, round(fy * env.height) + 0.5) for fx, fy in fractions]
    _check(env, anchors, limit, [t for t in tasks if env.contains_free(t)] or [(0.5, 0.5)])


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
    # what it found, said: the best among the loops that do not touch themselves is proven
    assert run.report.convex == 47924.0 and "(convex bays) is 47924.0, proven" in str(run.report)
    off = [(0.0, 0.0), (0.0, s), (s, s), (s / 2, 0.0)]  # not at the corners: the bays say nothing
    assert best_workspaces_in(env, off, 6 * s, 1, budget=SearchBudget(seconds=1.0)).report.convex is None


def test_the_command_says_the_best_with_convex_bays_when_a_budget_stops_it(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from cablebot.core import load_level
    from cablebot.sandbox.cli import main

    level = load_level("cluttered-20")
    g = VisibilityGraph(level.environment, level.anchors)
    want = next(simple_boundaries(g, level.anchors, 1300.0)).area
    assert main(["workspaces", "cluttered-20", "--best", "1", "--limit", "1300", "--budget", "2", "--json"]) == 0
    out = capsys.readouterr()
    doc = json.loads(out.out)
    assert doc["complete"] is False and doc["convex_best"] == want and doc["incumbent"] >= want
    assert f"convex bays: {want:.6g}, proven" in out.err
