"""The physics scene (docs/design.md §5): chains that wrap the polygons, winches that drive the robot.

Oracles: shapely (convex pieces, penetration), the planner's shortest path in each cable's
class around obstacles grown by the cable radius (settled lengths), ``core.revision`` (words
after obstacles move, §IV-C), the planned robot path (tracking).
"""

from __future__ import annotations

import doctest
import importlib
import itertools
import json
import math
import subprocess
import sys

import pymunk
import pytest
from hypothesis import given
from hypothesis import strategies as st
from shapely.geometry import LineString, Polygon
from shapely.ops import unary_union

from cablebot.core.environment import Environment
from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import load_level, parse_level
from cablebot.core.reconfigure import motion_stages
from cablebot.core.revision import apply_stages
from cablebot.core.search import shortest_in_class
from cablebot.core.tour import plan_tour
from cablebot.core.visibility import VisibilityGraph
from cablebot.sandbox.cli import main
from cablebot.sandbox.physics.scene import (
    PhysicsConfig,
    Player,
    Scene,
    buffered,
    convex_pieces,
    initial_layouts,
    run_drive,
    run_scenario,
    settle,
)
from cablebot.sandbox.physics.winch import Drive, drive_from_plan, rope_length, straight_drive, walk_joints

CFG = PhysicsConfig()
L_SHAPE = [(65, 100), (125, 100), (125, 135), (85, 135), (85, 110), (65, 110)]


# -- convex pieces ------------------------------------------------------------------------
def _is_convex(piece):
    m = len(piece)
    for k in range(m):
        (ax, ay), (bx, by), (cx, cy) = piece[k - 1], piece[k], piece[(k + 1) % m]
        if (bx - ax) * (cy - by) - (by - ay) * (cx - bx) < -1e-9:
            return False
    return True


def _check_pieces(points):
    pieces = convex_pieces(points)
    poly = Polygon(points)
    assert all(_is_convex(p) for p in pieces)
    assert sum(Polygon(p).area for p in pieces) == pytest.approx(poly.area, rel=1e-9)
    assert unary_union([Polygon(p) for p in pieces]).symmetric_difference(poly).area < 1e-6 * poly.area
    return pieces


def test_concave_l_is_split_and_its_notch_stays_free():
    pieces = _check_pieces(L_SHAPE)
    assert len(pieces) >= 2
    space = pymunk.Space()
    for p in pieces:
        space.add(pymunk.Poly(space.static_body, p))
    notch = (80.0, 118.0)  # inside the L's convex hull, outside the L
    assert not space.point_query(notch, 0, pymunk.ShapeFilter())
    assert space.point_query((70.0, 105.0), 0, pymunk.ShapeFilter())
    hull_space = pymunk.Space()
    hull_space.add(pymunk.Poly(hull_space.static_body, L_SHAPE))  # what pymunk does unsplit
    assert hull_space.point_query(notch, 0, pymunk.ShapeFilter())


@st.composite
def star_polygons(draw):
    k = draw(st.integers(4, 12))
    radii = draw(st.lists(st.integers(3, 20), min_size=k, max_size=k))
    pts = [(round(r * math.cos(2 * math.pi * i / k), 3), round(r * math.sin(2 * math.pi * i / k), 3))
           for i, r in enumerate(radii)]
    return pts


@given(star_polygons())
def test_convex_pieces_partition_any_star_polygon(points):
    if not Polygon(points).is_valid:
        return
    _check_pieces(points)


# -- chain layout and the radius model ------------------------------------------------------
@given(st.lists(st.tuples(st.floats(0, 100), st.floats(0, 100)), min_size=2, max_size=6),
       st.sampled_from([0.5, 1.0, 2.0]))
def test_joints_are_one_link_apart_on_the_polyline(points, link):
    joints = walk_joints(points, link)
    assert joints[0] == pytest.approx(points[0])
    if len(points) >= 2 and LineString(points).length > 0:
        line = LineString(points)
        for a, b in zip(joints, joints[1:]):
            assert math.dist(a, b) == pytest.approx(link, rel=1e-9, abs=1e-9)
            assert line.distance(LineString([b, b]).centroid) < 1e-6


def test_rope_length_matches_the_grown_obstacle_oracle():
    level = load_level("paper-fig7")
    env = level.environment
    plain = VisibilityGraph(env, level.anchors)
    grown = VisibilityGraph(buffered(env, CFG.radius, quad_segs=16), level.anchors)
    for word in ["a", "b a", "a^-1 b^-1 g^-1", "g"]:
        p = shortest_in_class(plain, level.robot, level.anchors[1], word)
        q = shortest_in_class(grown, level.robot, level.anchors[1], word)
        assert rope_length(p.points, CFG.radius) == pytest.approx(q.length, rel=2e-4)


def test_substeps_follow_the_stability_rule():
    for force, link in [(300, 2.0), (1000, 2.0), (300, 1.0), (3000, 0.5)]:
        cfg = PhysicsConfig(winch_force=force, link=link)
        n = cfg.steps_per_frame()
        number = (1 / (cfg.fps * n)) * math.sqrt(force / cfg.mass_per_length) / link
        assert number <= cfg.stability + 1e-12
        if n > 1:
            assert (1 / (cfg.fps * (n - 1))) * math.sqrt(force / cfg.mass_per_length) / link > cfg.stability


