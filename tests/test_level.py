"""Level loading and validation (docs/design.md §6, paper §IV-C scenarios): one test per rule, round trips,
reps, and the motion check against a time-sampling oracle."""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

import cablebot.core.level as level_mod
from cablebot.core.errors import CablebotError, InvalidLevelError
from cablebot.core.level import Level, Scenario, builtin_levels, load_level, parse_level, save_level

Data = dict[str, Any]


def base() -> Data:
    """docs/design.md §6's example with a second obstacle ``b`` (top right)."""
    return {
        "format": 1,
        "name": "two-squares",
        "title": "Two obstacles",
        "description": "Four corner winches and two squares.",
        "bounds": [200, 200],
        "obstacles": [
            {"id": "a", "points": [[80, 80], [120, 80], [120, 120], [80, 120]], "rep": [100, 100]},
            {"id": "b", "points": [[140, 140], [180, 140], [180, 180], [140, 180]]},
        ],
        "anchors": [[0, 0], [200, 0], [200, 200], [0, 200]],
        "robot": [100, 40],
        "cables": [[[100, 40], [0, 0]], [[100, 40], [200, 0]],
                   [[100, 40], [180, 140], [200, 200]], [[100, 40], [0, 200]]],
        "tasks": [[60, 40], [150, 40]],
        "limit": 1000,
        "scenarios": [{"name": "left", "probability": 1.0, "moves": {"a": [[-30, 0]]}}],
        "expect": {"workspaces": 4},
    }


def _walk(d: Data, path: str) -> tuple[Any, Any]:
    """The container holding the dotted ``path`` (integers index lists) and the last key."""
    *head, last = [int(k) if k.isdigit() else k for k in path.split(".")]
    node: Any = d
    for k in head:
        node = node[k]
    return node, last


def setting(path: str, value: Any) -> Callable[[Data], Any]:
    """Mutation setting the value at a dotted path."""
    def mutate(d: Data) -> None:
        node, last = _walk(d, path)
        node[last] = value
    return mutate


def deleting(path: str) -> Callable[[Data], Any]:
    def mutate(d: Data) -> None:
        node, last = _walk(d, path)
        del node[last]
    return mutate


def replacing(value: Any) -> Callable[[Data], Any]:
    return lambda d: value


SQUARE_ABOVE_A = [[80, 140], [120, 140], [120, 180], [80, 180]]

