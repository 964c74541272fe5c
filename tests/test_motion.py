"""Paths inside a workspace (§V-A) and cables while moving (§V-B), against independent oracles.

Oracle: the shortest path inside the workspace polygon, by Dijkstra over a visibility graph of the
polygon's own corners built with shapely ``covers`` tests (no planner code).
"""

from __future__ import annotations

import itertools
import math
import random

import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import LineString

from cablebot.core.boundary import make_boundary
from cablebot.core.environment import Environment, Obstacle
from cablebot.core.errors import CablebotError
from cablebot.core.geometry import polyline_length
from cablebot.core.homotopy import homotopy_word
from cablebot.core.motion import OutsideWorkspaceError, WorkspaceMotion, cable_velocity, sample_motion
from cablebot.core.search import shortest_in_class
from cablebot.core.visibility import VisibilityGraph
from tests.oracles import visibility_distance

ANCHORS = [(0.0, 0.0), (0.0, 200.0), (200.0, 200.0), (200.0, 0.0)]
WORDS = ["a", "a^-1 b^-1 g^-1", "g b g^-1", "g"]  # Table I's current row (issue 3)
TOL = 1e-6


def fig7_env() -> Environment:
    return Environment(200, 200, (
        Obstacle.make("a", [(20, 115), (55, 115), (55, 140), (20, 140)], (35, 125)),
        Obstacle.make("b", [(65, 100), (125, 100), (125, 135), (85, 135), (85, 110), (65, 110)], (105, 125)),
        Obstacle.make("g", [(95, 10), (160, 10), (160, 20), (95, 20)], (125, 15)),
    ))


@pytest.fixture(scope="module")
def fig7():
    env = fig7_env()
    g = VisibilityGraph(env, ANCHORS)
    paths = [shortest_in_class(g, ANCHORS[i], ANCHORS[(i + 1) % 4], w) for i, w in enumerate(WORDS)]
    boundary = make_boundary(paths)
    return env, boundary, WorkspaceMotion(env, boundary.paths, g, polygon=boundary.polygon)


def polygon_shortest(poly, s, t) -> float:
    """Oracle: shortest path from ``s`` to ``t`` inside ``poly`` (corners + shapely covers + Dijkstra)."""
    grown = poly.buffer(1e-7)
    shapely.prepare(grown)
    corners = {(float(x), float(y)) for x, y in shapely.get_coordinates(poly)}
    pts = [tuple(s), tuple(t), *sorted(corners)]
    return visibility_distance(pts, lambda a, b: grown.covers(LineString([a, b])))


def inside_points(motion: WorkspaceMotion, env: Environment, k: int, seed: int) -> list[tuple[float, float]]:
    rng = random.Random(seed)
    out = []
    while len(out) < k:
        p = (round(rng.uniform(0, env.width), 3), round(rng.uniform(0, env.height), 3))
        if motion.contains(p) and env.contains_free(p):
            out.append(p)
    return out


def covered(poly, points) -> bool:
    line = LineString(points) if len(points) > 1 else shapely.Point(points[0])
    return bool(poly.buffer(1e-6).covers(line))


# ---------------------------------------------------------------------------- §V-A


def test_walk_word_is_the_same_both_ways_round(fig7):
    """Proposition 1: the loop's word is empty, so s' -> g' forward and backward agree."""
    env, _, m = fig7
    for s, g in itertools.pairwise(inside_points(m, env, 12, seed=3)):
        a, b = m.alternative_point(s), m.alternative_point(g)
        forward = m.walk_word(a, b)
        backward = m.walk_word(b, a).inverse()
        assert forward == backward


def test_one_walk_round_gives_every_cable_word(fig7, random_workspaces):
    """Fig. 13's single walk from r' past every anchor equals one walk per cable (anchor -> r')."""
    cases = [fig7] + [(env, b, m) for _, env, b, m in random_workspaces]
    for env, _, m in cases:
        pts = inside_points(m, env, 6, seed=8) + [m.anchors[1], m.ring[3]]
        for r in pts:
            assert m.cable_words(r) == [m.cable_word(i, r) for i in range(len(m.anchors))]


def test_points_above_and_below_give_the_same_class(fig7):
    env, _, m = fig7
    for s, g in itertools.pairwise(inside_points(m, env, 12, seed=4)):
        assert m.class_between(s, g) == m.class_between(s, g, below=True)


def test_alternative_point_is_directly_above_on_the_boundary(fig7):
    env, b, m = fig7
    ring = b.polygon.exterior
    for p in inside_points(m, env, 20, seed=5):
        q = m.alternative_point(p).point
        assert q[0] == p[0] and q[1] >= p[1]
        assert ring.distance(shapely.Point(q)) < 1e-9
        # nothing of the boundary strictly between p and q
        if q[1] > p[1] + 1e-6:
            probe = LineString([p, (p[0], q[1] - 1e-6)])
            assert not probe.intersects(ring) or p[1] == q[1]


