"""Workspaces (§III-D..H, §IV-A, §IV-B): Alg. 1 and 2, cables, covering, and the CLI."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString, Point, Polygon

from cablebot.core.boundary import Boundary, loop_crosses, self_tangles
from cablebot.core.environment import Environment, Obstacle
from cablebot.core.errors import CablebotError, InvalidLevelError
from cablebot.core.homotopy import homology_vector, homotopy_word
from cablebot.core.level import level_path, load_level
from cablebot.core.search import shortest_path, successive_classes
from cablebot.core.statics import positively_spanning, unit_directions
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import (
    WorkspaceError,
    boundary_from_cables,
    covering,
    level_workspaces,
    pair_classes,
    valid_boundaries,
)
from cablebot.sandbox.cli import main
from tests.scenes import random_environment

CORNERS = [(0.0, 0.0), (0.0, 200.0), (200.0, 200.0), (200.0, 0.0)]


def _square_env() -> Environment:
    return Environment(200, 200, (Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100)),))


def _perimeter_points(size: float) -> list[tuple[float, float]]:
    """Corners and edge midpoints in counter-clockwise order round the rectangle."""
    h = size / 2
    return [(0, 0), (h, 0), (size, 0), (size, h), (size, size), (h, size), (0, size), (0, h)]


@st.composite
def scenes(draw: st.DrawFn) -> tuple[Environment, list[tuple[float, float]], float]:
    n = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 10_000))
    env = random_environment(n, seed, size=100, radius=(5, 12))
    ring = _perimeter_points(env.width)
    picks = draw(st.lists(st.integers(0, 7), min_size=3, max_size=5, unique=True))
    anchors = [ring[i] for i in sorted(picks)]
    if draw(st.booleans()):
        anchors.reverse()
    chords = sum(math.dist(anchors[i], anchors[(i + 1) % len(anchors)]) for i in range(len(anchors)))
    limit = chords * draw(st.floats(1.0, 1.5))
    return env, anchors, limit


def _combos(bs: list[Boundary]) -> set[tuple[tuple[tuple[float, float], ...], ...]]:
    return {tuple(p.points for p in b.paths) for b in bs}


# ----------------------------------------------------------------- Alg. 2: nested == mitm
@given(scenes())
def test_nested_and_meet_in_the_middle_agree(scene: tuple[Environment, list, float]) -> None:
    env, anchors, limit = scene
    g = VisibilityGraph(env, anchors)
    classes = pair_classes(g, anchors, limit)
    assume(math.prod(len(c) for c in classes) <= 3000)
    mitm = valid_boundaries(env, anchors, limit, graph=g, method="reference")
    nested = valid_boundaries(env, anchors, limit, graph=g, method="nested")
    event(f"valid boundaries: {min(len(mitm), 3)}{'+' if len(mitm) >= 3 else ''}")
    assert [b.words for b in mitm] == [b.words for b in nested]
    assert _combos(mitm) == _combos(nested)


# ----------------------------------------------------------------- validity invariants
def _check_valid(env: Environment, anchors: list, limit: float, bs: list[Boundary]) -> None:
    n = len(anchors)
    assert [b.area for b in bs] == sorted((b.area for b in bs), reverse=True)
    for b in bs:
        assert b.length <= limit + 1e-9
        assert math.isclose(b.length, sum(LineString(p.points).length for p in b.paths))
        for i, p in enumerate(b.paths):
            assert p.points[0] == anchors[i] and p.points[-1] == anchors[(i + 1) % n]
            assert homotopy_word(p.points, env) == p.word
            assert not self_tangles(p.points)
        assert not homotopy_word(b.closed(), env)  # Proposition 1, recomputed from the polylines
        if len(b.ring) >= 3:
            assert math.isclose(b.area, Polygon(b.ring).area, abs_tol=1e-6)
        # the faces of the noded loop add up to the shoelace area only when it does not cross itself
        faces = shapely.polygonize(shapely.node(LineString(b.closed())).geoms)
        assert math.isclose(shapely.union_all(faces.geoms).area if faces.geoms else 0.0, b.area, abs_tol=1e-6)
        for o in env.obstacles:
            assert b.polygon.intersection(o.polygon).area < 1e-6, (o.id, [str(w) for w in b.words])


@given(scenes())
def test_valid_boundaries_are_null_homotopic_obstacle_free_and_untangled(scene: tuple) -> None:
    env, anchors, limit = scene
    _check_valid(env, anchors, limit, valid_boundaries(env, anchors, limit))


@pytest.mark.parametrize("name", ["paper-fig7", "paper-fig8", "one-square", "two-obstacles", "concave-pocket"])
def test_level_workspaces_are_valid(name: str) -> None:
    level = load_level(name)
    assert level.limit is not None
    _check_valid(level.environment, list(level.anchors), level.limit, level_workspaces(level))


def test_paper_fig7_larger_limit_is_valid_and_agrees_with_nested() -> None:
    level = load_level("paper-fig7")
    env, anchors = level.environment, list(level.anchors)
    g = VisibilityGraph(env, anchors)
    mitm = valid_boundaries(env, anchors, 1100, graph=g, method="reference")
    assert _combos(mitm) == _combos(valid_boundaries(env, anchors, 1100, graph=g, method="nested"))
    assert _combos(mitm) == _combos(valid_boundaries(env, anchors, 1100, graph=g))
    _check_valid(env, anchors, 1100, mitm)


# ----------------------------------------------------------------- analytic oracle
@st.composite
def convex_obstacles(draw: st.DrawFn) -> tuple[float, float, Obstacle]:
    w = draw(st.integers(20, 50)) * 5.0
    h = draw(st.integers(20, 50)) * 5.0
    pts = draw(st.lists(st.tuples(st.integers(6, int(w / 5) - 6), st.integers(6, int(h / 5) - 6)),
                        min_size=3, max_size=7, unique=True))
    hull = Polygon([(5 * x, 5 * y) for x, y in pts]).convex_hull
    assume(hull.geom_type == "Polygon" and hull.area > 50)
    ring = list(hull.exterior.coords)[:-1]
    c = hull.representative_point()
    return w, h, Obstacle.make("a", ring, (c.x, c.y))


@given(convex_obstacles())
def test_one_convex_obstacle_gives_one_workspace_per_wrapped_side(case: tuple[float, float, Obstacle]) -> None:
    w, h, ob = case
    env = Environment(w, h, (ob,))
    corners = [(0.0, 0.0), (0.0, h), (w, h), (w, 0.0)]
    sides = [LineString([corners[i], corners[(i + 1) % 4]]) for i in range(4)]
    hulls = [shapely.union_all([s, ob.polygon]).convex_hull for s in sides]
    lengths = [2 * (w + h) - 2 * s.length + hl.length for s, hl in zip(sides, hulls, strict=True)]
    limit = max(lengths) + 100
    got = valid_boundaries(env, corners, limit)
    assert len(got) == 4
    expected = sorted(w * h - hl.area for hl in hulls)
    assert np.allclose(sorted(b.area for b in got), expected, atol=1e-6)
    assert np.allclose(sorted(b.length for b in got), sorted(lengths), atol=1e-6)
    for b in got:  # exactly one side leaves its straight edge
        assert sum(len(p.points) > 2 for p in b.paths) == 1


def test_one_square_limit_below_every_wrap_gives_nothing() -> None:
    assert valid_boundaries(_square_env(), CORNERS, 900) == []


# ----------------------------------------------------------------- Alg. 1
def test_pair_classes_follow_the_early_stop_of_algorithm_1() -> None:
    level = load_level("paper-fig7")
    anchors, limit = list(level.anchors), 1100.0
    g = VisibilityGraph(level.environment, anchors)
    classes = pair_classes(g, anchors, limit)
    firsts = [c[0].length for c in classes]
    for i, c in enumerate(classes):
        bound = limit - (sum(firsts) - firsts[i])
        everything = successive_classes(g, anchors[i], anchors[(i + 1) % 4], limit=bound)
        reference = [p for p in everything if not self_tangles(p.points)]  # Alg. 2 drops the rest
        assert [p.word for p in c] == [p.word for p in reference]
        assert [p.length for p in c] == sorted(p.length for p in c)


def test_parallel_pairs_match_sequential() -> None:
    level = load_level("paper-fig7")
    env, anchors = level.environment, list(level.anchors)
    seq = valid_boundaries(env, anchors, 1050)
    par = valid_boundaries(env, anchors, 1050, parallel=True, method="reference")
    assert [b.words for b in seq] == [b.words for b in par] and len(seq) > 0


def test_progress_messages() -> None:
    level = load_level("paper-fig8")
    messages: list[str] = []
    level_workspaces(level, progress=messages.append, method="reference")
    assert len(messages) == 6 and messages[1].startswith("pair 1/4") and "joining" in messages[-1]
    fast: list[str] = []
    level_workspaces(level, progress=fast.append)
    assert fast[-1] == "done: 2 workspaces, complete (classes per pair 2/2/2/2)"


# ----------------------------------------------------------------- geometry predicates
def test_self_tangles() -> None:
    assert not self_tangles([(0, 0), (10, 0), (10, 10)])
    assert self_tangles([(0, 0), (10, 0), (10, 10), (5, -5)])  # crosses its first segment
    assert self_tangles([(0, 0), (10, 0), (10, 10), (0, 10), (10, 0), (20, 0)])  # revisits a corner
    assert self_tangles([(0, 0), (10, 0), (10, 10), (5, 0)])  # touches its first segment


def test_loop_crossings() -> None:
    assert not loop_crosses([(0, 0), (0, 10), (10, 10), (10, 0)])
    assert loop_crosses([(0, 0), (10, 10), (10, 0), (0, 10)])  # figure eight, segments cross
    # two lobes touching at (5, 5) without passing through each other
    assert not loop_crosses([(5, 5), (10, 0), (10, 10), (5, 5), (0, 10), (0, 0)])
    # the same point visited twice, going straight through both times: a crossing at a vertex
    assert loop_crosses([(5, 5), (10, 10), (10, 0), (5, 5), (0, 10), (0, 0)])
    # a vertex inside another segment, its neighbours on opposite sides of it
    assert loop_crosses([(0, 0), (10, 0), (10, 5), (5, 0), (5, -5), (0, -5)])
    # ... or on the same side: a touch
    assert not loop_crosses([(0, 0), (10, 0), (10, 5), (5, 0), (2, 5), (0, 5)])
    # two lobes joined by a doubled segment (5,5)-(10,5): with opposite orientations they cross
    # through it (a figure eight), with the same orientation they form a dumbbell that only touches
    lobe = [(5, 5), (10, 5), (15, 0), (20, 0), (20, 10), (15, 10), (10, 5), (5, 5)]
    assert loop_crosses([(0, 10), *lobe, (0, 0)])
    assert not loop_crosses([(0, 0), *lobe, (0, 10)])


def test_contains_matches_shapely() -> None:
    bs = level_workspaces(load_level("paper-fig7"))
    rng = np.random.default_rng(7)
    for b in bs:
        for x, y in rng.uniform(0, 200, size=(200, 2)):
            assert b.contains((x, y)) == b.polygon.covers(Point(x, y))
        assert all(b.contains(p) for p in b.ring)


def test_h_signature_at_points_agrees_with_shapely_containment() -> None:
    bs = level_workspaces(load_level("two-obstacles"))
    rng = np.random.default_rng(3)
    pts = rng.uniform(1, 199, size=(300, 2)) + 0.123
    for b in bs:
        inside = homology_vector(b.closed(), pts) != 0
        assert inside.tolist() == [b.polygon.contains(Point(p)) for p in pts]


# ----------------------------------------------------------------- §IV-A from cables
@pytest.mark.parametrize("name", ["paper-fig7", "one-square", "two-obstacles", "concave-pocket"])
def test_cable_workspace_is_among_the_enumerated(name: str) -> None:
    level = load_level(name)
    assert level.robot is not None
    b = boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)
    assert b.contains(level.robot)
    found = valid_boundaries(level.environment, level.anchors, b.length + 1)
    match = [w for w in found if w.words == b.words]
    assert len(match) == 1 and math.isclose(match[0].area, b.area)


def test_paper_fig7_cables_give_table_one_and_figure_seven() -> None:
    level = load_level("paper-fig7")
    assert level.robot is not None
    b = boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)
    assert [str(w) for w in b.words] == ["a", "a^-1 b^-1 g^-1", "g b g^-1", "g"]
    assert b.area == 16200 and math.isclose(b.length, 982.79, abs_tol=0.005)


@settings(max_examples=20)
@given(st.integers(2, 38), st.integers(2, 38))
def test_straight_cables_from_any_free_robot(ix: int, iy: int) -> None:
    env, robot = _square_env(), (5.0 * ix, 5.0 * iy)
    g = VisibilityGraph(env, CORNERS)
    assume(env.contains_free(robot) and not env.obstacles[0].polygon.covers(Point(robot)))
    assume(all(g.visible(robot, c) for c in CORNERS))
    b = boundary_from_cables(env, CORNERS, robot, [[robot, c] for c in CORNERS], graph=g)
    assert b.contains(robot) and math.isclose(b.area, 25600)
    assert any(w.words == b.words for w in valid_boundaries(env, CORNERS, b.length + 1, graph=g))


@settings(max_examples=30)
@given(st.integers(1, 3), st.integers(0, 10_000), st.integers(1, 19), st.integers(1, 19))
def test_shortest_cables_in_random_scenes(n: int, seed: int, ix: int, iy: int) -> None:
    """Shortest-path cables: their workspace is enumerated, or the robot truly cannot be held there.

    A robot in the pocket of a concave obstacle, say, has shortest cables that all pull to one side:
    the boundary bridges the pocket and leaves the robot out, and ``boundary_from_cables`` refuses.
    The independent check is the statics of §III-B: those cables do not positively span the plane.
    """
    env = random_environment(n, seed, size=100, radius=(5, 12))
    anchors = [(0.0, 0.0), (0.0, 100.0), (100.0, 100.0), (100.0, 0.0)]
    robot = (5.0 * ix + 0.5, 5.0 * iy + 0.25)  # off the grid: never on an edge's line
    assume(env.contains_free(robot))
    g = VisibilityGraph(env, anchors)
    cables = [shortest_path(g, robot, c).points for c in anchors]
    try:
        b = boundary_from_cables(env, anchors, robot, cables, graph=g)
    except WorkspaceError:
        assert not positively_spanning(unit_directions(robot, [c[1] for c in cables]))
        return
    assert b.contains(robot)
    match = [w for w in valid_boundaries(env, anchors, b.length + 1, graph=g) if w.words == b.words]
    assert len(match) == 1 and math.isclose(match[0].area, b.area)


def test_tangled_or_wrong_cables_are_refused() -> None:
    env = _square_env()
    with pytest.raises(InvalidLevelError, match="passes through an obstacle"):
        through = [[(100, 40), (100, 130), (0, 0)]] + [[(100, 40), c] for c in CORNERS[1:]]
        boundary_from_cables(env, CORNERS, (100, 40), through)
    with pytest.raises(InvalidLevelError, match="must end at anchor"):
        boundary_from_cables(env, CORNERS, (100, 40), [[(100, 40), c] for c in CORNERS[::-1]])
    with pytest.raises(InvalidLevelError, match="one cable per anchor"):
        boundary_from_cables(env, CORNERS, (100, 40), [[(100, 40), c] for c in CORNERS[:3]])


# ----------------------------------------------------------------- §IV-B covering
def test_paper_fig8_exactly_one_workspace_covers_the_tasks() -> None:
    level = load_level("paper-fig8")
    ws = level_workspaces(level)
    assert len(ws) > 1
    cover = covering(ws, level.tasks)
    assert len(cover) == 1
    assert all(cover[0].polygon.contains(Point(t)) for t in level.tasks)
    assert all(not all(b.polygon.contains(Point(t)) for t in level.tasks) for b in ws if b is not cover[0])


# ----------------------------------------------------------------- bad input and the CLI
def test_too_few_anchors_and_no_limit_are_clear_errors() -> None:
    env = _square_env()
    with pytest.raises(InvalidLevelError, match="no anchors"):
        valid_boundaries(env, [], 1000)
    with pytest.raises(InvalidLevelError, match="at least two anchors, got 1"):
        valid_boundaries(env, [(0, 0)], 1000)
    level = load_level("paper-fig10")
    with pytest.raises(CablebotError, match="limit"):
        level_workspaces(type(level)(**{**level.__dict__, "limit": None}))


def _write_level(tmp_path: Path, **changes: object) -> str:
    """one-square.json with some keys replaced (``None`` removes the key)."""
    data = json.loads(level_path("one-square").read_text())
    for key, value in changes.items():
        if value is None:
            data.pop(key, None)
        else:
            data[key] = value
    data.pop("expect", None)
    path = tmp_path / "level.json"
    path.write_text(json.dumps(data))
    return str(path)


@pytest.mark.parametrize(("changes", "args", "fragment"), [
    ({"anchors": [], "cables": None, "robot": None}, [], "anchors"),
    ({"anchors": [[0, 0]], "cables": None}, [], "anchors"),
    ({"cables": None}, ["--from-cables"], "no cables"),
    ({"limit": None}, [], "limit"),
    ({"tasks": None}, ["--cover-tasks"], "no task points"),
])
def test_cli_bad_input_exits_2_with_a_message(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                              changes: dict, args: list[str], fragment: str) -> None:
    code = main(["workspaces", _write_level(tmp_path, **changes), *args])
    err = capsys.readouterr().err
    assert code == 2 and "error" in err and fragment in err and "Traceback" not in err


def test_cli_json_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["workspaces", "paper-fig7", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    ws = out["workspaces"]
    assert len(ws) == 5 and [w["area"] for w in ws] == sorted((w["area"] for w in ws), reverse=True)
    anchors = [[0, 0], [0, 200], [200, 200], [200, 0]]
    for w in ws:
        assert set(w) == {"words", "length", "area", "faces", "connected", "paths", "wraps", "boundary"}
        assert len(w["words"]) == len(w["paths"]) == len(w["wraps"]) == 4
        for p, wraps in zip(w["paths"], w["wraps"]):  # each bend of a path is a wrapped corner (issue 25)
            assert [wr["point"] for wr in wraps] == p[1:-1] and all(0 < wr["angle"] < math.pi for wr in wraps)
        for i, p in enumerate(w["paths"]):
            assert p[0] == anchors[i] and p[-1] == anchors[(i + 1) % 4]
        assert math.isclose(Polygon(w["boundary"]).area, w["area"])


def test_cli_from_cables_and_cover_tasks(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["workspaces", "paper-fig7", "--from-cables", "--json"]) == 0
    (w,) = json.loads(capsys.readouterr().out)["workspaces"]
    assert w["words"] == ["a", "a^-1 b^-1 g^-1", "g b g^-1", "g"] and w["area"] == 16200
    assert main(["workspaces", "paper-fig8", "--cover-tasks"]) == 0
    out = capsys.readouterr().out
    assert "29050.0" in out and "26437.5" not in out
    assert main(["workspaces", "paper-fig7", "--limit", "900"]) == 0
    assert "no valid workspace" in capsys.readouterr().out


def test_progress_counts_one_workspace_in_the_singular() -> None:
    level = load_level("three-winches")
    from cablebot.core import stream_workspaces

    msgs = [str(p) for p in stream_workspaces(level.environment, level.anchors, 1000, levels=2, interval=60)]
    assert msgs[0].endswith("1 workspace found, complete up to length 789.881"), msgs[0]
    assert all("1 workspaces" not in m for m in msgs)