# (mutation, expected field, fragment of the reason)
BAD = {
    "not-an-object": (replacing([1, 2]), "", "must be a JSON object"),
    "missing-format": (deleting("format"), "", "missing the required key 'format'"),
    "missing-name": (deleting("name"), "", "missing the required key 'name'"),
    "missing-bounds": (deleting("bounds"), "", "missing the required key 'bounds'"),
    "missing-obstacles": (deleting("obstacles"), "", "missing the required key 'obstacles'"),
    "missing-anchors": (deleting("anchors"), "", "missing the required key 'anchors'"),
    "unknown-top-key": (setting("robots", [1, 1]), "", "unknown key 'robots' in the level; did you mean 'robot'"),
    "format-2": (setting("format", 2), "format", "must be 1"),
    "format-bool": (setting("format", True), "format", "must be 1"),
    "name-number": (setting("name", 5), "name", "must be a string, got the number 5"),
    "name-empty": (setting("name", " "), "name", "must not be empty"),
    "title-type": (setting("title", None), "title", "must be a string, got null"),
    "description-type": (setting("description", ["x"]), "description", "must be a string"),
    "bounds-string": (setting("bounds", "200x200"), "bounds", "must be [width, height]"),
    "bounds-negative": (setting("bounds.1", -1), "bounds[1]", "must be a positive number"),
    "bounds-bool": (setting("bounds.1", True), "bounds[1]", "must be a number, got true"),
    "bounds-nan": (setting("bounds.0", math.nan), "bounds[0]", "must be a finite number, got nan"),
    "bounds-inf": (setting("bounds.0", math.inf), "bounds[0]", "must be a finite number, got inf"),
    "bounds-string-number": (setting("bounds.0", "200"), "bounds[0]", "must be a number, got a string ('200')"),
    "obstacles-object": (setting("obstacles", {}), "obstacles", "must be a list"),
    "obstacle-not-object": (setting("obstacles.0", "a"), "obstacles[0]", "must be a JSON object"),
    "obstacle-unknown-key": (setting("obstacles.0.pts", []), "obstacles[0]", "unknown key 'pts'"),
    "obstacle-missing-id": (deleting("obstacles.1.id"), "obstacles[1]", "missing the required key 'id'"),
    "obstacle-missing-points": (deleting("obstacles.1.points"), "obstacles[1]", "missing the required key 'points'"),
    "id-not-identifier": (setting("obstacles.0.id", "1a"), "obstacles[0].id", "'1a' is not a valid obstacle id"),
    "id-with-caret": (setting("obstacles.0.id", "a^1"), "obstacles[0].id", "not a valid obstacle id"),
    "id-duplicate": (setting("obstacles.1.id", "a"), "obstacles[1].id", "'a' is already used by obstacles[0]"),
    "points-string": (setting("obstacles.0.points", "square"), "obstacles[0] (a).points", "must be a list"),
    "points-two": (setting("obstacles.0.points", [[80, 80], [120, 80]]), "obstacles[0] (a).points",
                   "needs at least 3 corners, got 2"),
    "point-string-coordinate": (setting("obstacles.0.points.2.1", "120"), "obstacles[0] (a).points[2][1]",
                                "must be a number"),
    "point-three-numbers": (setting("obstacles.0.points.2", [1, 2, 3]), "obstacles[0] (a).points[2]",
                            "must be a point [x, y]"),
    "points-closed-ring": (setting("obstacles.0.points", [[80, 80], [120, 80], [120, 120], [80, 80]]),
                           "obstacles[0] (a).points", "points[3] (80, 80) repeats points[0] (do not repeat"),
    "points-repeated": (setting("obstacles.0.points", [[80, 80], [120, 80], [80, 80], [120, 120]]),
                        "obstacles[0] (a).points", "points[2] (80, 80) repeats points[0]"),
    "points-collinear": (setting("obstacles.0.points", [[80, 80], [100, 100], [120, 120]]),
                         "obstacles[0] (a).points", "no area"),
    "points-bowtie": (setting("obstacles.0.points", [[80, 80], [120, 120], [120, 80], [80, 120]]),
                      "obstacles[0] (a).points", "crosses or touches itself at (100, 100)"),
    "points-self-touching": (setting("obstacles.0.points",
                                     [[80, 80], [120, 80], [100, 100], [120, 120], [80, 120], [100, 100]]),
                             "obstacles[0] (a).points", "repeats points[2]"),
    "obstacle-outside": (setting("obstacles.1.points.1", [210, 140]), "obstacles[1] (b).points[1]",
                         "(210, 140) is outside the bounds [0, 200] x [0, 200]"),
    "obstacles-overlap": (setting("obstacles.1.points", [[110, 110], [150, 110], [150, 150]]),
                          "obstacles[1] (b)", "overlaps obstacle a (obstacles[0])"),
    "obstacle-contains-other": (setting("obstacles.1.points", [[60, 60], [140, 60], [140, 140], [60, 140]]),
                                "obstacles[1] (b)", "overlaps obstacle a"),
    "rep-outside": (setting("obstacles.0.rep", [130, 100]), "obstacles[0] (a).rep", "strictly inside"),
    "rep-on-edge": (setting("obstacles.0.rep", [120, 100]), "obstacles[0] (a).rep", "strictly inside"),
    "rep-not-point": (setting("obstacles.0.rep", 100), "obstacles[0] (a).rep", "must be a point [x, y]"),
    "reps-share-x": (setting("obstacles.1", {"id": "b", "points": SQUARE_ABOVE_A, "rep": [100, 160]}),
                     "obstacles[1] (b).rep", "shares x = 100 with the rep of obstacle a (obstacles[0])"),
    "anchors-one": (setting("anchors", [[0, 0]]), "anchors", "needs at least 2 points, got 1"),
    "anchors-not-list": (setting("anchors", 4), "anchors", "must be a list"),
    "anchor-off-boundary": (setting("anchors.1", [199, 50]), "anchors[1]",
                            "(199, 50) is not on the boundary of the 200 x 200 rectangle"),
    "anchor-outside": (setting("anchors.1", [250, 0]), "anchors[1]", "not on the boundary"),
    "anchor-repeated": (setting("anchors.3", [0, 0]), "anchors[3]", "(0, 0) repeats anchors[0]"),
    "anchors-out-of-order": (setting("anchors", [[0, 0], [200, 200], [200, 0], [0, 200]]), "anchors",
                             "in order along the boundary (either direction), but walking anticlockwise "
                             "from (0, 0) they come as anchors[0, 2, 1, 3]"),
    "robot-inside-obstacle": (setting("robot", [100, 100]), "robot", "(100, 100) is inside obstacle a"),
    "robot-outside": (setting("robot", [100, 240]), "robot", "outside the bounds"),
    "robot-not-point": (setting("robot", "center"), "robot", "must be a point [x, y]"),
    "task-inside-obstacle": (setting("tasks.1", [150, 150]), "tasks[1]", "inside obstacle b"),
    "task-outside": (setting("tasks.0", [-5, 40]), "tasks[0]", "outside the bounds"),
    "tasks-not-list": (setting("tasks", [1, 2]), "tasks[0]", "must be a point"),
    "cables-without-robot": (deleting("robot"), "cables", 'add "robot": [x, y]'),
    "cables-count": (setting("cables", [[[100, 40], [0, 0]]]), "cables", "exactly one cable per anchor (4), got 1"),
    "cable-one-point": (setting("cables.0", [[100, 40]]), "cables[0]", "needs at least 2 points, got 1"),
    "cable-not-from-robot": (setting("cables.1.0", [100, 41]), "cables[1][0]", "(100, 41) must be the robot (100, 40)"),
    "cable-wrong-anchor": (setting("cables.1.1", [200, 200]), "cables[1][1]", "(200, 200) must be anchors[1] (200, 0)"),
    "cable-through-obstacle": (setting("cables.2", [[100, 40], [100, 200], [200, 200]]), "cables[2]",
                               "segment from (100, 40) to (100, 200) passes through an obstacle"),
    "cable-bend-inside": (setting("cables.2", [[100, 40], [100, 100], [200, 200]]), "cables[2][1]",
                          "inside obstacle a"),
    "limit-zero": (setting("limit", 0), "limit", "must be a positive number, got 0"),
    "limit-string": (setting("limit", "1000"), "limit", "must be a number"),
    "expect-list": (setting("expect", []), "expect", "must be a JSON object"),
    "scenarios-object": (setting("scenarios", {}), "scenarios", "must be a list"),
    "scenario-not-object": (setting("scenarios.0", "left"), "scenarios[0]", "must be a JSON object"),
    "scenario-unknown-key": (setting("scenarios.0.prob", 1), "scenarios[0]",
                             "unknown key 'prob' in scenarios[0]; did you mean 'probability'"),
    "scenario-missing-moves": (deleting("scenarios.0.moves"), "scenarios[0]", "missing the required key 'moves'"),
    "scenario-name-type": (setting("scenarios.0.name", 1), "scenarios[0].name", "must be a string"),
    "scenario-names-repeat": (setting("scenarios", [{"name": "s", "probability": 0.5, "moves": {}},
                                                    {"name": "s", "probability": 0.5, "moves": {}}]),
                              "scenarios[1].name", "'s' is used by an earlier scenario"),
    "probability-above-1": (setting("scenarios.0.probability", 1.5), "scenarios[0] (left).probability",
                            "between 0 and 1, got 1.5"),
    "probability-string": (setting("scenarios.0.probability", "1"), "scenarios[0] (left).probability",
                           "must be a number"),
    "probabilities-sum": (setting("scenarios", [{"name": n, "probability": p, "moves": {}}
                                                for n, p in (("p1", 0.5), ("p2", 0.3), ("p3", 0.1))]),
                          "scenarios", "must add up to 1, but 0.5 + 0.3 + 0.1 = 0.9"),
    "moves-not-object": (setting("scenarios.0.moves", [["a", 1]]), "scenarios[0] (left).moves",
                         "must be a JSON object"),
    "moves-unknown-obstacle": (setting("scenarios.0.moves", {"z": [[1, 1]]}), "scenarios[0] (left).moves.z",
                               "there is no obstacle 'z' (obstacles: a, b)"),
    "moves-empty": (setting("scenarios.0.moves.a", []), "scenarios[0] (left).moves.a", "needs at least 1 point, got 0"),
    "moves-bad-waypoint": (setting("scenarios.0.moves.a", [[-30]]), "scenarios[0] (left).moves.a[0]",
                           "must be a point [x, y]"),
    "moves-out-of-bounds": (setting("scenarios.0.moves.a", [[-30, 0], [-90, 0]]), "scenarios[0] (left).moves.a[1]",
                            "offset (-90, 0) takes obstacle a outside the bounds"),
    "moves-end-rep-shares-x": (setting("scenarios.0.moves", {"b": [[-60, 0]]}), "scenarios[0] (left).moves",
                               "at the end of the motion the reps of obstacles a and b both have x = 100"),
    "moves-end-overlap": (setting("scenarios.0.moves.a", [[40, 40]]), "scenarios[0] (left).moves",
                          "obstacles a and b collide during the motion"),
}


