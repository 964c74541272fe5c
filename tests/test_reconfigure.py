"""Stages of a motion, deformed boundaries, expected area and cable lengths (paper §IV-C)."""

from __future__ import annotations

import functools
import json
import math
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.errors import InvalidLevelError
from cablebot.core.freegroup import Word
from cablebot.core.homotopy import homology_vector, homotopy_word
from cablebot.core.level import Level, Scenario, builtin_levels, load_level
from cablebot.core.reconfigure import (
    Expectation,
    best_expectation,
    deform,
    expectations,
    level_expectations,
    max_cable_lengths,
    motion_stages,
)
from cablebot.core.revision import Crossing, Sweep
from cablebot.core.search import shortest_path
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import valid_boundaries
from cablebot.sandbox.cli import main
from tests.test_revision import IDS, env_of, exact_word, oracle_scenario


def square(id_: str, cx: float, cy: float, h: float = 2.0) -> Obstacle:
    return Obstacle.make(id_, [(cx - h, cy - h), (cx + h, cy - h), (cx + h, cy + h), (cx - h, cy + h)], (cx, cy))


@functools.cache
def ranked(name: str) -> tuple[Level, list[Expectation]]:
    level = load_level(name)
    return level, level_expectations(level)[0]


# ------------------------------------------------------------------------------- stages

def test_crossing_time_is_exact_with_waypoints() -> None:
    env = Environment(100, 100, (square("a", 10, 60), square("b", 40, 20)))
    # a: up 10 on the first leg, then right 90 on the second: x = 40 at t = 1/2 + (30/90)/2 = 2/3
    sc = Scenario("p", 1.0, {"a": ((0.0, 10.0), (90.0, 10.0))})
    [st] = motion_stages(env, sc)
    assert st == Crossing(float(Fraction(2, 3)), "a", "b", "b^-1")


def test_both_moving_the_upper_point_is_the_mover() -> None:
    """a (high) goes right, b (low) goes left: they share x at t = 1/2 with a above b."""
    env = Environment(100, 100, (square("a", 20, 70), square("b", 80, 30)))
    sc = Scenario("p", 1.0, {"a": ((60.0, 0.0),), "b": ((-60.0, 0.0),)})
    assert motion_stages(env, sc) == [Crossing(0.5, "a", "b", "b^-1")]
    low = Scenario("q", 1.0, {"a": ((60.0, -60.0),), "b": ((-60.0, 40.0),)})
    [st] = motion_stages(env, low)  # now a passes below b: b crosses r_a, right to left
    assert (st.mover, st.along) == ("b", "a")


def test_sweeps_of_fixed_points_only_above_the_point() -> None:
    env = Environment(100, 100, (square("a", 20, 50),))
    sc = Scenario("p", 1.0, {"a": ((60.0, 0.0),)})
    pts = [(50.0, 100.0), (30.0, 0.0), (80.0, 100.0)]
    assert motion_stages(env, sc, pts) == [Sweep(0.5, "a", 0, "right")]
    back = Scenario("q", 1.0, {"a": ((60.0, 0.0), (0.0, 0.0))})
    assert [(s.time, s.direction) for s in motion_stages(env, back, pts)] == [(0.25, "right"), (0.75, "left")]


def test_half_open_rule_for_a_ray_ending_on_a_point() -> None:
    """A ray stopping exactly below a point has swept it (the point counts as right of it)."""
    env = Environment(100, 100, (square("a", 70, 50),))
    left = Scenario("p", 1.0, {"a": ((-20.0, 0.0),)})  # x: 70 -> 50, the point is at x = 50
    assert motion_stages(env, left, [(50.0, 100.0)]) == [Sweep(1.0, "a", 0, "left")]
    right = Scenario("q", 1.0, {"a": ((-20.0, 0.0), (0.0, 0.0))})  # and back: leaves at once
    assert [s.direction for s in motion_stages(env, right, [(50.0, 100.0)])] == ["left", "right"]


def test_unknown_obstacle_in_a_scenario() -> None:
    env = Environment(100, 100, (square("a", 20, 50),))
    with pytest.raises(InvalidLevelError, match="unknown obstacle id"):
        motion_stages(env, Scenario("p", 1.0, {"z": ((1.0, 0.0),)}))


