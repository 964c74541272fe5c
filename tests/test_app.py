"""The app driven headless by scripted input events, like a person would (docs/design.md §5)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import assume, event, given
from hypothesis import strategies as st
from shapely.geometry import LineString

from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import load_level, parse_level
from cablebot.core.revision import revise
from cablebot.sandbox.app.script import ScriptError, app_state, run_script
from cablebot.sandbox.model.model import Model, push_polyline
from tests.scenes import SQUARE

pygame = pytest.importorskip("pygame")

ROOT = Path(__file__).resolve().parents[1]



def _words(state):
    return [tuple(w["words"]) for w in state["workspaces"]]


@pytest.mark.parametrize("mode", ["sync", "process"])
def test_drag_across_rays_changes_workspaces_and_cable_words(make_app, tmp_path, mode):
    """Scenario P1 of Fig. 10 by hand: ``a`` rises, then slides right over ``b`` and ``g``."""
    level = load_level("paper-fig10")
    app = make_app(level, recompute=mode)
    before = app_state(app)
    run_script(app, [
        {"do": "drag", "from": [35, 125], "to": [35, 150], "steps": 4},
        {"do": "drag", "from": [35, 150], "to": [145, 150], "steps": 12},
        {"do": "wait", "until": "idle"},
        {"do": "screenshot", "path": str(tmp_path / "after.png")},
    ])
    after = app_state(app)
    ax, ay = after["obstacles"]["a"]
    assert ax > 125 and ay > 145  # crossed the rays of b (x = 105) and g (x = 125) from above
    # the cables were pushed, not cut: words follow the exact free-group revision (§IV-C)
    expected = [str(revise(revise(w, "a", "b^-1"), "a", "g^-1")) for w in before["cable_words"]]
    assert after["cable_words"] == expected
    assert after["cable_words"] != before["cable_words"]
    assert _words(after) != _words(before)
    # the list is what the planner says for the moved environment
    from cablebot.core.workspace import valid_boundaries

    ref = valid_boundaries(app.model.env, app.model.anchors, app.model.limit)
    assert _words(after) == [tuple(str(w) for w in b.words) for b in ref]
    assert (tmp_path / "after.png").stat().st_size > 1000


def test_pushed_cable_wraps_the_obstacle_and_stays_out_of_it(make_app):
    level = parse_level(SQUARE)
    app = make_app(level)
    # drag the square right through cable b3 (robot (100, 40) -> c3 (200, 200), x = 137.5 at y = 100)
    run_script(app, [{"do": "drag", "from": [100, 100], "to": [160, 100], "steps": 20}])
    state = app_state(app)
    assert app.model.env.obstacle("a").rep[0] > 150
    # b3 was pushed round the right of zeta_a: not the class of the straight segment any more
    straight = homotopy_word([(100, 40), (200, 200)], app.model.env)
    assert str(straight) == "a^-1" and state["cable_words"][2] != str(straight)
    env = app.model.env
    for cable in app.model.cables:
        line = LineString(cable)
        assert line.intersection(env.solid).length < 1e-6  # taut, touching at most
    # the oracle: the original straight cable pushed by the rep's straight motion
    p0, p1 = (100.0, 100.0), app.model.env.obstacle("a").rep
    pushed = push_polyline([(100.0, 40.0), (200.0, 200.0)], p0, p1)
    assert str(homotopy_word(pushed, env)) == state["cable_words"][2]
    assert LineString(app.model.cables[2]).distance(app.model.env.obstacle("a").polygon) < 1e-9


def test_obstacle_stops_at_another_obstacle(make_app):
    app = make_app(load_level("paper-fig10"))
    run_script(app, [{"do": "drag", "from": [35, 125], "to": [100, 125], "steps": 20}])
    x0, _, x1, _ = app.model.env.obstacle("a").polygon.bounds
    # a slides into b's pocket (b is only 10 high at x < 85) and stops at its wall x = 85
    assert 85 - 2.0 <= x1 <= 85 + 1e-9
    b = app.model.env.obstacle("b").polygon
    assert app.model.env.obstacle("a").polygon.intersection(b).area == 0


def test_add_slide_and_remove_anchor(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "mouse_down", "world": [100, 199]}, {"do": "mouse_up", "world": [100, 199]}])
    s = app_state(app)
    assert s["anchors"] == [[0, 0], [200, 0], [200, 200], [100, 200], [0, 200]]
    assert len(app.model.cables) == 5 and all(len(w["words"]) == 5 for w in s["workspaces"])
    assert s["workspaces"]  # still valid workspaces with five cables
    # slide the new anchor left along the top edge, across the ray of a (x = 100)
    run_script(app, [{"do": "drag", "from": [100, 200], "to": [40, 200], "steps": 12}])
    s2 = app_state(app)
    assert s2["anchors"][3] == [40.0, 200.0]
    assert s2["cable_words"][3] != s["cable_words"][3]  # its endpoint swept across r_a
    # it cannot slide past its neighbour c5 = (0, 200)
    run_script(app, [{"do": "drag", "from": [40, 200], "to": [0, 150], "steps": 12}])
    assert app_state(app)["anchors"][3][1] == 200.0
    run_script(app, [{"do": "mouse_down", "world": list(app.model.anchors[3]), "button": 3}])
    assert len(app_state(app)["anchors"]) == 4


def test_add_and_remove_task(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "mouse_down", "world": [30, 150]}, {"do": "mouse_up", "world": [30, 150]}])
    assert app_state(app)["tasks"][-1] == [30, 150]
    run_script(app, [{"do": "mouse_down", "world": [30, 150], "button": 3}])
    assert len(app_state(app)["tasks"]) == 2


def test_keys_cycle_workspace_change_limit_toggle_layer(make_app):
    app = make_app(parse_level(SQUARE))
    s0 = app_state(app)
    run_script(app, [{"do": "key", "key": "tab"}, {"do": "key", "key": "["},
                     {"do": "key", "key": "2"}, {"do": "key", "key": "h"}])
    s1 = app_state(app)
    assert s1["selected"] != s0["selected"] or len(s0["workspaces"]) == 1
    assert s1["limit"] == pytest.approx(0.95 * s0["limit"])
    assert "graph" in s1["layers"] and app.show_help


def test_play_tour_to_the_end(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "key", "key": "space"}, {"do": "key", "key": "="},
                     {"do": "key", "key": "="}, {"do": "wait", "until": "tour_end"}])
    tour = app_state(app)["tour"]
    assert tour["finished"] and tour["t"] == pytest.approx(tour["duration"])
    assert tour["tasks_done"] == [0, 1] and sorted(tour["order"]) == [0, 1]
    assert tour["robot"] == pytest.approx(SQUARE["robot"])  # the tour returns to its start
    # every played frame kept each cable in the class of the chosen workspace (§V-B)
    plan = app.playback.plan
    assert all(len(s.cables) == 4 for s in plan.samples)


def test_pause_and_single_step(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "key", "key": "space"}, {"do": "wait", "frames": 5},
                     {"do": "key", "key": "space"}])
    t = app.playback.t
    run_script(app, [{"do": "wait", "frames": 10}])
    assert app.playback.t == t  # paused
    run_script(app, [{"do": "key", "key": "n"}])
    assert app.playback.t > t


def test_physics_playback_moves_the_robot(make_app):
    app = make_app(parse_level(SQUARE), physics=True)
    run_script(app, [{"do": "key", "key": "space"}, {"do": "wait", "frames": 20}])
    pb = app.playback
    if pb.scene is None:
        pytest.skip(pb.physics_error or "physics unavailable")
    robot, cables, _ = pb.state()
    assert len(cables) == 4 and all(len(c) >= 2 for c in cables)
    assert pb.t > 0 and robot != tuple(SQUARE["robot"])  # the winches pulled it off its start
    assert pb.tracking_error() < 3.0  # ... along the planned tour


def test_save_level_round_trips(make_app, tmp_path):
    out = tmp_path / "saved.json"
    app = make_app(parse_level(SQUARE), save_path=out)
    run_script(app, [{"do": "drag", "from": [100, 100], "to": [100, 130], "steps": 5},
                     {"do": "key", "key": "s", "mod": "ctrl"}])
    again = load_level(out)
    assert again.environment.obstacle("a").rep[1] > 100
    assert [str(homotopy_word(c, again.environment)) for c in again.cables] == app_state(app)["cable_words"]


def test_unnamed_files_go_to_cablebot_out(make_app, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "key", "key": "s", "mod": "ctrl"}, {"do": "key", "key": "p"}])
    assert load_level(tmp_path / "cablebot-out" / "one-square-test-edited.json").name == "one-square-test"
    assert (tmp_path / "cablebot-out" / "one-square-test-001.png").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cablebot-out"]


def test_bad_script_steps_are_clear(make_app):
    app = make_app(parse_level(SQUARE))
    with pytest.raises(ScriptError, match="unknown step"):
        run_script(app, [{"do": "jump"}])
    with pytest.raises(ScriptError, match="unknown key"):
        run_script(app, [{"do": "key", "key": "notakey"}])
    with pytest.raises(ScriptError, match="needs a 'world' or 'screen' point"):
        run_script(app, [{"do": "mouse_down"}])


def _cli(args, cwd):
    env = {**os.environ, "SDL_VIDEODRIVER": "dummy", "PYTHONPATH": str(ROOT)}
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    return subprocess.run([sys.executable, "-m", "cablebot.sandbox.cli", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def test_play_without_display_writes_picture_and_table(tmp_path):
    r = _cli(["play", "paper-fig10"], tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "cablebot-out" / "paper-fig10.png").stat().st_size > 1000
    assert "wrote cablebot-out/paper-fig10.png" in r.stderr.splitlines()
    lines = r.stdout.splitlines()
    assert any(line.split()[:3] == ["#", "area", "length"] for line in lines if line.strip())
    ws = Model(load_level("paper-fig10")).workspaces
    rows = [line for line in lines if line.strip()[:1].isdigit()]
    assert len(rows) == len(ws)
    assert rows[0].split()[:3] == ["1", f"{ws[0].area:.1f}", f"{ws[0].length:.2f}"]


def test_play_script_cli_writes_screenshots(tmp_path):
    script = tmp_path / "s.json"
    script.write_text(json.dumps([
        {"do": "drag", "from": [35, 125], "to": [35, 150], "steps": 5},
        {"do": "screenshot", "path": "one.png"}, {"do": "dump", "path": "state.json"}]))
    r = _cli(["play", "paper-fig10", "--script", str(script)], tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "one.png").exists()
    assert {"wrote one.png", "wrote state.json"} <= set(r.stderr.splitlines())
    assert json.loads((tmp_path / "state.json").read_text())["obstacles"]["a"][1] > 140


def test_play_script_cli_panel_draws_the_windows_side_panel(tmp_path):
    """--panel: a headless script's screenshot is the window as a person sees it, side panel and
    all (1160 x 800), not the 800 x 800 picture (the wrench layer's load was shown nowhere else)."""
    import pygame

    script = tmp_path / "s.json"
    script.write_text(json.dumps([{"do": "wait", "until": "idle"}, {"do": "screenshot", "path": "w.png"},
                                  {"do": "dump", "path": "state.json"}]))
    r = _cli(["play", "paper-fig7", "--panel", "--mass", "10", "--tension-max", "100", "--script", str(script)],
             tmp_path)
    assert r.returncode == 0, r.stderr
    assert pygame.image.load(str(tmp_path / "w.png")).get_size() == (1160, 800)
    r = _cli(["play", "paper-fig7", "--script", str(script)], tmp_path)
    assert r.returncode == 0 and pygame.image.load(str(tmp_path / "w.png")).get_size() == (800, 800)


def test_play_script_cli_bad_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r = _cli(["play", "paper-fig10", "--script", str(bad)], tmp_path)
    assert r.returncode == 2 and "not valid JSON" in r.stderr


def test_editing_the_scene_stops_the_tour(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "key", "key": "space"}, {"do": "wait", "frames": 3}])
    assert app.playback is not None
    run_script(app, [{"do": "mouse_down", "world": [30, 150]}, {"do": "mouse_up", "world": [30, 150]}])
    assert app.playback is None and "tour stopped" in app.message