@pytest.mark.parametrize("case", list(BAD), ids=list(BAD))
def test_bad_level_names_field_and_reason(case: str) -> None:
    mutate, field, fragment = BAD[case]
    d = base()
    replaced = mutate(d)
    data = d if replaced is None else replaced
    with pytest.raises(InvalidLevelError) as info:
        parse_level(data)
    assert info.value.field == field, str(info.value)
    assert fragment in info.value.reason, str(info.value)
    assert str(info.value).startswith(field) and fragment in str(info.value)


def test_base_level_is_valid() -> None:
    level = parse_level(base())
    assert level.environment.ids == ("a", "b")
    assert level.scenarios[0].moves == {"a": ((-30.0, 0.0),)}
    assert level.cables[2] == ((100.0, 40.0), (180.0, 140.0), (200.0, 200.0))
    d = base()
    d["cables"][3] = [[100, 40], [80, 80], [80, 120], [0, 200]]  # touches a's corner, runs along its side
    assert parse_level(d).cables[3][1] == (80.0, 80.0)


def test_optional_keys_default() -> None:
    d = base()
    for key in ("title", "description", "robot", "cables", "tasks", "limit", "scenarios", "expect"):
        del d[key]
    level = parse_level(d)
    assert (level.title, level.description, level.robot, level.cables) == ("", "", None, ())
    assert (level.tasks, level.limit, level.scenarios, dict(level.expect)) == ((), None, (), {})