@pytest.mark.parametrize("word", ["a", "b c^-1 a", "c a b^-1 a^-1", "b a c"])
def test_coincident_events_match_the_push(word: str) -> None:
    """Three points share x at the same instant (a over c over b), plus a boundary point there."""
    reps = np.array([[6.0, 12.0], [10.0, 3.0], [14.0, 7.0]])
    sc = Scenario("p", 1.0, {"a": ((8.0, 0.0),), "c": ((-8.0, 0.0),)})
    s, t = (10.0, 15.0), (20.0, 0.0)
    stages = motion_stages(env_of(reps, IDS[:3]), sc, [s, t])
    assert {st.time for st in stages} == {0.5} and len(stages) == 5
    w = Word.parse(word)
    assert oracle_scenario(w, reps, sc, IDS[:3], s, t, 40) == exact_word(w, reps, sc, s, t, IDS[:3])


def test_paper_fig10_stages_have_no_sweeps_and_stay_ordered() -> None:
    level = load_level("paper-fig10")
    for sc in level.scenarios:
        stages = motion_stages(level.environment, sc, level.anchors)
        assert [s.time for s in stages] == sorted(s.time for s in stages)
        assert all(isinstance(s, Crossing) for s in stages)


# ------------------------------------------------------------------------------- boundaries

def winding(ring, p) -> int:
    """Winding number of the closed ring round ``p`` by angle summation (independent of rays)."""
    total = 0.0
    n = len(ring)
    for i in range(n):
        (ax, ay), (bx, by) = ring[i], ring[(i + 1) % n]
        a1, a2 = math.atan2(ay - p[1], ax - p[0]), math.atan2(by - p[1], bx - p[0])
        d = a2 - a1
        total += (d + math.pi) % (2 * math.pi) - math.pi
    return round(total / (2 * math.pi))


def winding_region(ring):
    """The points the loop winds round (shapely faces of the noded ring), and their windings."""
    n = len(ring)
    edges = [(ring[i], ring[(i + 1) % n]) for i in range(n)]
    lines = shapely.unary_union([LineString(e) for e in edges if e[0] != e[1]])
    faces = list(shapely.polygonize([lines]).geoms)
    marks = [winding(ring, (q.x, q.y)) for q in (f.representative_point() for f in faces)]
    inside = [f for f, w in zip(faces, marks, strict=True) if w != 0]
    return shapely.unary_union(inside) if inside else Polygon(), {w for w in marks if w}


def assert_valid_deformation(env: Environment, words: list[Word], ring, paths, area: float):
    """Null-homotopic, the paths' own words, one winding sign, area, and no obstacle inside."""
    prod = Word()
    for w in words:
        prod = prod * w
    assert prod == Word()
    for p, w in zip(paths, words, strict=True):
        assert homotopy_word(p.points, env) == w
    assert not homology_vector([*ring, ring[0]], env).any()
    region, signs = winding_region(ring)
    assert len(signs) <= 1 and signs <= {-1, 1}, signs
    assert math.isclose(region.area, area, abs_tol=1e-6)
    for o in env.obstacles:
        assert region.intersection(o.polygon).area < 1e-6, o.id
        assert winding(ring, o.rep) == 0
    return region


@pytest.mark.parametrize("name", ["paper-fig10", "paper-fig11"])
def test_every_deformed_boundary_is_valid(name: str) -> None:
    """Deformed paths may wrap a moved obstacle in a lasso: the region is where the loop winds."""
    level, results = ranked(name)
    assert results
    finals = {s.name: level.environment.moved(s.final_offsets()) for s in level.scenarios}
    for e in results:
        for c in (e.current, *e.scenarios):
            b = c.boundary
            assert_valid_deformation(c.environment, list(c.words), b.ring, b.paths, b.area)
            if c.probability is not None:
                assert c.environment.obstacles == finals[c.name].obstacles


def test_expected_area_and_best_boundary_by_brute_force() -> None:
    level = load_level("paper-fig11")
    env = level.environment
    bs = valid_boundaries(env, level.anchors, level.limit)
    results = expectations(env, level.anchors, bs, level.scenarios, cables=False)
    assert len(results) == len(bs)
    best = max(results, key=lambda e: sum(c.area * c.probability for c in e.scenarios))
    for e in results:
        manual = 0.0
        for sc in level.scenarios:
            d = deform(env, level.anchors, list(e.current.words), sc, cables=False)
            manual += d.area * sc.probability
        assert math.isclose(e.expected_area, manual, abs_tol=1e-9)
    assert results[0].expected_area == best.expected_area
    chosen = best_expectation(env, level.anchors, bs, level.scenarios)
    assert chosen.current.words == results[0].current.words and len(chosen.max_cable_lengths) == 4
    # the choice differs from the largest current workspace: the motion matters
    assert max(bs, key=lambda b: b.area).words != chosen.current.words


