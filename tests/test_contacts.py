"""Contacts are solid (docs/design.md §3): no path, cable or workspace side passes between touching solids.

Checked against the peers' own test environments (extremitypathfinder's grid, polygon and
"separated" environments, ported as data below) and against a shapely oracle that knows nothing
of contacts: every obstacle grown by 1e-6 closes every zero-width gap.
"""

from __future__ import annotations

import itertools
import json
import math
import random
import subprocess
import sys

import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.errors import InvalidLevelError, NoPathError
from cablebot.core.freegroup import Word
from cablebot.core.level import parse_level
from cablebot.core.search import shortest_path, successive_classes
from cablebot.core.visibility import VisibilityGraph
from tests.oracles import crossing_word, path_valid, sealed_shortest_length, segment_free
from tests.scenes import touching_environment


def square(oid: str, x0: float, y0: float, x1: float, y1: float, rep: tuple[float, float] | None = None):
    rep = rep or ((x0 + x1) / 2, (y0 + y1) / 2)
    return Obstacle.make(oid, [(x0, y0), (x1, y0), (x1, y1), (x0, y1)], rep)


FLOOR = Environment(200, 200, (square("a", 80, 0, 120, 40),))
CORNERS = Environment(200, 200, (square("a", 50, 50, 100, 100), square("b", 100, 100, 150, 150)))


def test_floor_square_path_goes_over_it() -> None:
    g = VisibilityGraph(FLOOR)
    paths = list(itertools.islice(successive_classes(g, (10, 5), (190, 5)), 3))
    assert len(paths) == 1  # the square and the floor are one solid: only the way over it
    (p,) = paths
    assert p.points == ((10, 5), (80, 40), (120, 40), (190, 5))
    assert p.word == Word.parse("a^-1")
    assert not g.visible((80, 0), (120, 0)) and not g.visible((70, 0), (130, 0))
    assert g.visible((0, 0), (80, 0))  # along the free floor: touching a wall is fine