def test_source_names_the_file() -> None:
    with pytest.raises(InvalidLevelError, match=r"^limit: must be a positive number, got -1 \(in my\.json\)$"):
        parse_level({**base(), "limit": -1}, source="my.json")


def touching_pair() -> Data:
    """Two squares sharing the edge x = 100: one solid block."""
    d = base()
    d["obstacles"] = [
        {"id": "a", "points": [[60, 80], [100, 80], [100, 120], [60, 120]]},
        {"id": "b", "points": [[100, 80], [140, 80], [140, 120], [100, 120]]},
        {"id": "c", "points": [[140, 120], [160, 120], [150, 140]]},  # touches b at a corner
    ]
    del d["scenarios"], d["cables"]
    return d


def test_touching_obstacles_allowed_and_shared_edge_counts_as_inside() -> None:
    d = touching_pair()
    env = parse_level(d).environment
    assert env.ids == ("a", "b", "c")
    assert env.solid.geom_type == "MultiPolygon"  # a+b merge, c only touches at a point
    d["robot"] = [100, 100]
    with pytest.raises(InvalidLevelError, match=r"^robot: \(100, 100\) is inside obstacle a / b"):
        parse_level(d)
    d["robot"] = [100, 120]  # on the outer boundary of the block: touching is fine
    assert parse_level(d).robot == (100.0, 120.0)


def test_cable_along_shared_edge_is_inside() -> None:
    d = touching_pair()
    d["cables"] = [[[100, 40], a] for a in d["anchors"]]
    d["cables"][2] = [[100, 40], [200, 40], [200, 200]]
    d["cables"][3] = [[100, 40], [0, 40], [0, 200]]
    assert parse_level(d).cables[2][1] == (200.0, 40.0)
    d["cables"][3] = [[100, 40], [100, 200], [0, 200]]
    with pytest.raises(InvalidLevelError, match=r"^cables\[3\]: the segment from \(100, 40\) to \(100, 200\)"):
        parse_level(d)