def test_in_workspace_paths_match_polygon_oracle(fig7):
    env, b, m = fig7
    pts = inside_points(m, env, 16, seed=6)
    for s, g in itertools.combinations(pts[:10], 2):
        p = m.path(s, g)
        assert p.points[0] == s and p.points[-1] == g
        assert covered(b.polygon, p.points)
        assert p.length == pytest.approx(polygon_shortest(b.polygon, s, g), abs=TOL)
        assert homotopy_word(p.points, env) == m.class_between(s, g)


@settings(max_examples=40)
@given(st.tuples(st.integers(0, 200), st.integers(0, 200)), st.tuples(st.integers(0, 200), st.integers(0, 200)))
def test_path_property_against_oracle(fig7, s, g):
    env, b, m = fig7
    s, g = (float(s[0]), float(s[1])), (float(g[0]), float(g[1]))
    if not (m.contains(s) and m.contains(g) and env.contains_free(s) and env.contains_free(g)) or s == g:
        return
    p = m.path(s, g)
    assert covered(b.polygon, p.points)
    assert p.length == pytest.approx(polygon_shortest(b.polygon, s, g), abs=TOL)
    back = m.path(g, s)  # reversal inverts the class and keeps the length
    assert m.class_between(g, s) == m.class_between(s, g).inverse()
    assert back.length == pytest.approx(p.length, abs=1e-9)


def test_points_on_the_boundary_work(fig7):
    env, b, m = fig7
    s, g = (55.0, 130.0), (100.0, 200.0)  # on obstacle a's right side; on the top edge
    p = m.path(s, g)
    assert p.length == pytest.approx(polygon_shortest(b.polygon, s, g), abs=TOL)


def test_start_or_goal_outside_the_workspace_is_a_clear_error(fig7):
    _, _, m = fig7
    with pytest.raises(OutsideWorkspaceError, match=r"goal \(170, 150\) is outside"):
        m.path((100, 60), (170, 150))
    with pytest.raises(OutsideWorkspaceError, match="start"):
        m.path((10, 100), (100, 60))
    assert issubclass(OutsideWorkspaceError, CablebotError)


@pytest.fixture(scope="module")
def random_workspaces():
    """The two largest workspaces of a few random scenes (convex and concave obstacles)."""
    from cablebot.core.workspace import valid_boundaries
    from tests.scenes import random_environment

    out = []
    for seed in range(4):
        env = random_environment(3, seed, concave=0.5)
        s = env.width
        anchors = [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]
        g = VisibilityGraph(env, anchors)
        for b in valid_boundaries(env, anchors, 4.6 * s, graph=g)[:2]:
            out.append((seed, env, b, WorkspaceMotion(env, b.paths, g, polygon=b.polygon)))
    return out


def test_random_scenes_paths_and_cables_match_oracle(random_workspaces):
    for seed, env, b, m in random_workspaces:
        pts = inside_points(m, env, 6, seed=seed)
        for s, g in itertools.pairwise(pts):
            p = m.path(s, g)
            assert covered(b.polygon, p.points), (seed, s, g)
            assert p.length == pytest.approx(polygon_shortest(b.polygon, s, g), abs=TOL), (seed, s, g)
        for r in pts[:2]:
            for c in m.cables_at(r):
                anchor = m.anchors[c.anchor]
                assert c.length == pytest.approx(polygon_shortest(b.polygon, anchor, r), abs=TOL), (seed, r)


# ---------------------------------------------------------------------------- §V-B


def test_sample_motion_moves_at_constant_speed():
    pts = [(0.0, 0.0), (30.0, 0.0), (30.0, 40.0)]
    samples = sample_motion(pts, 7.0, 0.5)
    times = [t for t, _, _ in samples]
    assert times == sorted(times) and times[-1] == pytest.approx(70 / 7.0)
    for (t0, p0, _), (t1, p1, _) in itertools.pairwise(samples[:-1]):
        if not (p0[0] < 30 <= p1[0] or p0[1] < 0 < p1[1]):
            assert math.dist(p0, p1) == pytest.approx(7.0 * (t1 - t0))
    assert samples[-1][1] == (30.0, 40.0) and samples[-1][2] == (0.0, 0.0)
    assert all(math.hypot(*v) == pytest.approx(7.0) for _, _, v in samples[:-1])
    with pytest.raises(CablebotError, match="positive"):
        sample_motion(pts, 0.0, 0.1)


def test_cable_velocity_formula():
    # moving straight at the control point reels in at full speed; sideways not at all
    assert cable_velocity((0, 0), (10, 0), (3, 0)) == pytest.approx(3)
    assert cable_velocity((0, 0), (10, 0), (0, 3)) == pytest.approx(0)
    assert cable_velocity((0, 0), (0, -5), (0, 2)) == pytest.approx(-2)


