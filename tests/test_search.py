"""The h-augmented search (§II-D) against independent oracles on random environments."""

import itertools
import math

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.errors import NoPathError
from cablebot.core.freegroup import Word
from cablebot.core.geometry import polyline_length
from cablebot.core.search import SearchStats, shortest_in_class, shortest_path, successive_classes
from cablebot.core.visibility import VisibilityGraph
from tests.oracles import crossing_word, locally_taut, naive_shortest_length, path_valid, segment_free
from tests.scenes import random_environment


def free_point(env, rng_x, rng_y):
    p = (float(rng_x % int(env.width)), float(rng_y % int(env.height)))
    return p if env.why_not_free(p) is None else None


scenes = st.tuples(st.integers(1, 6), st.integers(0, 10**6), st.floats(0, 1))
coords = st.tuples(st.integers(0, 10**6), st.integers(0, 10**6), st.integers(0, 10**6), st.integers(0, 10**6))


def make(scene, c):
    """A random scene, two distinct free points in it, and its visibility graph."""
    n, seed, concave = scene
    env = random_environment(n, seed, size=120, concave=concave)
    s, t = free_point(env, c[0], c[1]), free_point(env, c[2], c[3])
    assume(s is not None and t is not None and s != t)
    return env, s, t, VisibilityGraph(env)


@given(scenes, coords)
def test_successive_classes_are_valid_taut_labelled_distinct_and_ordered(scene, c):
    env, s, t, g = make(scene, c)
    paths = list(itertools.islice(successive_classes(g, s, t), 8))
    assert len(paths) == 8 or not env.obstacles
    words = [p.word for p in paths]
    assert len(set(words)) == len(words)
    lengths = [p.length for p in paths]
    assert lengths == sorted(lengths)
    for p in paths:
        assert p.points[0] == s and p.points[-1] == t
        assert math.isclose(polyline_length(p.points), p.length, rel_tol=1e-12)
        assert path_valid(env, p.points)
        assert locally_taut(env, p.points)
        assert p.word == Word(crossing_word(env, p.points))
    assert len(g) == g.n_fixed  # query points were removed again


@given(scenes, coords)
def test_first_class_is_the_plain_shortest_path(scene, c):
    env, s, t, g = make(scene, c)
    first = next(successive_classes(g, s, t))
    oracle = naive_shortest_length(env, s, t)
    assert math.isclose(first.length, oracle, rel_tol=1e-9)
    plain = shortest_path(g, s, t)
    assert math.isclose(plain.length, oracle, rel_tol=1e-9)
    assert path_valid(env, plain.points)


@given(scenes, coords, st.integers(0, 7))
def test_shortest_in_class_finds_each_enumerated_class(scene, c, k):
    env, s, t, g = make(scene, c)
    target = list(itertools.islice(successive_classes(g, s, t), k + 1))[-1]
    found = shortest_in_class(g, s, t, target.word)
    assert found.word == target.word
    assert math.isclose(found.length, target.length, rel_tol=1e-12)


@given(st.integers(0, 10**6))
def test_pruning_is_exact(seed):
    env = random_environment(4, seed, size=100)
    g = VisibilityGraph(env, [(0, 0), (100, 100)])
    a = [(p.word, round(p.length, 9)) for p in itertools.islice(successive_classes(g, (0, 0), (100, 100)), 12)]
    plain = successive_classes(g, (0, 0), (100, 100), taut=False)
    b = [(p.word, round(p.length, 9)) for p in itertools.islice(plain, 12)]
    assert sorted(a, key=lambda x: (x[1], str(x[0]))) == sorted(b, key=lambda x: (x[1], str(x[0])))


def test_pruning_examines_fewer_transitions():
    env = random_environment(10, 3, size=200)
    g = VisibilityGraph(env, [(0, 0), (200, 200)])
    counts = {}
    for taut in (True, False):
        st_ = SearchStats()
        list(itertools.islice(successive_classes(g, (0, 0), (200, 200), taut=taut, stats=st_), 15))
        counts[taut] = st_
    assert counts[True].scanned < counts[False].scanned
    assert counts[True].expanded <= counts[False].expanded


def test_limit_stops_the_generator():
    env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    g = VisibilityGraph(env)
    got = [(str(p.word), round(p.length, 3)) for p in successive_classes(g, (0, 5), (10, 5), limit=20)]
    assert got == [("(empty)", 10.246), ("a^-1", 10.246), ("a", 18.246), ("a^-1 a^-1", 18.246)]


