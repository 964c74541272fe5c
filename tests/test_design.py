"""The design search (core/design.py): where the winches go, checked against analytic answers,
brute force over the grid, shapely, and the hull bound (a workspace lies in its anchors' hull)."""

from __future__ import annotations

import itertools
import json
import math
from concurrent.futures import ThreadPoolExecutor

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Point, Polygon

from cablebot.core.design import (
    DesignError,
    DesignProblem,
    Evaluation,
    evaluate,
    evaluate_all,
    is_clockwise,
    wall_parameter,
    wall_point,
    winch_positions,
)
from cablebot.core.design_search import design_search
from cablebot.core.environment import Environment, Obstacle
from cablebot.core.level import load_level
from cablebot.core.reconfigure import best_expectation, max_cable_lengths
from cablebot.core.workspace import valid_boundaries
from tests.scenes import random_environment

SQUARE = Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100))


def _analytic_three_winches(grid: list[float]) -> set[frozenset[tuple[float, float]]]:
    """The 20000 designs of level three-winches, from its description's argument (not the code):
    the bottom wall plus a top apex at x <= 800/7, or the left wall plus a right apex at y <= 800/7."""
    bottom = {frozenset({(0.0, 0.0), (200.0, 0.0), (x, 200.0)}) for x in grid if x <= 800 / 7}
    left = {frozenset({(0.0, 0.0), (0.0, 200.0), (200.0, y)}) for y in grid if y <= 800 / 7}
    return bottom | left


def test_three_winches_best_designs_are_the_analytic_ties() -> None:
    level = load_level("three-winches")
    result = design_search(DesignProblem.from_level(level), step=50, coarse=50, top=10)
    assert len(result.landscape) == math.comb(16, 3)  # the whole grid: 16 wall points, 3 winches
    best = {frozenset(e.anchors) for e in result.landscape if e.value == 20000}
    assert best == _analytic_three_winches([0, 50, 100, 150, 200])
    expect = level.expect["design"]  # the level's own record of the answer
    assert len(best) == expect["ties_at_step_50"] == 5 and expect["best"] == 20000
    assert max(e.value for e in result.landscape if frozenset(e.anchors) not in best) < 20000
    obstacle = level.environment.obstacles[0].polygon
    for e in result.best[:5]:
        assert e.boundary is not None and e.value == 20000
        assert math.isclose(Polygon(e.anchors).area, 20000) and e.boundary.polygon.area == pytest.approx(20000)
        assert e.boundary.polygon.intersection(obstacle).area == 0
        assert is_clockwise(e.anchors, 200, 200)


def test_three_winches_coarse_to_fine_reaches_an_analytic_optimum() -> None:
    level = load_level("three-winches")
    result = design_search(DesignProblem.from_level(level), step=25, top=3)
    assert result.complete and len(result.stages) >= 2 and result.stages[1].startswith("refine")
    assert len(result.landscape) < math.comb(32, 3)  # far fewer than the fine grid's placements
    assert result.best[0].value == 20000
    grid = [25.0 * k for k in range(9)]
    assert {frozenset(e.anchors) for e in result.best} <= _analytic_three_winches(grid)


def test_the_level_starts_from_a_worse_design() -> None:
    level = load_level("three-winches")
    start = valid_boundaries(level.environment, level.anchors, level.limit)[0].area
    assert start == 15000 < 20000


def test_fixed_anchors_stay_in_every_design_and_refinement_beats_the_grid() -> None:
    env = Environment(200, 200, (SQUARE,))
    fixed = ((0.0, 0.0), (0.0, 200.0), (200.0, 200.0))
    problem = DesignProblem(env, 4, 1000.0, fixed=fixed, walls=("bottom", "right"))
    result = design_search(problem, step=10, coarse=40, top=2)
    for e in result.landscape:
        assert set(fixed) <= set(e.anchors) and len(e.anchors) == 4
        x, y = e.anchors[3]
        assert y == 0 or x == 200  # the free winch stays on the walls asked for
    brute = max(evaluate(problem, [t]).value or 0 for t in problem.positions(10))
    assert result.best[0].value == brute == 25600  # the fourth corner, one side wrapping the square
    assert result.best[0].anchors == ((0, 0), (0, 200), (200, 200), (200, 0))


def _check_bounds(env: Environment, e: Evaluation, limit: float) -> None:
    """Shapely oracles: a workspace avoids the obstacles, so its area is at most the free area; a
    winch triangle clear of every obstacle is itself a valid workspace, so the best is no smaller."""
    assert e.value is not None
    free = env.width * env.height - env.solid.area
    assert e.value <= free + 1e-6
    tri = Polygon(e.anchors)
    if tri.area > 0 and tri.intersection(env.solid).area == 0 and tri.length <= limit:
        assert e.value >= tri.area - 1e-6
    if e.boundary is not None:
        assert e.boundary.polygon.intersection(env.solid).area < 1e-6
        assert e.boundary.polygon.area == pytest.approx(e.value)


