"""The best-first workspace search (issue 24) against the full enumeration, its bounds, its budgets."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core import best_workspaces
from cablebot.core.best import SearchBudget, best_workspaces_in, resident_megabytes, stream_best
from cablebot.core.bounds import ClassFilter, dido, exclusion_length, free_area, side_caps
from cablebot.core.enumeration import enumerate_workspaces
from cablebot.core.environment import Environment
from cablebot.core.level import load_level
from cablebot.core.reconfigure import expectations
from cablebot.core.untangled import remaining_lengths, shortest_length
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import covering
from tests.scenes import random_environment


def _on_walls(env: Environment, ts: list[float]) -> list[tuple[float, float]]:
    """Anchors at fractions ``ts`` of the way round the room's boundary (counter-clockwise)."""
    w, h = env.width, env.height
    out = []
    for t in sorted(set(ts)):
        d = t * 2 * (w + h)
        if d < w:
            p = (d, 0.0)
        elif d < w + h:
            p = (w, d - w)
        elif d < 2 * w + h:
            p = (w - (d - w - h), h)
        else:
            p = (0.0, h - (d - 2 * w - h))
        out.append((float(round(p[0])), float(round(p[1]))))
    return list(dict.fromkeys(out))


@st.composite
def scenes(draw: st.DrawFn) -> tuple[Environment, list[tuple[float, float]], float]:
    """Random scenes of tests/scenes.py: corner winches (either way round) or 3-5 winches on the walls."""
    n = draw(st.integers(1, 7))
    env = random_environment(n, draw(st.integers(0, 10_000)), size=draw(st.sampled_from([100, 140, 180])))
    s = env.width
    if draw(st.booleans()):
        anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
        if draw(st.booleans()):
            anchors.reverse()
    else:
        anchors = _on_walls(env, draw(st.lists(st.floats(0.0, 0.999), min_size=3, max_size=5)))
        if len(anchors) < 3:
            anchors = [(0.0, 0.0), (s, 0.0), (s / 2, s)]
    return env, anchors, 4 * s * draw(st.floats(1.0, 1.3))


def _key(rs: list) -> list:
    return [(b.words, round(b.area, 6), round(b.length, 6)) for b in rs]


def _full(env: Environment, anchors: list, limit: float) -> list:
    run = enumerate_workspaces(env, anchors, limit)
    assert run.complete
    return run.workspaces


# ------------------------------------------------------------------ equal to the full list's head
@given(scenes(), st.sampled_from([1, 3, 10]))
@settings(max_examples=20, deadline=None)
def test_best_k_is_the_head_of_the_full_list(scene: tuple, k: int) -> None:
    env, anchors, limit = scene
    full = _full(env, anchors, limit)
    run = best_workspaces_in(env, anchors, limit, k)
    assert run.complete and run.gap == 0.0
    assert _key([r.boundary for r in run.best]) == _key(full[:k])
    assert all(r.value == r.boundary.area for r in run.best)


@given(scenes(), st.lists(st.tuples(st.floats(0.05, 0.95), st.floats(0.05, 0.95)), min_size=1, max_size=3),
       st.sampled_from([1, 4]))
@settings(max_examples=15, deadline=None)
def test_best_covering_the_tasks_is_the_head_of_the_covering_list(scene: tuple, fractions: list, k: int) -> None:
    env, anchors, limit = scene
    tasks = [(round(fx * env.width) + 0.5, round(fy * env.height) + 0.5) for fx, fy in fractions]
    tasks = [t for t in tasks if env.contains_free(t)] or [(0.5, 0.5)]
    want = covering(_full(env, anchors, limit), tasks)[:k]
    run = best_workspaces_in(env, anchors, limit, k, objective="cover-tasks", tasks=tasks)
    assert run.complete and _key([r.boundary for r in run.best]) == _key(want)