@pytest.mark.parametrize("anchors", [
    [[0, 0], [200, 0], [200, 200], [0, 200]],   # anticlockwise
    [[0, 0], [0, 200], [200, 200], [200, 0]],   # clockwise (paper's Table I numbering)
    [[200, 200], [0, 200], [0, 0], [200, 0]],   # anticlockwise, starting elsewhere
    [[0, 50], [0, 10], [30, 0], [200, 120], [100, 200]],
    [[0, 10], [0, 50]],
])
def test_anchor_orders_accepted(anchors: list[list[float]]) -> None:
    d = base()
    d["anchors"] = anchors
    del d["cables"]
    assert len(parse_level(d).anchors) == len(anchors)


def test_given_reps_are_used() -> None:
    d = base()
    d["obstacles"][0]["rep"] = [81, 119.5]
    d["obstacles"][1]["rep"] = [179, 141]
    env = parse_level(d).environment
    assert [o.rep for o in env.obstacles] == [(81.0, 119.5), (179.0, 141.0)]


def test_default_rep_nudged_off_a_given_reps_x() -> None:
    d = base()
    d["obstacles"][1] = {"id": "b", "points": SQUARE_ABOVE_A}  # same x range as a, rep at x = 100
    env = parse_level(d).environment
    a, b = env.obstacles
    assert a.rep == (100.0, 100.0)
    assert b.rep[0] != 100.0 and b.polygon.contains(shapely.Point(b.rep))


@st.composite
def star_polygons(draw: st.DrawFn, cx: float, cy: float, r: float) -> list[list[float]]:
    """A random star-shaped (often concave) polygon around ``(cx, cy)`` within radius ``r``."""
    n = draw(st.integers(3, 9))
    angles = sorted(draw(st.lists(st.floats(0, 2 * math.pi - 1e-3), min_size=n, max_size=n, unique=True)))
    radii = draw(st.lists(st.floats(0.2 * r, r), min_size=n, max_size=n))
    if any(b - a < 1e-2 for a, b in zip(angles, angles[1:])) or angles[-1] - angles[0] > 2 * math.pi - 1e-2:
        angles = [2 * math.pi * k / n for k in range(n)]
    return [[round(cx + s * math.cos(t), 3), round(cy + s * math.sin(t), 3)] for t, s in zip(angles, radii)]


@st.composite
def grid_levels(draw: st.DrawFn) -> Data:
    """Random valid levels: one star polygon per occupied cell of a 4 x 4 grid on 200 x 200."""
    cells = draw(st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3)), min_size=1, max_size=7, unique=True))
    obstacles = []
    for k, (i, j) in enumerate(cells):
        pts = draw(star_polygons(25 + 50 * i, 25 + 50 * j, 22))
        if shapely.Polygon(pts).is_valid and shapely.Polygon(pts).area > 1:
            obstacles.append({"id": f"o{k}", "points": pts})
    cut = draw(st.lists(st.integers(0, 7999), min_size=2, max_size=6, unique=True))
    anchors = [perimeter_point(t / 10, 200, 200) for t in sorted(cut)]
    if draw(st.booleans()):
        anchors.reverse()
    return {"format": 1, "name": "random", "bounds": [200, 200], "obstacles": obstacles,
            "anchors": anchors}


def perimeter_point(t: float, w: float, h: float) -> list[float]:
    """Inverse of ``perimeter_parameter`` (anticlockwise from (0, 0)), for building anchors."""
    sides = [[t, 0.0], [w, t - w], [w - (t - w - h), h], [0.0, h - (t - 2 * w - h)]]
    return sides[(t >= w) + (t >= w + h) + (t >= 2 * w + h)]


@given(grid_levels())
def test_default_reps_strictly_inside_and_distinct_in_x(d: Data) -> None:
    env = parse_level(d).environment
    xs = [o.rep[0] for o in env.obstacles]
    assert len(set(xs)) == len(xs)
    for o in env.obstacles:
        assert o.polygon.contains(shapely.Point(o.rep)), o