def test_values_are_bounded_by_shapely_oracles() -> None:
    env = Environment(200, 200, (SQUARE, Obstacle.make("b", [(20, 150), (50, 150), (35, 175)], (35, 160))))
    result = design_search(DesignProblem(env, 3, 900.0), step=50, coarse=100, top=3)
    for e in result.landscape:
        _check_bounds(env, e, 900.0)


@settings(max_examples=max(4, settings.default.max_examples // 15))  # two sweeps an example
@given(st.integers(0, 10_000))
def test_random_rooms_search_never_loses_to_the_grid(seed: int) -> None:
    env = random_environment(2, seed, size=120)
    problem = DesignProblem(env, 3, 700.0)
    grid = design_search(problem, step=60, coarse=60, top=1)
    refined = design_search(problem, step=30, coarse=60, top=1)
    assert (refined.best[0].value or 0) >= (grid.best[0].value or 0)
    for e in refined.landscape:
        if e.value is not None:
            _check_bounds(env, e, 700.0)


def test_cover_tasks_design_covers_the_tasks() -> None:
    env = Environment(200, 200, (SQUARE,))
    tasks = ((100.0, 30.0), (100.0, 170.0))  # below and above the square
    problem = DesignProblem(env, 4, 1000.0, objective="cover-tasks", tasks=tasks)
    result = design_search(problem, step=50, coarse=100, top=2)
    best = result.best[0]
    assert best.value and best.boundary is not None
    assert all(best.boundary.polygon.covers(Point(t)) for t in tasks)
    for e in result.landscape:
        if e.boundary is not None:
            assert all(e.boundary.polygon.covers(Point(t)) for t in tasks)
            assert e.value <= (evaluate(DesignProblem(env, 4, 1000.0), e.free).value or 0) + 1e-9


def test_expected_area_agrees_with_best_expectation() -> None:
    level = load_level("paper-fig10")
    problem = DesignProblem.from_level(level, objective="expected-area")
    params = [wall_parameter(a, 200, 200) for a in level.anchors]
    e = evaluate(problem, params)
    assert e.anchors == level.anchors
    ws = valid_boundaries(level.environment, level.anchors, level.limit)
    want = best_expectation(level.environment, level.anchors, ws, level.scenarios)
    assert e.value == pytest.approx(want.expected_area)


def test_cable_length_is_minimised_by_brute_force() -> None:
    env = Environment(100, 100)
    fixed = ((0.0, 0.0), (100.0, 0.0))
    problem = DesignProblem(env, 3, 1000.0, objective="cable-length", fixed=fixed, min_area=2500)
    result = design_search(problem, step=25, coarse=25, top=1)
    best = result.best[0]
    oracle = min(
        (sum(max_cable_lengths(env, evaluate(problem, [t]).anchors, ["", "", ""])), t)
        for t in problem.positions(25)
        if Polygon(evaluate(problem, [t]).anchors).area >= 2500
    )
    assert best.value == pytest.approx(oracle[0]) and best.free == (oracle[1],)
    small = evaluate(problem, [wall_parameter((100, 25), 100, 100)])
    assert small.value is None and "below the minimum area" in small.note


def test_positions_skip_obstacles_and_fixed_anchors() -> None:
    foot = Obstacle.make("f", [(80, 0), (120, 0), (120, 40), (80, 40)], (100, 20))
    problem = DesignProblem(Environment(200, 200, (foot,)), 3, 1000.0, fixed=((0.0, 0.0),), walls=("bottom",))
    assert problem.positions(20) == [20, 40, 60, 140, 160, 180, 200]


def test_anchor_order_follows_the_direction() -> None:
    env = Environment(200, 200)
    ts = [0, 200, 400, 600]
    assert DesignProblem(env, 4, 900.0).anchors(ts) == ((0, 0), (0, 200), (200, 200), (200, 0))
    assert DesignProblem(env, 4, 900.0, clockwise=False).anchors(ts) == ((0, 0), (200, 0), (200, 200), (0, 200))
    for t in (0, 50, 200, 250, 400, 450, 600, 650):
        assert wall_parameter(wall_point(t, 200, 200), 200, 200) == t % 800


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"objective": "volume"}, "unknown objective"),
    ({"walls": ("floor",)}, "unknown wall"),
    ({"fixed": ((50.0, 50.0),)}, "not on the boundary"),
    ({"n_anchors": 1}, "at least two anchors"),
    ({"fixed": ((0.0, 0.0),) * 2}, "given twice"),
    ({"objective": "cover-tasks"}, "needs task points"),
    ({"objective": "expected-area"}, "needs scenarios"),
    ({"limit": 0.0}, "must be positive"),
])
def test_bad_problems_are_refused(kwargs: dict[str, object], message: str) -> None:
    args: dict[str, object] = {"env": Environment(200, 200), "n_anchors": 3, "limit": 900.0}
    args.update(kwargs)
    with pytest.raises(DesignError, match=message):
        DesignProblem(**args)  # type: ignore[arg-type]