@pytest.mark.parametrize(("n", "slack"), [(5, 1.25), (5, 1.5), (10, 1.1), (10, 1.25)])
def test_best_on_the_growth_grid_equals_the_full_list(n: int, slack: float) -> None:
    """The cells of RESULTS.md's growth grid where the full list finishes in a second (10 at 1.5P: fuzz)."""
    for seed in (0, 1, 2):
        env = random_environment(n, seed)
        s = env.width
        anchors, limit = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)], slack * 4 * s
        full = _full(env, anchors, limit)
        for k in (1, 10):
            run = best_workspaces_in(env, anchors, limit, k)
            assert run.complete and _key([r.boundary for r in run.best]) == _key(full[:k])


@pytest.mark.fuzz
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_best_at_10_obstacles_and_1_5_perimeters_equals_the_full_list(seed: int) -> None:
    env = random_environment(10, seed)
    s = env.width
    anchors, limit = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)], 1.5 * 4 * s
    full = _full(env, anchors, limit)
    for k in (1, 10):
        run = best_workspaces_in(env, anchors, limit, k)
        assert run.complete and _key([r.boundary for r in run.best]) == _key(full[:k])


def test_best_expected_area_equals_ranking_every_workspace() -> None:
    level = load_level("paper-fig10")
    full = _full(level.environment, list(level.anchors), 1100)
    ranked = expectations(level.environment, level.anchors, full, level.scenarios, cables=False)
    run = best_workspaces(level, 3, objective="expected-area", limit=1100)
    assert run.complete
    assert [(r.boundary.words, round(r.value, 6)) for r in run.best] == \
        [(e.current.words, round(e.expected_area, 6)) for e in ranked[:3]]


def test_two_winches_enclose_nothing_and_the_first_is_proven_at_once() -> None:
    """Two anchors: the sides are classes w and w^-1, one taut path both ways, so area 0."""
    env = random_environment(6, 3)
    anchors = [(0.0, 0.0), (env.width, env.height)]
    run = best_workspaces_in(env, anchors, 3 * env.width, 1)
    assert run.complete and run.best and run.best[0].value == 0.0
    full = _full(env, anchors, 3 * env.width)
    assert all(b.area == 0.0 for b in full) and _key([run.best[0].boundary]) == _key(full[:1])


# ------------------------------------------------------------------ the bounds are bounds
@given(scenes())
@settings(max_examples=20, deadline=None)
def test_bounds_hold_for_every_valid_workspace(scene: tuple) -> None:
    env, anchors, limit = scene
    full = _full(env, anchors, limit)
    g = VisibilityGraph(env, anchors)
    n = len(anchors)
    ids = [g.find(a) for a in anchors]
    firsts = [shortest_length(g, ids[i], remaining_lengths(g, ids[(i + 1) % n])) for i in range(n)]  # type: ignore[arg-type]
    floor, caps = exclusion_length(env, anchors, firsts), side_caps(env, anchors, firsts, limit)
    keep = ClassFilter(env, anchors, firsts, limit)
    for b in full:
        assert b.length >= floor - 1e-6
        assert b.area <= free_area(env) + 1e-6
        for i, p in enumerate(b.paths):
            assert p.length <= caps[i] + 1e-6
            assert keep.keeps(i, [p.length], [p.word.codes(env.index)])[0]


@given(scenes(), st.sampled_from([1, 3]))
@settings(max_examples=15, deadline=None)
def test_every_reported_bound_holds_for_the_best_of_the_full_list(scene: tuple, k: int) -> None:
    """The bound of every report, the first ones included (classes not yet found, the Dido and
    exclusion terms taken over the classes the filter keeps), is at least the true best's area
    by brute force (the full list), and the k-th best so far never exceeds the true k-th."""
    env, anchors, limit = scene
    full = _full(env, anchors, limit)
    for r in stream_best(env, anchors, limit, k, interval=0.0):
        if full:
            assert r.bound >= full[0].area - 1e-6 * max(1.0, full[0].area)
        for got, want in zip(r.best, full, strict=False):
            assert got.value <= want.area + 1e-6 * max(1.0, want.area)