def test_stacked_copies_get_distinct_rep_x() -> None:
    """Ten identical squares in a column: shapely gives them all the same x; we nudge."""
    d = base()
    d["obstacles"] = [{"id": f"s{k}", "points": [[80, 5 + 19 * k], [120, 5 + 19 * k],
                                                  [120, 20 + 19 * k], [80, 20 + 19 * k]]}
                      for k in range(10)]
    for key in ("robot", "cables", "tasks", "scenarios"):
        del d[key]
    env = parse_level(d).environment
    xs = [o.rep[0] for o in env.obstacles]
    assert len(set(xs)) == 10
    assert all(o.polygon.contains(shapely.Point(o.rep)) for o in env.obstacles)
    assert parse_level(d).environment == env  # deterministic


ROUND_TRIP = {
    "design-example": base(),
    "touching": touching_pair(),
    "waypoints": {**base(), "scenarios": [
        {"name": "up-and-over", "probability": 0.25, "moves": {"a": [[0, -40], [-50, -40]], "b": [[10, 0]]}},
        {"name": "stay", "probability": 0.75, "moves": {}},
    ]},
    "minimal": {"format": 1, "name": "m", "bounds": [3.5, 2], "obstacles": [],
                "anchors": [[0, 1.25], [3.5, 0.5]]},
}


@pytest.mark.parametrize("name", list(ROUND_TRIP))
def test_save_load_round_trip(name: str, tmp_path: Any) -> None:
    level = parse_level(copy.deepcopy(ROUND_TRIP[name]))
    path = save_level(level, tmp_path / f"{name}.json")
    again = load_level(path)
    assert again == level
    assert parse_level(level.to_dict()) == level
    assert json.loads(path.read_text())["name"] == level.name


@given(grid_levels())
def test_random_levels_round_trip(d: Data) -> None:
    level = parse_level(d)
    assert parse_level(json.loads(json.dumps(level.to_dict()))) == level


# -- scenarios: motion semantics and the sweep check (§IV-C) -------------------------------------

def test_offsets_follow_waypoints_at_j_over_k() -> None:
    s = Scenario("s", 1.0, {"a": ((10.0, 0.0), (10.0, 10.0)), "b": ((-3.0, 6.0),),
                            "c": ((3.0, 0.0), (6.0, 0.0), (0.0, 0.0))})
    assert s.breakpoints() == [0.0, 1 / 3, 0.5, 2 / 3, 1.0]
    assert s.offsets_at(0) == {"a": (0.0, 0.0), "b": (0.0, 0.0), "c": (0.0, 0.0)}
    assert s.offsets_at(0.25) == {"a": (5.0, 0.0), "b": (-0.75, 1.5), "c": pytest.approx((2.25, 0.0))}
    assert s.offsets_at(0.5)["a"] == (10.0, 0.0)
    assert s.offsets_at(1 / 3)["c"] == (3.0, 0.0)
    assert s.offsets_at(2 / 3)["c"] == (6.0, 0.0)
    assert s.offsets_at(1.0) == {"a": (10.0, 10.0), "b": (-3.0, 6.0), "c": (0.0, 0.0)}
    assert s.offsets_at(1.5) == s.offsets_at(1.0) and s.offsets_at(-1) == s.offsets_at(0)
    assert s.final_offsets() == s.offsets_at(1.0)
    moved = s.environment_at(parse_level(base()).environment, 1.0)
    assert moved.obstacle("a").rep == (110.0, 110.0)


@given(st.lists(st.lists(st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=1, max_size=4),
                min_size=1, max_size=3),
       st.floats(0, 1))
def test_offsets_are_linear_between_breakpoints(paths: list[list[tuple[int, int]]], u: float) -> None:
    s = Scenario("s", 1.0, {f"o{i}": tuple((float(x), float(y)) for x, y in p) for i, p in enumerate(paths)})
    times = s.breakpoints()
    for t0, t1 in zip(times, times[1:]):
        a, b, m = s.offsets_at(t0), s.offsets_at(t1), s.offsets_at(t0 + u * (t1 - t0))
        for k in m:
            assert m[k] == pytest.approx((a[k][0] + u * (b[k][0] - a[k][0]), a[k][1] + u * (b[k][1] - a[k][1])),
                                         abs=1e-9)
    for k, p in s.moves.items():
        assert all(s.offsets_at(j / len(p))[k] == p[j - 1] for j in range(1, len(p) + 1))