# -- settled cables against the planner ----------------------------------------------------
@pytest.mark.parametrize("name", ["paper-fig7", "one-square", "two-obstacles", "concave-pocket"])
def test_settled_cable_has_the_planner_word_and_length(name):
    level = load_level(name)
    env = level.environment
    # start slack: each cable laid around obstacles grown by 4 units, well off the taut path
    loose = VisibilityGraph(buffered(env, 4.0, quad_segs=2), level.anchors)
    words = [homotopy_word(c, env) for c in level.cables]
    layouts = [shortest_in_class(loose, level.robot, a, w).points for a, w in zip(level.anchors, words)]
    scene = Scene(env, level.anchors, level.robot, layouts, CFG)
    start = [w.length_paid() for w in scene.winches]
    run = settle(scene, 2.5)
    oracle = VisibilityGraph(buffered(env, CFG.radius, quad_segs=16), level.anchors)
    for i, (anchor, word) in enumerate(zip(level.anchors, words)):
        ref = shortest_in_class(oracle, level.robot, anchor, word).length
        cable = run.snapshot.cables[i]
        assert run.words[i] == str(word)
        assert cable.length == pytest.approx(ref, rel=0.005)
        assert cable.points[0] == pytest.approx(level.robot, abs=1e-3)  # held by a joint
        assert cable.points[-1] == level.anchors[i]
        if start[i] > ref * 1.002:
            assert cable.links < start[i] / CFG.link  # the winch reeled in
        assert cable.tension == pytest.approx(CFG.winch_force)  # settling pulls with the cap
    assert run.snapshot.max_penetration < 0.1
    assert scene.contact_penetration() == pytest.approx(scene.geometric_penetration(), abs=0.01)


@pytest.mark.parametrize("module", ["cablebot.sandbox.physics.scene", "cablebot.sandbox.physics.winch"])
def test_docstring_examples(module):
    result = doctest.testmod(importlib.import_module(module))
    assert result.failed == 0 and result.attempted > 0


def test_bend_points_are_the_wrapped_corners():
    level = load_level("paper-fig7")
    run = settle(Scene.from_level(level, CFG), 1.0)
    oracle = VisibilityGraph(level.environment, level.anchors)
    for i, c in enumerate(level.cables):
        path = shortest_in_class(oracle, level.robot, level.anchors[i], homotopy_word(c, level.environment))
        assert run.snapshot.cables[i].bends == tuple(path.points[1:-1])
        if run.snapshot.cables[i].bends:
            assert run.snapshot.cables[i].contacts


def test_two_runs_give_identical_snapshots():
    level = load_level("paper-fig7")
    a = settle(Scene.from_level(level, CFG), 0.5)
    b = settle(Scene.from_level(level, CFG), 0.5)
    assert a == b


# -- winches drive the robot ---------------------------------------------------------------
def test_winches_reel_in_and_out_to_move_the_robot():
    data = {
        "format": 1, "name": "rail", "bounds": [100, 100], "obstacles": [],
        "anchors": [[0, 50], [100, 50]], "robot": [50, 50],
        "cables": [[[50, 50], [0, 50]], [[50, 50], [100, 50]]],
    }
    level = parse_level(data)
    drive = straight_drive(level, [(30, 50.0), (70, 50.0)], speed=20.0)
    scene = Scene.from_level(level, CFG, pinned=False)
    run = run_drive(scene, drive)
    assert len(run.leg_errors) == 2 and max(run.leg_errors) <= 0.5
    assert run.snapshot.robot[0] == pytest.approx(70, abs=0.5)
    # the cables went from 50 and 50 through 30 and 70 to 70 and 30: links were inserted and removed
    assert [c.links for c in run.snapshot.cables] == [34, 14]
    assert [c.length for c in run.snapshot.cables] == pytest.approx([70, 30], abs=0.5)


def test_tour_tracks_the_plan_and_keeps_cables_out_of_obstacles():
    level = load_level("paper-fig8")
    plan = plan_tour(level)
    drive = drive_from_plan(plan, CFG.radius)
    assert drive.duration >= 20.0
    layouts = initial_layouts(level, CFG, drive.cables)
    scene = Scene(level.environment, level.anchors, level.robot, layouts, CFG, pinned=False)
    player = Player(scene, drive)
    # zeroing the winches after settling: the taut cables already match the planned lengths
    for offset, planned in zip(player.offsets, drive.commands(0.0)):
        assert abs(offset) <= 0.005 * planned
    while not player.finished:
        player.advance()
    assert len(player.errors) == len(drive.stops)
    assert max(player.errors) <= 0.5
    assert scene.max_penetration <= 0.1
    env = level.environment
    planned = [str(homotopy_word(c.points, env)) for c in plan.samples[-1].cables]
    assert scene.words() == planned