def test_floor_square_on_the_command_line(tmp_path) -> None:
    level = {"format": 1, "name": "floor", "bounds": [200, 200],
             "obstacles": [{"id": "a", "points": [[80, 0], [120, 0], [120, 40], [80, 40]]}],
             "anchors": [[0, 0], [0, 200], [200, 200], [200, 0]]}
    f = tmp_path / "floor.json"
    f.write_text(json.dumps(level))
    out = subprocess.run([sys.executable, "-m", "cablebot.sandbox.cli", "path", str(f), "--start", "10,5",
                          "--goal", "190,5", "--classes", "3", "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    paths = json.loads(out.stdout)["paths"]
    assert [p["word"] for p in paths] == ["a^-1"]
    assert all(y > 0 for p in paths for _, y in p["points"][1:-1])


def test_workspace_sides_never_run_under_a_wall_standing_square() -> None:
    from cablebot.core.workspace import valid_boundaries

    spaces = valid_boundaries(FLOOR, [(0, 0), (0, 200), (200, 200), (200, 0)], 1200)
    assert spaces
    for w in spaces:
        assert FLOOR.solid.intersection(w.polygon).area < 1e-9
        for side in w.paths:
            assert path_valid(FLOOR, side.points), side.points


def test_corner_to_corner_squares_block_the_diagonal() -> None:
    g = VisibilityGraph(CORNERS)
    assert not g.visible((60, 140), (140, 60))  # straight through the shared corner
    assert not g.visible((0, 100), (200, 100)) and not g.visible((100, 0), (100, 200))
    assert g.visible((60, 140), (100, 150))
    p = shortest_path(g, (60, 140), (140, 60))
    assert (100, 100) not in p.points and path_valid(CORNERS, p.points)
    assert math.isclose(p.length, sealed_shortest_length(CORNERS, (60, 140), (140, 60)), abs_tol=1e-3)
    assert CORNERS.why_not_free((100, 100)) == "on the contact of obstacle a and obstacle b"


def test_each_obstacle_keeps_its_ray_and_letter_along_a_contact() -> None:
    """b stands on a; a's ray runs up through b and along nothing free: words still add up."""
    env = Environment(200, 200, (square("a", 60, 60, 140, 100, rep=(90, 80)),
                                 square("b", 80, 100, 120, 140, rep=(110, 120))))
    g = VisibilityGraph(env)
    for p in itertools.islice(successive_classes(g, (20, 120), (180, 120)), 4):
        assert p.word == Word(crossing_word(env, p.points))
        assert path_valid(env, p.points)
    over = next(iter(successive_classes(g, (20, 120), (180, 120))))
    assert {n for n, _ in over.word.letters} == {"a", "b"}  # over the block: both letters


# -- the peers' cases (extremitypathfinder tests/test_cases.py, ported as data) -----------------

# Grid world 19 x 10; blocked cells (x, y) are the squares [x, x+1] x [y, y+1].
GRID_CELLS = [(0, 1), (1, 1), (2, 1), (3, 1), (17, 9), (17, 8), (17, 7), (17, 5), (17, 4), (17, 3),
              (17, 2), (17, 1), (17, 0), (5, 5), (5, 6), (6, 6), (6, 7), (7, 7), (7, 5)]
GRID_CASES = [  # ((start, goal), length): each is also checked reversed, as the peers do
    (((15, 5), (15, 6)), 1.0), (((15, 5), (16, 6)), math.sqrt(2)), (((15, 0), (15, 6)), 6.0),
    (((17, 5), (16, 5)), 1.0), (((7, 8), (7, 9)), 1.0), (((4, 2), (4, 3)), 1.0),
    (((6, 8), (6, 9)), 1.0), (((4, 2), (4, 1)), 1.0), (((5, 5), (5, 7)), 2.0),
    (((6, 8), (5, 7)), math.sqrt(2)), (((4, 1), (5, 7)), math.sqrt(37)), (((4, 2), (5, 7)), math.sqrt(26)),
    (((2, 2), (5, 7)), math.sqrt(34)), (((10, 3), (17, 6)), math.sqrt(58)), (((10, 3), (8, 8)), math.sqrt(29)),
    (((10, 3), (8, 5)), math.sqrt(8)), (((5, 1), (3, 3)), math.sqrt(8)), (((8, 4), (8, 8)), 4.0),
    (((8, 4), (8, 9)), 5.0), (((0.5, 6), (18.5, 0.5)), 23.18783787537749),
    (((0.5, 6), (9, 5.5)), 8.727806217396338), (((0.5, 6), (18.5, 9)), 19.869364068640845),
    (((0.5, 0.5), (0.5, 2.5)), 8.071067811865476), (((16.5, 0.5), (18.5, 0.5)), 12.045361017187261),
    (((16.5, 9.5), (18.5, 9.5)), 6.0990195135927845),
]
# The peers let a path through the corner (7, 6) where cells (6, 6) and (7, 5) touch ("paths
# through these vertices are theoretically possible"); docs/design.md §3 closes that contact, so these
# three of their cases get the way around instead (checked against the grown-obstacle oracle).
GRID_CORNER_CASES = [((6.5, 5.5), (7.5, 6.5)), ((6.9, 4), (7, 9)), ((6.5, 4), (7, 9))]
GRID_INVALID = [(-1, 5.0), (20, 5.0), (1, -5.0), (1, 11.0), (17.5, 5.0), (1, 1.5), (6.5, 6.5)]


def grid_env() -> Environment:
    obs = tuple(square(f"c{i}", x, y, x + 1, y + 1, rep=(x + 0.5 + i / 100, y + 0.5))
                for i, (x, y) in enumerate(GRID_CELLS))
    return Environment(19, 10, obs)


@pytest.fixture(scope="module")
def grid() -> VisibilityGraph:
    return VisibilityGraph(grid_env())


@pytest.mark.parametrize(("ends", "length"), GRID_CASES)
def test_peer_grid_environment(grid: VisibilityGraph, ends, length) -> None:
    for s, t in (ends, ends[::-1]):
        p = shortest_path(grid, s, t)
        assert p.length == pytest.approx(length), (s, t, p.points)
        assert path_valid(grid.env, p.points)


@pytest.mark.parametrize("ends", GRID_CORNER_CASES)
def test_peer_grid_corner_contact_is_closed(grid: VisibilityGraph, ends) -> None:
    for s, t in (ends, ends[::-1]):
        p = shortest_path(grid, s, t)
        assert (7, 6) not in p.points and path_valid(grid.env, p.points)
        assert p.length == pytest.approx(sealed_shortest_length(grid.env, s, t), abs=1e-4)


def test_peer_grid_rejects_points_outside_or_inside(grid: VisibilityGraph) -> None:
    for bad in GRID_INVALID:
        for s, t in ((bad, (17, 0.5)), ((17, 0.5), bad)):
            with pytest.raises(NoPathError):
                shortest_path(grid, s, t)


def test_peer_grid_identical_points() -> None:
    """start == goal: the length-0 path (the peers return 0 as well)."""
    p = shortest_path(VisibilityGraph(grid_env()), (15, 5), (15, 5))
    assert p.length == 0 and p.word == Word(())


def test_peer_separated_environment() -> None:
    """A bar from wall to wall splits the room (peers: ``SEPARATED_ENV``, shifted by (5, 5))."""
    env = Environment(10, 10, (square("a", 0, 6, 10, 7),))
    with pytest.raises(NoPathError, match="not connected"):
        shortest_path(VisibilityGraph(env), (5, 5), (5, 9))
    assert len(env.free_regions) == 2


def test_peer_polygon_environment() -> None:
    """Peers' ``POLY_ENV``: the boundary's dent at (9, 5) is a triangle standing on the right wall."""
    env = Environment(10, 10, (Obstacle.make("w", [(10, 0), (10, 10), (9, 5)], (9.8, 5)),
                               Obstacle.make("h", [(3, 7), (5, 9), (4.6, 7), (5, 4)], (4.5, 6.5))))
    g = VisibilityGraph(env)
    cases = [(((9, 4), (9, 6)), 2.0), (((9.1, 4), (9.1, 6)), 2.009975124224178),
             (((4, 4.5), (6, 4.5)), 2.23606797749979), (((4, 8.5), (6, 8.5)), 2.23606797749979)]
    for (s, t), length in cases:
        assert shortest_path(g, s, t).length == pytest.approx(length)
        assert shortest_path(g, t, s).length == pytest.approx(length)


def overlap_env() -> Environment:
    """Peers' ``OVERLAP_POLY_ENV``: the boundary's intrusions become wall-standing obstacles,
    overlapping holes are merged; everything shifted by (-0.5, -0.5) into a 49 x 49 room."""
    boundary = [(9.5, 10.5), (25.5, 10.5), (25.5, 0.5), (49.5, 0.5), (49.5, 49.5), (0.5, 49.5),
                (0.5, 16.5), (9.5, 16.5), (9.5, 45.5), (10.0, 45.5), (10.0, 30.5), (35.5, 30.5),
                (35.5, 14.5), (0.5, 14.5), (0.5, 0.5), (9.5, 0.5)]
    holes = [[(40.5, 4.5), (29.5, 4.5), (29.5, 15.0), (40.5, 15.0)],
             [(45.4, 14.5), (44.6, 14.5), (43.4, 20.5), (46.6, 20.5)],
             [(40, 34), (10.5, 34), (10.5, 40), (40, 40)], [(9, 34), (5, 34), (5, 40), (9, 40)],
             [(31.5, 5.390098048839718), (31.5, 10.909901951439679), (42.5, 13.109901951160282),
              (42.5, 7.590098048560321)]]
    room = shapely.box(0.5, 0.5, 49.5, 49.5)
    parts = list(room.difference(shapely.Polygon(boundary)).geoms)
    parts += list(shapely.unary_union([shapely.Polygon(h) for h in holes]).geoms)
    obstacles = []
    for i, poly in enumerate(parts):
        poly = shapely.affinity.translate(poly, -0.5, -0.5)
        rep = poly.representative_point()
        obstacles.append(Obstacle.make(f"o{i}", list(poly.exterior.coords)[:-1], (rep.x + i * 1e-3, rep.y)))
    return Environment(49, 49, tuple(obstacles))


def test_peer_overlapping_polygon_environment() -> None:
    env = overlap_env()
    g = VisibilityGraph(env)
    cases = [(((1, 1), (5, 20)), 138.23115155299263), (((2, 38), (45, 45)), 46.11017296417249),
             (((2, 38), (45, 2)), 77.99506635830616), (((2, 38), (38, 2)), 79.34355163003127),
             (((2, 38), (28, 2)), 88.55556650808049)]
    for (s, t), length in cases:
        s, t = (s[0] - 0.5, s[1] - 0.5), (t[0] - 0.5, t[1] - 0.5)
        p = shortest_path(g, s, t)
        assert p.length == pytest.approx(length), (s, t, p.points)
        assert shortest_path(g, t, s).length == pytest.approx(length)


# -- loading --------------------------------------------------------------------------------------

def floor_level(**extra):
    d = {"format": 1, "name": "floor", "bounds": [200, 200],
         "obstacles": [{"id": "a", "points": [[80, 0], [120, 0], [120, 40], [80, 40]]}],
         "anchors": [[0, 0], [0, 200], [200, 200], [200, 0]]}
    d.update(extra)
    return d


def test_anchor_on_a_contact_is_refused() -> None:
    with pytest.raises(InvalidLevelError, match=r"^anchors\[1\]: \(100, 0\) is on the contact of obstacle a "
                                                r"and the wall: a cable cannot leave a winch there"):
        parse_level(floor_level(anchors=[[0, 0], [100, 0], [200, 0], [200, 200]]))
    tri = {"id": "t", "points": [[50, 0], [60, 10], [40, 10]]}
    with pytest.raises(InvalidLevelError, match=r"^anchors\[1\]: \(50, 0\) is on the contact of obstacle t"):
        parse_level(floor_level(obstacles=[tri], anchors=[[0, 0], [50, 0], [200, 0], [200, 200]]))
    assert parse_level(floor_level(anchors=[[0, 0], [80, 0], [200, 0], [200, 200]]))  # the square's foot


def test_anchor_in_a_sealed_pocket_is_refused() -> None:
    arch = [{"id": "l", "points": [[60, 0], [70, 0], [70, 50], [60, 50]]},
            {"id": "r", "points": [[130, 0], [140, 0], [140, 50], [130, 50]]},
            {"id": "top", "points": [[70, 50], [130, 50], [150, 70], [50, 70]]}]
    with pytest.raises(InvalidLevelError, match=r"^anchors\[1\]: \(100, 0\) is sealed off from anchors\[0\] "
                                                r"\(0, 0\) by obstacle l and obstacle r and obstacle top and "
                                                r"the wall"):
        parse_level(floor_level(obstacles=arch, anchors=[[0, 0], [100, 0], [200, 0], [200, 200]]))
    ok = floor_level(obstacles=arch, anchors=[[0, 0], [200, 0], [200, 200]])
    assert parse_level(ok)
    with pytest.raises(InvalidLevelError, match=r"^robot: \(100, 20\) is in a pocket sealed off from the anchors"):
        parse_level({**ok, "robot": [100, 20]})
    with pytest.raises(InvalidLevelError, match=r"^tasks\[0\]: \(100, 20\) is in a pocket"):
        parse_level({**ok, "tasks": [[100, 20]]})


def test_cable_through_a_corner_contact_is_refused() -> None:
    d = {"format": 1, "name": "corners", "bounds": [200, 200],
         "obstacles": [{"id": "a", "points": [[50, 50], [100, 50], [100, 100], [50, 100]]},
                       {"id": "b", "points": [[100, 100], [150, 100], [150, 150], [100, 150]]}],
         "anchors": [[0, 200], [200, 0]], "robot": [60, 140],
         "cables": [[[60, 140], [0, 200]], [[60, 140], [140, 60], [200, 0]]]}
    with pytest.raises(InvalidLevelError, match=r"^cables\[1\]: the segment from \(60, 140\) to \(140, 60\) passes"):
        parse_level(d)


# -- random scenes with touching and wall-standing obstacles -------------------------------------

@settings(max_examples=12, deadline=None)
@given(st.integers(0, 10**6), st.integers(2, 7))
def test_shortest_paths_match_the_grown_obstacle_oracle(seed: int, n: int) -> None:
    env = touching_environment(n, seed)
    g = VisibilityGraph(env)
    rng = random.Random(seed)
    grown = shapely.unary_union([o.polygon for o in env.obstacles]).buffer(1e-3)
    pts = [p for p in ((rng.uniform(0, 100), rng.uniform(0, 100)) for _ in range(12))
           if not grown.contains(shapely.Point(p))][:4]
    for s, t in itertools.combinations(pts, 2):
        oracle = sealed_shortest_length(env, s, t)
        try:
            p = shortest_path(g, s, t)
        except NoPathError:
            assert oracle == math.inf, (s, t)
            continue
        assert p.length == pytest.approx(oracle, abs=1e-3), (s, t, p.points)
        assert path_valid(env, p.points)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10**6), st.integers(2, 7))