def wall_level(moves: dict[str, list[list[float]]]) -> Data:
    """A small square ``a`` left of a thin wall ``w`` (0 <= y <= 100)."""
    return {"format": 1, "name": "wall", "bounds": [200, 200],
            "obstacles": [{"id": "a", "points": [[10, 10], [20, 10], [20, 20], [10, 20]]},
                          {"id": "w", "points": [[50, 0], [52, 0], [52, 100], [50, 100]]}],
            "anchors": [[0, 200], [200, 200]],
            "scenarios": [{"name": "go", "probability": 1, "moves": moves}]}


def test_sweep_through_another_obstacle_is_rejected() -> None:
    """Start and end are both fine; the straight motion passes through the wall."""
    for end in ([[60, 0]], [[0, 0], [60, 0]]):
        d = wall_level({"a": end})
        with pytest.raises(InvalidLevelError) as info:
            parse_level(d)
        assert info.value.field == "scenarios[0] (go).moves"
        assert "obstacles a and w collide during the motion" in info.value.reason
        t_hit = 0.5 if len(end) == 1 else 0.75  # a's right edge reaches x = 50 after 30 of 60
        assert f"around t = {t_hit:.3g}" in info.value.reason
    parse_level(wall_level({"a": [[0, 0]]}))  # staying put is fine


def test_waypoints_around_the_wall_are_accepted() -> None:
    level = parse_level(wall_level({"a": [[0, 100], [60, 100], [60, 0]]}))
    assert level.scenarios[0].breakpoints() == [0.0, 1 / 3, 2 / 3, 1.0]


def test_both_moving_into_each_other_is_rejected() -> None:
    """The wall moves left while a moves right: only the relative motion crosses."""
    d = wall_level({"a": [[60, 0]], "w": [[-40, 0]]})
    env = parse_level({**d, "scenarios": []}).environment.moved({"a": (60, 0), "w": (-40, 0)})
    assert not env.obstacle("a").polygon.intersects(env.obstacle("w").polygon)  # both ends fine
    with pytest.raises(InvalidLevelError, match="obstacles a and w collide"):
        parse_level(d)


def test_sliding_along_an_edge_is_allowed() -> None:
    d = wall_level({"a": [[30, 0], [30, 100], [30, 150]]})  # right edge on x = 50, slides up the wall
    assert parse_level(d).scenarios[0].moves["a"][1] == (30.0, 100.0)


def test_corner_grazing_a_corner_is_allowed_but_not_cutting_it() -> None:
    """a's bottom-right corner (20, 10) passes exactly over the wall's top-left corner (50, 100)."""
    assert parse_level(wall_level({"a": [[60, 180]]})).scenarios[0].moves["a"] == ((60.0, 180.0),)
    with pytest.raises(InvalidLevelError, match=r"collide during the motion, around t = 0\.5 "):
        parse_level(wall_level({"a": [[60, 170]]}))  # reaches x = 50 at y = 95 < 100: hits the side


def _sampled_overlap(level_data: Data, samples: int = 400) -> bool:
    """Oracle: dense sampling of t, overlap area of every pair at each sample (shapely, vectorised)."""
    env = parse_level({**level_data, "scenarios": []}).environment
    raw = level_data["scenarios"][0]
    s = Scenario("s", 1.0, {k: tuple((float(x), float(y)) for x, y in v) for k, v in raw["moves"].items()})
    offsets = [s.offsets_at(n / samples) for n in range(samples + 1)]
    shapes = []
    for o in env.obstacles:
        d = np.array([off.get(o.id, (0.0, 0.0)) for off in offsets])[:, None, :]
        shapes.append(shapely.polygons(np.array(o.points)[None, :, :] + d))
    for i in range(len(shapes)):
        for j in range(i):
            if (shapely.area(shapely.intersection(shapes[i], shapes[j])) > 1e-6).any():
                return True
    return False