def test_cables_are_shortest_in_workspace_and_well_formed(fig7):
    env, b, m = fig7
    for r in inside_points(m, env, 12, seed=7):
        for c in m.cables_at(r, (1.0, 0.5)):
            anchor = ANCHORS[c.anchor]
            assert c.points[0] == r and c.points[-1] == anchor
            assert c.control_point == c.points[1]
            assert c.length == pytest.approx(polyline_length(c.points), abs=1e-9)
            assert covered(b.polygon, c.points)
            assert c.length == pytest.approx(polygon_shortest(b.polygon, anchor, r), abs=TOL)
            assert homotopy_word(c.points, env) == c.word  # robot -> anchor, like the points
            if len(c.points) > 2:  # the bend nearest the robot is an obstacle corner
                assert any(c.control_point in o.points for o in env.obstacles)


def _position(points, s):
    for a, b in itertools.pairwise(points):
        d = math.dist(a, b)
        if s <= d:
            u = s / d
            return (a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]))
        s -= d
    return points[-1]


def test_numerical_derivative_of_length_matches_velocity(fig7):
    """Central differences with h = 1e-4 s at speed 1 agree with -velocity to 1e-7 (measured: 4e-10).

    Samples within 1e-3 s of a bend of the robot's path (the velocity jumps there) or with the
    robot within 1 unit of a control point (the length's curvature ~ 1/distance) are skipped.
    """
    env, _, m = fig7
    speed, h = 1.0, 1e-4
    route = [(100.0, 60.0), (30.0, 40.0), (60.0, 90.0), (40.0, 170.0), (120.0, 185.0), (100.0, 60.0)]
    path = [route[0]]
    for s, g in itertools.pairwise(route):
        path.extend(m.path(s, g).points[1:])
    bends = [0.0]
    for a, b in itertools.pairwise(path):
        bends.append(bends[-1] + math.dist(a, b))
    checked = 0
    for t, r, v in sample_motion(path, speed, 7.0):
        s = t * speed
        if min(abs(s - x) for x in bends) < 1e-3 or s + h * speed > bends[-1]:
            continue
        states = m.cables_at(r, v)
        before = m.cables_at(_position(path, s - h * speed))
        after = m.cables_at(_position(path, s + h * speed))
        for c, c0, c1 in zip(states, before, after, strict=True):
            if math.dist(r, c.control_point) < 1.0:
                continue
            rate = (c1.length - c0.length) / (2 * h)
            assert rate == pytest.approx(-c.velocity, abs=1e-7)
            assert rate == pytest.approx(c.length_rate, abs=1e-7)
            checked += 1
    assert checked > 100


def test_samples_carry_every_cable(fig7):
    _, _, m = fig7
    path = m.path((100.0, 60.0), (60.0, 170.0)).points
    samples = m.samples(path, 40.0, 0.1)
    assert samples[0].robot == path[0] and samples[-1].robot == path[-1]
    assert all(len(s.cables) == 4 for s in samples)
    assert [s.t for s in samples] == sorted(s.t for s in samples)


def test_robot_on_boundary_corners_and_edges(fig7):
    """The robot at the workspace's own corners (obstacle corners) and on its edges."""
    env, b, m = fig7
    spots = [p for p in m.ring if p not in ANCHORS]
    spots += [((p[0] + q[0]) / 2, (p[1] + q[1]) / 2) for p, q in itertools.pairwise(m.ring)]
    for r in spots:
        for fast in (False, True):
            for c in m.cables_at(r, fast=fast):
                anchor = ANCHORS[c.anchor]
                assert c.length == pytest.approx(polygon_shortest(b.polygon, anchor, r), abs=TOL), (r, c.anchor)
                assert covered(b.polygon, c.points)
                assert c.points[0] == r and c.points[-1] == anchor


def _tour_like_route(m, env, seed):
    pts = inside_points(m, env, 5, seed=seed)
    route = [pts[0]]
    for s, g in itertools.pairwise(pts):
        route.extend(m.path(s, g).points[1:])
    return route


def test_fast_cable_tracker_equals_the_paper_method(fig7, random_workspaces):
    """CableTracker (geodesics in the polygon) vs boundary-walk class + h-augmented search."""
    cases = [(0, *fig7)] + list(random_workspaces)
    for seed, env, _, m in cases:
        route = _tour_like_route(m, env, seed + 60)
        fast = m.samples(route, 10.0, 0.5, fast=True)
        slow = m.samples(route, 10.0, 0.5, fast=False)
        assert len(fast) == len(slow) > 10
        for a, b in zip(fast, slow, strict=True):
            for c, d in zip(a.cables, b.cables, strict=True):
                assert c.length == pytest.approx(d.length, abs=1e-9)
                assert c.velocity == pytest.approx(d.velocity, abs=1e-9)
                assert c.word == d.word
                assert c.points == d.points