@pytest.mark.parametrize("name", ["paper-fig10", "paper-fig11"])
def test_level_revisions_match_the_push(name: str) -> None:
    """Each boundary path's revised word equals the stepwise push of the level's own motion."""
    level, results = ranked(name)
    env = level.environment
    for e in results[:3]:
        for c, sc in zip(e.scenarios, level.scenarios, strict=True):
            for k, w in enumerate(e.current.words):
                s, t = level.anchors[k], level.anchors[(k + 1) % 4]
                pushed = oracle_scenario(w, env.reps, sc, env.ids, s, t, 40)
                assert pushed == c.words[k], (name, sc.name, k)


def test_static_scenario_changes_nothing() -> None:
    level = load_level("paper-fig10")
    still = Scenario("still", 1.0, {})
    [e] = expectations(level.environment, level.anchors, [["a", "a^-1 b^-1 g^-1", "g b g^-1", "g"]], [still])
    assert e.scenarios[0].words == e.current.words
    assert e.expected_area == e.current.area == 16200.0
    assert e.scenarios[0].cable_lengths == e.current.cable_lengths


def test_sweep_of_an_anchor_revises_and_stays_valid() -> None:
    """An obstacle passes under a top anchor: the two paths at that anchor change ends."""
    env = Environment(200, 200, (square("a", 60, 120, 10), square("b", 150, 60, 10)))
    anchors = [(0.0, 0.0), (0.0, 200.0), (100.0, 200.0), (200.0, 200.0), (200.0, 0.0)]
    bs = valid_boundaries(env, anchors, 1000)
    sc = Scenario("slide", 1.0, {"a": ((80.0, 0.0),)})
    stages = motion_stages(env, sc, anchors)
    assert [type(s) for s in stages] == [Sweep]
    for e in expectations(env, anchors, bs, [sc]):
        c = e.scenarios[0]
        before, after = e.current.words, c.words
        assert after[1] == before[1] * Word.parse("a") and after[2] == Word.parse("a^-1") * before[2]
        assert_valid_deformation(c.environment, list(after), c.boundary.ring, c.boundary.paths, c.area)
        for k in (1, 2):
            s, t = anchors[k], anchors[k + 1]
            assert oracle_scenario(before[k], env.reps, sc, env.ids, s, t, 30) == after[k]


# ------------------------------------------------------------------------------- cable lengths

def test_cable_lengths_in_an_empty_room_are_distances() -> None:
    anchors = [(0.0, 0.0), (0.0, 30.0), (40.0, 30.0), (40.0, 0.0)]
    got = max_cable_lengths(Environment(40, 30), anchors, ["", "", "", ""])
    assert got == pytest.approx([50.0] * 4)


@pytest.mark.parametrize("name", ["paper-fig10", "paper-fig11"])
def test_cable_lengths_inside_the_workspace_both_ways_round(name: str) -> None:
    """Max over anchors of the in-class shortest path; it lies in the workspace; either direction."""
    from cablebot.core.search import shortest_in_class

    level, results = ranked(name)
    e = results[0]
    for c in (e.current, *e.scenarios):
        words, n = list(c.words), len(c.words)
        g = VisibilityGraph(c.environment, level.anchors)
        ring = c.boundary.closed()  # paths may share segments both ways ("hairs" of zero area)
        region = shapely.union(winding_region(c.boundary.ring)[0], LineString(ring)).buffer(1e-6)
        for i in range(n):
            lengths = []
            for j in range(n):
                if j == i:
                    continue
                fwd, back = Word(), Word()
                k = i
                while k != j:
                    fwd, k = fwd * words[k], (k + 1) % n
                k = i
                while k != j:
                    k = (k - 1) % n
                    back = back * words[k].inverse()
                assert fwd == back
                p = shortest_in_class(g, level.anchors[i], level.anchors[j], fwd)
                assert region.contains(LineString(p.points))
                assert p.length >= shortest_path(g, level.anchors[i], level.anchors[j]).length - 1e-9
                lengths.append(p.length)
            assert c.cable_lengths[i] == pytest.approx(max(lengths))
            assert c.cable_lengths[i] >= c.boundary.paths[i].length - 1e-9
    assert e.max_cable_lengths == pytest.approx(
        [max(c.cable_lengths[i] for c in (e.current, *e.scenarios)) for i in range(4)]
    )


# ------------------------------------------------------------------------------- expect blocks