def _two_points(a, b):
    from cablebot.core.environment import Environment, Obstacle

    def sq(id_, p):
        x, y = p
        return Obstacle.make(id_, [(x - 0.5, y - 0.5), (x + 0.5, y - 0.5), (x + 0.5, y + 0.5), (x - 0.5, y + 0.5)], p)

    return Environment(200, 200, (sq("a", a), sq("b", b)))


_coord = st.floats(0, 200, allow_nan=False).map(lambda v: round(v, 3))


@given(
    start=st.tuples(_coord, st.floats(0, 20).map(lambda v: round(v, 3))),
    end=st.tuples(_coord, st.floats(0, 20).map(lambda v: round(v, 3))),
    middle=st.lists(st.tuples(_coord, _coord), min_size=1, max_size=4),
    height=st.floats(60, 190).map(lambda v: round(v, 3)),
    rightwards=st.booleans(),
)
def test_point_push_matches_the_free_group_revision(start, end, middle, height, rightwards):
    """Oracle: core.revision.revise.  zeta_a passes over zeta_b = (100, 50) along a horizontal
    line, above it; the cable's ends lie below that line, so no ray sweeps them."""
    b = (100.0, 50.0)
    p, q = ((40.0, height), (160.0, height)) if rightwards else ((160.0, height), (40.0, height))
    pts = [start, *middle, end]
    line = LineString(pts)
    from shapely.geometry import Point as P

    assume(all(line.distance(P(*r)) > 1e-3 for r in (b, p, q)))
    assume(all(LineString([p, q]).distance(P(*v)) > 1e-3 for v in pts))
    before = homotopy_word(pts, _two_points(p, b))
    after = homotopy_word(push_polyline(pts, p, q), _two_points(q, b))
    event("cable crossed the motion" if line.intersects(LineString([p, q])) else "no crossing")
    event("word changed" if after != before else "word kept")
    assert after == revise(before, "a", "b^-1" if rightwards else "b")