# -- moving obstacles ----------------------------------------------------------------------
@pytest.mark.parametrize("name", ["P1", "P2", "P3"])
def test_moving_obstacles_deform_cables_into_the_revised_words(name):
    level = load_level("paper-fig10")
    env = level.environment
    scenario = next(s for s in level.scenarios if s.name == name)
    stages = motion_stages(env, scenario, [level.robot, *level.anchors])
    expected = [
        str(apply_stages(homotopy_word(c, env), stages, start=0, end=i + 1)[-1] if stages else homotopy_word(c, env))
        for i, c in enumerate(level.cables)
    ]
    assert expected != [str(homotopy_word(c, env)) for c in level.cables]  # the motion matters
    scene = Scene.from_level(level, CFG, moving=sorted(scenario.moves))
    run = run_scenario(scene, scenario, 8.0)
    assert list(run.words) == expected
    assert run.snapshot.offsets["a"] == scenario.final_offsets()["a"]
    assert run.snapshot.max_penetration <= 0.2  # far from tunnelling (radius 0.5)


# -- CLI -----------------------------------------------------------------------------------
def _cli(*args):
    return subprocess.run([sys.executable, "-m", "cablebot.sandbox.cli", "simulate", *args],
                          capture_output=True, text=True, timeout=120)


def test_cli_json_is_byte_identical_across_processes():
    a = _cli("paper-fig7", "--seconds", "0.5", "--json")
    b = _cli("paper-fig7", "--seconds", "0.5", "--json")
    assert a.returncode == 0, a.stderr
    assert a.stdout == b.stdout
    out = json.loads(a.stdout)
    assert set(out) == {"robot", "cables", "max_penetration", "seconds"}
    assert out["seconds"] == 0.5
    assert [c["word"] for c in out["cables"]] == ["(empty)", "a", "b^-1 g^-1", "g^-1"]
    assert all(set(c) == {"points", "word", "length"} for c in out["cables"])


@pytest.mark.parametrize("args, message", [
    (["paper-fig10", "--scenario", "nope"], "no scenario 'nope'"),
    (["paper-fig15"], "no robot and cables"),
    (["one-square", "--tour", "--seconds", "2"], "--seconds does not apply"),
    (["one-square", "--seconds", "-1"], "--seconds must be"),
    (["no-such-level"], "no level file"),
])
def test_cli_bad_input_is_a_clear_error(args, message, capsys):
    assert main(["simulate", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cablebot simulate: error: ")
    assert message in err


def test_environment_without_obstacles_builds():
    scene = Scene(Environment(50, 50), [(0, 0)], (25, 25), [[(25, 25), (0, 0)]], CFG)
    scene.step(2)
    assert scene.max_penetration == 0.0


@pytest.mark.parametrize("force", [300.0, 3000.0])
def test_thin_plate_is_wrapped_not_tunnelled(force):
    data = {
        "format": 1, "name": "plate", "bounds": [100, 100],
        "obstacles": [{"id": "p", "points": [[20, 60], [80, 60], [80, 61], [20, 61]], "rep": [50, 60.5]}],
        "anchors": [[40, 100], [0, 0], [100, 0]], "robot": [50, 30],
        "cables": [[[50, 30], [81, 59], [81, 62], [40, 100]], [[50, 30], [0, 0]], [[50, 30], [100, 0]]],
    }
    level = parse_level(data)
    word = homotopy_word(level.cables[0], level.environment)
    assert str(word) == "p"
    run = settle(Scene.from_level(level, PhysicsConfig(winch_force=force)), 2.0)
    assert run.words[0] == "p"
    assert run.snapshot.cables[0].bends == ((80.0, 60.0), (80.0, 61.0))
    assert run.snapshot.max_penetration <= 0.1


def test_cli_tour_drives_the_robot_back_to_its_start(capsys):
    assert main(["simulate", "concave-pocket", "--tour", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    level = load_level("concave-pocket")
    assert out["robot"] == pytest.approx(list(level.robot), abs=0.5)
    assert out["tracking_errors"] and max(out["tracking_errors"]) <= 0.5
    assert out["max_penetration"] <= 0.1


@given(st.lists(st.floats(0.5, 80), min_size=1, max_size=5), st.floats(2, 30), st.floats(5, 60))
def test_drive_timing_stops_at_every_leg_end_within_speed_and_acceleration(legs, speed, accel):
    stops = tuple(itertools.accumulate(legs))
    drive = Drive((0.0, stops[-1]), ((0.0, 0.0), (stops[-1], 0.0)), ((1.0,), (1.0,)), (), stops, speed, accel)
    for t, stop in zip(drive.leg_ends, stops):
        assert drive.arc_at(t) == pytest.approx(stop, abs=1e-9)
        assert drive.arc_at(t - 1e-4) <= stop + 1e-9
    dt = drive.duration / 400
    arcs = [drive.arc_at(k * dt) for k in range(401)]
    v = [(b - a) / dt for a, b in zip(arcs, arcs[1:])]
    assert min(v) >= -1e-9 and max(v) <= speed * (1 + 1e-6)
    assert max(abs(b - a) / dt for a, b in zip(v, v[1:])) <= accel * (1 + 1e-3) + 1e-6