def check_expectation(level: Level, value: dict[str, Any]) -> None:
    """``"expectation"``: the best boundary of ``cablebot expect`` and its deformations (§IV-C)."""
    known = {"best_words", "current_area", "stages", "words", "areas", "expected_area", "max_cable_lengths"}
    assert set(value) <= known, f"unknown expectation keys {sorted(set(value) - known)}"
    best = ranked(level.name)[1][0]
    by_name = {c.name: c for c in best.scenarios}
    if "best_words" in value:
        assert [str(w) for w in best.current.words] == value["best_words"]
    if "current_area" in value:
        assert best.current.area == pytest.approx(value["current_area"], abs=1e-3)
    if "expected_area" in value:
        assert best.expected_area == pytest.approx(value["expected_area"], abs=1e-3)
    for name, stages in value.get("stages", {}).items():
        assert [str(s) for s in by_name[name].stages] == stages
    for name, words in value.get("words", {}).items():
        assert [str(w) for w in by_name[name].words] == words
    for name, area in value.get("areas", {}).items():
        assert by_name[name].area == pytest.approx(area, abs=1e-3)
    if "max_cable_lengths" in value:
        assert list(best.max_cable_lengths) == pytest.approx(value["max_cable_lengths"], abs=1e-2)


LEVELS_WITH_EXPECTATION = [p.stem for p in builtin_levels() if "expectation" in load_level(p.stem).expect]


@pytest.mark.parametrize("name", LEVELS_WITH_EXPECTATION)
def test_level_expectation_blocks(name: str) -> None:
    """Checks the ``"expectation"`` expect key of every level that has one."""
    level = load_level(name)
    check_expectation(level, level.expect["expectation"])


def test_paper_levels_carry_an_expectation() -> None:
    assert {"paper-fig10", "paper-fig11"} <= set(LEVELS_WITH_EXPECTATION)


def test_expectation_checker_catches_a_wrong_value() -> None:
    level = load_level("paper-fig10")
    with pytest.raises(AssertionError):
        check_expectation(level, {"expected_area": 10435.0})
    with pytest.raises(AssertionError):
        check_expectation(level, {"bogus": 1})


# ------------------------------------------------------------------------------- CLI

def test_cli_json(capsys) -> None:
    assert main(["expect", "paper-fig10", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["source"] == "cables" and out["best"] == 0
    [b] = out["boundaries"]
    assert b["current"]["words"] == ["a", "a^-1 b^-1 g^-1", "g b g^-1", "g"]
    p1 = b["scenarios"][0]
    assert p1["name"] == "P1" and p1["stages"] == ["a along b^-1", "a along g^-1"]
    assert p1["history"][0] == ["b^-1 a b", "b^-1 a^-1 g^-1", "g b g^-1", "g"]
    total = sum(s["area"] * s["probability"] for s in b["scenarios"])
    assert b["expected_area"] == pytest.approx(total)
    assert len(b["max_cable_lengths"]) == 4


def test_cli_table_and_top(capsys) -> None:
    assert main(["expect", "paper-fig11", "--top", "2"]) == 0
    out = capsys.readouterr().out
    assert "27 valid workspaces" in out and out.count("expected area") == 3
    assert "best: #1, expected area 23408.75" in out
    assert "b along a" in out


@pytest.mark.parametrize("argv, message", [
    (["expect", "one-square"], "no scenarios"),
    (["expect", "no-such-level"], "no level file"),
    (["expect", "paper-fig10", "--top", "-1"], "--top"),
])
def test_cli_errors(capsys, argv, message) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("cablebot expect: error:") and message in err


def test_deformed_regions_as_polygons_match_their_shoelace_area() -> None:
    """Lasso-shaped deformed loops (they touch themselves round a moved obstacle) still give the
    right shapely region: its area is the shoelace area and it holds no obstacle."""
    from cablebot.core.workspace import level_workspaces

    level = load_level("paper-fig11")
    ranked = expectations(level.environment, level.anchors, level_workspaces(level), level.scenarios, cables=False)
    lassos = 0
    for e in ranked:
        for c in (e.current, *e.scenarios):
            b = c.boundary
            region = b.polygon
            lassos += not Polygon(b.ring).is_valid
            assert math.isclose(region.area, b.area, rel_tol=1e-9, abs_tol=1e-6), [str(w) for w in b.words]
            assert c.environment.solid.intersection(region).area < 1e-6
    assert lassos > 0  # the case that make_valid got wrong is among them