# ---------------------------------------------------------------- degenerate cases

def square(id_, x, y, w, h=None, rep=None):
    h = w if h is None else h
    pts = [(x, y), (x + w, y), (x + w, y + h), (x, y + h)]
    return Obstacle.make(id_, pts, rep or (x + w / 2, y + h / 2))


def test_vertex_exactly_on_another_rays_line():
    # b's corners at x = 50, the x of a's representative point
    env = Environment(100, 100, (square("a", 40, 20, 20, rep=(50, 30)), square("b", 50, 60, 20)))
    g = VisibilityGraph(env)
    for p in itertools.islice(successive_classes(g, (10, 90), (90, 90)), 6):
        assert p.word == Word(crossing_word(env, p.points))
        assert path_valid(env, p.points)


def test_collinear_corners():
    # three squares whose bottom corners lie on y = 40: the straight line along them is free
    env = Environment(100, 100, tuple(square(c, x, 40, 10) for c, x in zip("abc", (20, 45, 70))))
    g = VisibilityGraph(env)
    assert g.visible((20, 40), (80, 40))
    p = shortest_path(g, (0, 40), (100, 40))
    assert math.isclose(p.length, 100.0)
    assert path_valid(env, p.points)
    assert math.isclose(next(successive_classes(g, (0, 40), (100, 40))).length, 100.0)


def test_start_and_goal_on_obstacle_edges():
    env = Environment(100, 100, (square("a", 40, 40, 20),))
    g = VisibilityGraph(env)
    s, t = (40.0, 50.0), (60.0, 50.0)  # midpoints of the left and right edges
    paths = list(itertools.islice(successive_classes(g, s, t), 4))
    assert [round(p.length, 9) for p in paths[:2]] == [40.0, 40.0]
    for p in paths:
        assert path_valid(env, p.points) and p.word == Word(crossing_word(env, p.points))
    assert not g.visible(s, t)


def test_anchors_at_the_rectangle_corners():
    env = Environment(100, 100, (square("a", 40, 40, 20),))
    anchors = [(0, 0), (0, 100), (100, 100), (100, 0)]
    g = VisibilityGraph(env, anchors)
    ids = [g.n_corners + i for i in range(4)]
    p = shortest_in_class(g, ids[0], ids[2], "a^-1")
    assert p.points[0] == (0.0, 0.0) and p.points[-1] == (100.0, 100.0)
    assert math.isclose(p.length, 2 * math.hypot(40, 60))
    q = shortest_in_class(g, ids[1], ids[2], "")  # along the top edge the word is a^-1
    assert q.word == Word() and q.length > 100


def test_obstacles_sharing_an_edge_are_one_block():
    env = Environment(100, 100, (square("a", 30, 20, 20, 60), square("b", 50, 20, 20, 60, rep=(61, 50))))
    g = VisibilityGraph(env)
    assert not g.visible((40, 50), (60, 50))
    assert not g.visible((50, 20), (50, 80))  # along the shared edge: inside the union
    p = shortest_path(g, (50, 5), (50, 95))
    oracle = naive_shortest_length(env, (50, 5), (50, 95))
    assert math.isclose(p.length, oracle) and p.length > 90 + 1
    assert path_valid(env, p.points)
    with pytest.raises(NoPathError, match="inside obstacle"):
        shortest_path(g, (50, 50), (0, 0))  # a point on the shared edge is inside the block


def test_u_shaped_mouth_is_exact():
    # a U whose mouth corners are nearly collinear with the start: extremitypathfinder got this 1 % long
    u = Obstacle.make("u", [(40, 40), (60, 40), (60, 70), (57, 70), (57, 43), (43, 43), (43, 70), (40, 70)], (50, 41))
    env = Environment(100, 100, (u,))
    g = VisibilityGraph(env)
    assert g.visible((60, 70), (40, 70)) and g.visible((57, 70), (43, 70))  # the pocket is bridged
    for a, b in [((57, 43), (43, 70)), ((57, 43), (30, 50)), ((60, 70), (40, 40)), ((50, 60), (50, 30))]:
        assert g.visible(a, b) == segment_free(env, a, b)
    corner_pairs = {(g.points[v], g.points[w]) for v, adj in enumerate(g.adjacency) for w, _, _ in adj}
    assert ((57.0, 70.0), (43.0, 70.0)) in corner_pairs
    for s, t in [((50, 60), (50, 95)), ((41.5, 80), (58.5, 99)), ((50, 44), (0, 100))]:
        assert math.isclose(shortest_path(g, s, t).length, naive_shortest_length(env, s, t), rel_tol=1e-12)