def test_too_few_grid_points_is_refused() -> None:
    problem = DesignProblem(Environment(200, 200), 4, 900.0, walls=("bottom",))
    with pytest.raises(DesignError, match="grid points"):
        design_search(problem, step=200, coarse=200)


def test_budget_stops_the_search() -> None:
    problem = DesignProblem(Environment(200, 200, (SQUARE,)), 4, 1000.0)
    result = design_search(problem, step=25, coarse=50, budget=0.0)
    assert not result.complete and result.landscape == () and result.best == ()
    with ThreadPoolExecutor(2) as pool:
        evs, complete = evaluate_all(problem, itertools.combinations(problem.positions(50), 4),
                                     executor=pool, deadline=0.0)
    assert not complete and evs == []


def test_executor_gives_the_same_results_in_order() -> None:
    problem = DesignProblem(Environment(200, 200, (SQUARE,)), 3, 1000.0)
    cands = list(itertools.combinations(problem.positions(100), 3))
    here, _ = evaluate_all(problem, cands)
    seen: list[int] = []
    with ThreadPoolExecutor(3) as pool:
        there, complete = evaluate_all(problem, cands, executor=pool, in_flight=4,
                                       progress=lambda e, done, total: seen.append(done))
    assert complete and seen == list(range(1, len(cands) + 1))
    assert [(e.free, e.value) for e in here] == [(e.free, e.value) for e in there]


def test_winch_positions_stay_between_the_neighbours() -> None:
    level = load_level("one-square")
    problem = DesignProblem.from_level(level)
    sub, ts = winch_positions(problem, level.anchors, 1, 20)  # c2 = (0, 200), between (0, 0) and (200, 200)
    pts = [wall_point(t, 200, 200) for t in ts]
    assert (0.0, 200.0) in pts and (0.0, 0.0) not in pts and (200.0, 200.0) not in pts
    assert all(x == 0 or y == 200 for x, y in pts) and len(pts) == 19
    evs, _ = evaluate_all(sub, [[t] for t in ts])
    assert all(e.anchors[0] == (0, 0) and e.anchors[2:] == level.anchors[2:] for e in evs)
    assert max(e.value or 0 for e in evs) == evaluate(sub, [wall_parameter((0, 200), 200, 200)]).value


def test_symmetric_placements_tie_in_a_symmetric_room() -> None:
    """one-square is symmetric under the 8 motions of the square: mirrored designs score the same."""
    problem = DesignProblem.from_level(load_level("one-square"), n_anchors=3)
    result = design_search(problem, step=50, coarse=50, top=1)
    value = {frozenset(e.anchors): e.value for e in result.landscape}
    assert len(value) == math.comb(16, 3)
    motions = [lambda x, y: (200 - x, y), lambda x, y: (x, 200 - y), lambda x, y: (y, x), lambda x, y: (200 - y, x)]
    for design, v in value.items():
        for f in motions:
            assert value[frozenset(f(x, y) for x, y in design)] == v
    best = max(v for v in value.values() if v is not None)
    ties = [d for d, v in value.items() if v == best]
    assert len(ties) % 4 == 0  # whole orbits of the rotations


def test_a_placement_out_of_its_budget_is_unscored_and_the_search_incomplete() -> None:
    # #24: each placement's search runs under the design's time and resident-memory budget
    from cablebot.core.best_report import SearchBudget

    level = load_level("three-winches")
    free = DesignProblem.from_level(level, limit=level.limit)
    tight = DesignProblem.from_level(level, limit=level.limit, placement_budget=SearchBudget(None, 1.0))
    e = evaluate(tight, [0.0, 350.0, 650.0])
    assert e.stopped and e.value is None and "memory budget" in e.note
    assert evaluate(free, [0.0, 350.0, 650.0]).value is not None  # the same placement without it is scored
    r = design_search(tight, step=100)
    assert not r.complete and all(x.stopped for x in r.landscape)
    assert design_search(free, step=100).complete


def test_cli_design_memory_budget_says_what_it_stopped(capsys) -> None:
    from cablebot.sandbox.cli import main

    assert main(["design", "three-winches", "--step", "100", "--workers", "1", "--memory", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["complete"] is False and out["stopped_placements"] == out["evaluated"] > 0
    assert main(["design", "three-winches", "--step", "100", "--workers", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["complete"] is True and out["stopped_placements"] == 0


def test_the_expected_area_objective_is_budgeted_too() -> None:
    from cablebot.core.best_report import SearchBudget

    level = load_level("paper-fig10")
    w, h = level.environment.width, level.environment.height
    free = [wall_parameter(a, w, h) for a in level.anchors]
    # a time budget here: the enumeration counts memory as growth of the process's peak, which
    # earlier tests in the same process may already have set higher
    tight = DesignProblem.from_level(level, objective="expected-area", placement_budget=SearchBudget(1e-6, None))
    e = evaluate(tight, free)
    assert e.stopped and e.value is None and "stopped at the budget" in e.note
    assert evaluate(DesignProblem.from_level(level, objective="expected-area"), free).value is not None