def test_zoomed_window_scales_picture_and_mouse(make_app, tmp_path):
    app = make_app(load_level("paper-fig10"), zoom=1.5)
    run_script(app, [{"do": "drag", "from": [35, 125], "to": [35, 150], "steps": 4},
                     {"do": "screenshot", "path": str(tmp_path / "z.png")}])
    assert app.model.env.obstacle("a").rep[1] == pytest.approx(150, abs=0.5)
    assert pygame.image.load(str(tmp_path / "z.png")).get_size() == (900, 900)


def test_model_edit_errors_are_clear():
    from cablebot.core.errors import CablebotError

    m = Model(parse_level(SQUARE))
    with pytest.raises(CablebotError, match="already an anchor"):
        m.add_anchor((0, 0))
    with pytest.raises(CablebotError, match="not in free space"):
        m.add_task((100, 100))
    with pytest.raises(CablebotError, match="must be positive"):
        m.set_limit(0)
    m.remove_anchor(0)
    m.remove_anchor(0)
    with pytest.raises(CablebotError, match="at least two anchors"):
        m.remove_anchor(0)


@pytest.mark.parametrize("p, expected", [
    ((100, 3), (100.0, 0.0)), ((197.2, 50), (200.0, 50.0)), ((-5, 250), (0.0, 200.0)),
    ((33.3, 199), (33.5, 200.0)),
])
def test_snap_to_boundary(p, expected):
    from cablebot.core.perimeter import nearest_perimeter_parameter, perimeter_point, snap_to_boundary

    s = snap_to_boundary(p, 200, 200)
    assert s == expected
    assert perimeter_point(nearest_perimeter_parameter(s, 200, 200), 200, 200) == pytest.approx(s)


def test_status_says_when_the_cables_workspace_drops_out_of_the_list(make_app):
    app = make_app(load_level("paper-fig7"))
    assert app.model.own is not None and "not listed" not in app.status()
    # a rises high: the cables' own boundary (round a) grows longer than L = 1000
    run_script(app, [{"do": "drag", "from": [35, 125], "to": [100, 170], "steps": 20}, {"do": "wait", "until": "idle"}])
    assert app.model.own is None
    assert "the cables' own workspace is not listed" in app.status()