def test_start_inside_an_obstacle_is_an_error():
    env = Environment(100, 100, (square("a", 40, 40, 20),))
    g = VisibilityGraph(env)
    with pytest.raises(NoPathError, match=r"\(50, 50\) is inside obstacle a"):
        next(successive_classes(g, (50, 50), (0, 0)))
    with pytest.raises(NoPathError, match="outside the rectangle"):
        shortest_in_class(g, (0, 0), (150, 0), "")
    assert len(g) == g.n_fixed


def test_disconnected_goal_is_an_error():
    # the goal sits in a pocket closed by two touching obstacles
    box = Environment(100, 100, (
        square("a", 10, 10, 80, 5), square("b", 10, 85, 80, 5, rep=(51, 87)),
        square("c", 10, 15, 5, 70, rep=(12, 50)), square("d", 85, 15, 5, 70, rep=(87, 50)),
    ))
    g = VisibilityGraph(box)
    with pytest.raises(NoPathError, match="not connected"):
        shortest_path(g, (50, 50), (5, 5))
    with pytest.raises(NoPathError, match="not connected"):
        next(successive_classes(g, (50, 50), (5, 5)))


@given(scenes, st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 10**6)), min_size=2, max_size=6),
       st.data())
def test_visibility_matches_shapely(scene, picks, data):
    n, seed, concave = scene
    env = random_environment(n, seed, size=60, concave=concave, gap=0 if seed % 3 == 0 else 2)
    g = VisibilityGraph(env)
    corners = [p for o in env.obstacles for p in o.points]
    pts = [data.draw(st.sampled_from(corners)) if a % 2 and corners else (float(a % 61), float(b % 61))
           for a, b in picks]
    pts = [p for p in pts if env.why_not_free(p) is None]
    for a, b in itertools.combinations(pts, 2):
        if a != b:
            assert g.visible(a, b) == segment_free(env, a, b), (a, b)


@settings(max_examples=25)
@given(st.integers(0, 10**6), st.integers(1, 4))
def test_simple_search_keeps_exactly_the_untangled_classes(seed, n):
    from cablebot.core.boundary import self_tangles

    env = random_environment(n, seed, size=100)
    g = VisibilityGraph(env, [(0, 0), (100, 0)])
    limit = 220.0
    every = [p for p in successive_classes(g, (0, 0), (100, 0), limit=limit) if not self_tangles(p.points)]
    simple = list(successive_classes(g, (0, 0), (100, 0), limit=limit, simple=True))
    key = lambda p: (round(p.length, 9), str(p.word))  # noqa: E731
    assert sorted(map(key, simple)) == sorted(map(key, every))
    assert all(not self_tangles(p.points) for p in simple)


_SEALED_CLASS = """
from cablebot.core.environment import Environment, Obstacle
from cablebot.core.search import ClassNotRealizedError, shortest_in_class
from cablebot.core.visibility import VisibilityGraph
obs = [("a", [(20, 115), (55, 115), (55, 140), (20, 140)], (37.5, 127.5)),
       ("b", [(65, 100), (125, 100), (125, 135), (85, 135), (85, 110), (65, 110)], (105, 122.5)),
       ("g", [(95, 10), (160, 10), (160, 20), (95, 20)], (127.5, 15)),
       ("c", [(111.5, 32.5), (126, 32.5), (126, 47), (111.5, 47)], (118.75, 39.75)),
       ("d", [(55, 140), (73.5, 140), (64.5, 157)], (64.375, 148.5))]
env = Environment(200, 200, tuple(Obstacle.make(i, p, r) for i, p, r in obs))
g = VisibilityGraph(env, [(0.0, 200.0)])
try:
    shortest_in_class(g, (60.0, 60.0), (0.0, 200.0), "a")
except ClassNotRealizedError as exc:
    print("ERROR", exc)
"""


def test_a_class_sealed_off_by_a_touching_obstacle_ends_with_an_error() -> None:
    """Regression (found by test_random_drops_...): triangle d touches a's corner (55, 140), so
    no path from the robot to the top-left anchor crosses only a's ray; the A* over ever longer
    words ran forever.  Now the folded graph says at once that the class has no path."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", _SEALED_CLASS], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("ERROR no path has the word a: it passes between obstacles that touch"), out.stdout