@given(st.lists(st.tuples(st.integers(-40, 140), st.integers(-10, 120)), min_size=1, max_size=3),
       st.lists(st.tuples(st.integers(-40, 40), st.integers(-20, 20)), min_size=0, max_size=2))
def test_motion_check_agrees_with_time_sampling(a_path: list[tuple[int, int]],
                                                w_path: list[tuple[int, int]]) -> None:
    moves = {"a": [list(p) for p in a_path]}
    if w_path:
        moves["w"] = [list(p) for p in w_path]
    d = wall_level(moves)
    try:
        parse_level(d)
        accepted = True
    except InvalidLevelError as exc:
        if "outside the bounds" in exc.reason:
            return
        accepted = False
    if accepted:
        assert not _sampled_overlap(d)
    else:
        # a real collision lasts long enough (speeds <= ~300 per unit t, overlaps > 1e-6 area)
        # for 2000 samples to see it
        assert _sampled_overlap(d, samples=2000), moves


# -- files ----------------------------------------------------------------------------------------

def test_missing_file() -> None:
    with pytest.raises(InvalidLevelError, match="no level file or built-in level named 'nope-not-here'"):
        load_level("nope-not-here")


def test_bad_json_gives_line_and_column(tmp_path: Any) -> None:
    p = tmp_path / "broken.json"
    p.write_text('{\n  "format": 1,\n  "name": "x"\n  "bounds": [1, 1]\n}\n')
    with pytest.raises(InvalidLevelError, match=r"broken.json is not valid JSON: line 4, column 3: Expecting ','"):
        load_level(p)


def test_duplicate_key_in_file(tmp_path: Any) -> None:
    p = tmp_path / "dup.json"
    p.write_text('{"format": 1, "name": "x", "name": "y"}')
    with pytest.raises(InvalidLevelError, match="dup.json: the key 'name' appears twice"):
        load_level(p)


def test_nan_and_array_in_file(tmp_path: Any) -> None:
    p = tmp_path / "nan.json"
    p.write_text(json.dumps(base()).replace('"bounds": [200, 200]', '"bounds": [NaN, 200]'))
    with pytest.raises(InvalidLevelError, match=r"^bounds\[0\]: must be a finite number, got nan \(in nan.json\)"):
        load_level(p)
    p.write_text("[1, 2]")
    with pytest.raises(InvalidLevelError, match="must be a JSON object"):
        load_level(p)
    p.write_bytes(b"\xff\xfe{")
    with pytest.raises(InvalidLevelError, match="cannot read"):
        load_level(p)


def test_builtin_names_resolve(tmp_path: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(level_mod, "LEVELS_DIR", tmp_path)
    save_level(parse_level(base()), tmp_path / "demo-two.json")
    assert load_level("demo-two") == load_level("demo-two.json") == parse_level(base())
    assert [p.name for p in builtin_levels()] == ["demo-two.json"]
    with pytest.raises(InvalidLevelError, match=r"built-in levels: demo-two\)"):
        load_level("demo-three")


@pytest.mark.parametrize("path", builtin_levels(), ids=lambda p: p.stem)
def test_shipped_levels_load(path: Any) -> None:
    level = load_level(path)
    assert level.name and isinstance(level, Level)


# -- never a traceback ------------------------------------------------------------------------------

JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-300, 300) | st.floats(allow_nan=True) | st.text(max_size=4),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=3), inner, max_size=3),
    max_leaves=6,
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


@given(st.data(), JSON_VALUES)
def test_any_corruption_raises_invalid_level_or_loads(data: st.DataObject, junk: Any) -> None:
    d = base()
    path = data.draw(st.sampled_from(_paths(d)[1:]))
    node: Any = d
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = junk
    try:
        level = parse_level(d)
    except CablebotError as exc:
        assert isinstance(exc, InvalidLevelError) and str(exc)
    else:
        assert parse_level(level.to_dict()) == level


def test_python_tuples_are_accepted_like_lists() -> None:
    d = base()
    d["bounds"] = (200, 200)
    d["anchors"] = tuple(tuple(a) for a in d["anchors"])
    d["obstacles"][0]["points"] = tuple(tuple(p) for p in d["obstacles"][0]["points"])
    assert parse_level(d) == parse_level(base())