def test_visibility_matches_the_contact_oracle(seed: int, n: int) -> None:
    env = touching_environment(n, seed)
    g = VisibilityGraph(env)
    rng = random.Random(seed)
    corners = [p for o in env.obstacles for p in o.points]
    pts = [rng.choice(corners) if rng.random() < 0.6 else (float(rng.randint(0, 100)), float(rng.randint(0, 100)))
           for _ in range(10)]
    for x, y in sorted(env.pinches)[:3]:  # lines through the pinches, in every direction
        pts += [(x + dx, y + dy) for dx, dy in ((3, 3), (-3, -3), (3, -3), (-3, 3), (4, 0), (-4, 0), (0, 4),
                                                (0, -4), (2, -6), (-2, 6))]
    pts = [p for p in pts if env.why_not_free(p) is None]
    for a, b in itertools.combinations(pts, 2):
        if a != b:
            assert g.visible(a, b) == segment_free(env, a, b), (a, b)


@settings(max_examples=6, deadline=None)
@given(st.integers(0, 10**6), st.integers(1, 4))
def test_workspaces_among_touching_obstacles_hold_no_obstacle_and_no_gap(seed: int, n: int) -> None:
    from cablebot.core.workspace import valid_boundaries

    env = touching_environment(n, seed)
    anchors = [(0.0, 0.0), (0.0, 100.0), (100.0, 100.0), (100.0, 0.0)]
    if any(env.why_not_free(a) for a in anchors) or len({env.region_of(a) for a in anchors}) > 1:
        return  # an obstacle seals a corner: such levels are refused at load
    walled = shapely.unary_union([o.polygon for o in env.obstacles])
    for b in valid_boundaries(env, anchors, 460.0):
        assert walled.intersection(b.polygon).area < 1e-6
        assert b.area == pytest.approx(b.polygon.area, abs=1e-6)
        for side in b.paths:
            assert path_valid(env, side.points), side.points