def test_dido_is_the_circular_segment() -> None:
    assert dido(10.0, 10.0) == 0.0 and dido(5.0, 10.0) == 0.0
    assert math.isclose(dido(math.pi * 5, 10.0), math.pi * 25 / 2, rel_tol=1e-9)  # the half disc
    # a quarter circle of radius r over its chord r*sqrt(2): the disc's quarter less the triangle
    r = 7.0
    assert math.isclose(dido(math.pi * r / 2, r * math.sqrt(2)), math.pi * r * r / 4 - r * r / 2, rel_tol=1e-9)
    values = [dido(x, 10.0) for x in (10.5, 12, 15, 20, 40)]
    # growing with the length, and within the isoperimetric bound of the side closed by its chord
    assert values == sorted(values) and values[-1] <= (40.0 + 10.0) ** 2 / (4 * math.pi)


# ------------------------------------------------------------------ anytime, budgets
def test_a_tiny_memory_budget_stops_cleanly_with_what_was_found() -> None:
    env = random_environment(10, 0)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    run = best_workspaces_in(env, anchors, 6 * s, 1, budget=SearchBudget(megabytes=1.0))
    assert not run.complete and run.report.stopped == "the memory budget"
    assert run.report.bound >= 31326.0  # the best (test_best_at_10_obstacles...): the stop's quick bound holds
    assert run.gap > 0 and "stopped at the memory budget" in str(run.report) and "not complete" in str(run.report)
    assert 0 < resident_megabytes() < 10_000


def test_the_stream_reports_the_best_so_far_and_ends_once() -> None:
    env = random_environment(8, 1)
    s = env.width
    anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
    reports = list(stream_best(env, anchors, 5.5 * s, 3, interval=0.0))
    assert reports[-1].complete and sum(r.complete for r in reports) == 1
    bounds = [r.bound for r in reports]
    assert all(b >= reports[-1].best[-1].value - 1e-9 for b in bounds)
    announced = [x for r in reports for x in r.new]
    assert all(any(x is y for y in announced) for x in reports[-1].best)  # each was streamed when found


def test_cli_best_json_stream_and_budgets(capsys: pytest.CaptureFixture[str]) -> None:
    from cablebot.sandbox.cli import main

    assert main(["workspaces", "paper-fig7", "--best", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["complete"] is True and doc["gap"] == 0.0
    assert [w["area"] for w in doc["workspaces"]] == [22662.5, 22587.5]
    assert main(["workspaces", "paper-fig7", "--best", "1", "--memory", "1", "--json"]) == 0
    out = capsys.readouterr()
    doc = json.loads(out.out)
    assert doc["complete"] is False and doc["stopped"] == "the memory budget"
    assert "stopped at the memory budget" in out.err and "--budget / --memory to change" in out.err
    assert main(["workspaces", "paper-fig7", "--best", "2", "--stream", "--budget", "0", "--memory", "0"]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [x["rank"] for x in lines[:-1]] and lines[-1]["complete"] is True
    assert main(["workspaces", "paper-fig15", "--best", "1", "--cover-tasks", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["workspaces"][0]["area"] == 18512.5
    assert main(["expect", "paper-fig10", "--limit", "1100", "--best", "1", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["complete"] is True and doc["boundaries"][0]["expected_area"] == 23408.75


def test_budget_zero_means_no_limit() -> None:
    import argparse

    from cablebot.sandbox.commands._budget import DEFAULT_MEMORY_MB, DEFAULT_SECONDS, add_budget_args, search_budget

    p = argparse.ArgumentParser()
    add_budget_args(p, best=True)
    assert search_budget(p.parse_args([])) == SearchBudget(DEFAULT_SECONDS, DEFAULT_MEMORY_MB)
    assert search_budget(p.parse_args(["--budget", "0", "--memory", "0"])) is None
    assert search_budget(p.parse_args(["--budget", "0"])) == SearchBudget(None, DEFAULT_MEMORY_MB)


def test_the_front_ends_status_says_best_so_far_and_the_gap() -> None:
    from cablebot.sandbox.model.recompute import best_so_far

    assert best_so_far(6664.5, 8000.0) == "best so far 6664, within 17 % of the bound 8000"
    assert best_so_far(0.0, 0.0) == "best so far 0, within 0 % of the bound 0"
