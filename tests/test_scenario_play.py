"""Scenario playback (paper §IV-C): stages announced, words revised live, Table I, what-if drags."""

from __future__ import annotations

import math

import pytest

from cablebot.core.errors import CablebotError
from cablebot.core.freegroup import Word
from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import load_level
from cablebot.sandbox.model.model import Model, push_polyline
from cablebot.sandbox.model.scenarios import DragWhatIf, ScenarioPlayer, announce

GREEK = {"α": "a", "β": "b", "γ": "g"}


def paper(text: str) -> str:
    """A word as the paper prints it (Greek letters, '-1' exponents) in the level's letters."""
    for g, a in GREEK.items():
        text = text.replace(g, a)
    return str(Word.parse(text))


# Table I of the paper (§IV-C-2), transcribed from the paper's text: the stage of each row
# ("ζα going along β^-1" ...) and the words of paths c1c2, c2c3, c3c4, c4c1 after it.
TABLE_I_CURRENT = ["α", "α^-1 β^-1 γ^-1", "γ β γ^-1", "γ"]
TABLE_I = {
    "P1": [("α", "β^-1", ["β^-1 α β", "β^-1 α^-1 γ^-1", "γ β γ^-1", "γ"]),
           ("α", "γ^-1", ["β^-1 γ^-1 α γ β", "β^-1 γ^-1 α^-1", "γ β γ^-1", "γ"])],
    "P2": [("β", "γ^-1", ["α", "α^-1 γ^-1 β^-1", "β", "γ"]),
           ("α", "γ^-1", ["γ^-1 α γ", "γ^-1 α^-1 β^-1", "β", "γ"])],
    "P3": [("β", "α", ["α", "β^-1 α^-1 γ^-1", "γ α β α^-1 γ^-1", "γ"])],
}


def expected_announcement(mover: str, along: str) -> str:
    m, ray = paper(mover), paper(along).split("^")[0]
    way = "left to right" if along.endswith("^-1") else "right to left"
    e = "^-1" if along.endswith("^-1") else ""
    inv = "" if e else "^-1"
    return f"{m} crosses {ray}'s ray {way}: {m} -> {ray}{e} {m} {ray}{inv}"


def play_by_stage(player: ScenarioPlayer) -> list[tuple[list[str], list[str], str]]:
    """Step stage by stage through the move phase; (announced stages, words, headline) at each."""
    seen = []
    while True:
        player.step()
        d = player.state_dict()
        if d["phase"] != "move":
            return seen
        seen.append((d["stages"], d["words"], d["lines"][0]))


@pytest.mark.parametrize("name", ["P1", "P2", "P3"])
def test_playback_of_paper_fig10_reads_table_i(name: str) -> None:
    """Played through the Model (the notebook's API), each stage's words are Table I's row."""
    model = Model(load_level("paper-fig10"))
    player = model.play_scenarios([name])
    assert player.state_dict()["words"] == [paper(w) for w in TABLE_I_CURRENT]
    seen = play_by_stage(player)
    rows = TABLE_I[name]
    assert len(seen) == len(rows)
    for k, ((stages, words, head), (mover, along, table)) in enumerate(zip(seen, rows, strict=True)):
        assert stages[-1] == expected_announcement(mover, along), stages
        assert len(stages) == k + 1
        assert words == [paper(w) for w in table]
        assert head.startswith(f"{name} (p = ") and f"stage {k + 1}:" in head
    d = player.state_dict()
    assert d["phase"] == "result" and d["words"] == [paper(w) for w in rows[-1][2]]
    conf = player.configuration(player.chosen[0])
    assert f"area {conf.area:.2f}" in d["lines"][0]


def test_app_scripted_playback_of_paper_fig10_reads_table_i(tmp_path) -> None:
    """The headless app, driven by key presses only: m plays all, '.' steps stage by stage."""
    import json
    import os

    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("paper-fig10"), headless=True, recompute="sync")
    try:
        steps: list[dict] = [{"do": "key", "key": "m"}]
        for k in range(8):
            steps += [{"do": "key", "key": "."}, {"do": "dump", "path": str(tmp_path / f"{k}.json")}]
        run_script(app, steps)
    finally:
        app.close()
    dumps = [json.loads((tmp_path / f"{k}.json").read_text())["scenario"] for k in range(8)]
    moving = [d for d in dumps if d["phase"] == "move"]
    expected = [(n, mover, along, t) for n, rows in TABLE_I.items() for mover, along, t in rows]
    assert len(moving) == len(expected) == 5
    for d, (n, mover, along, table) in zip(moving, expected, strict=True):
        assert d["scenario"] == n and d["paused"]
        assert d["stages"][-1] == expected_announcement(mover, along)
        assert d["words"] == [paper(w) for w in table]
    results = [d["scenario"] for d in dumps if d["phase"] == "result"]
    assert results == ["P1", "P2", "P3"]


def test_the_planner_push_agrees_with_an_explicit_polyline_push() -> None:
    """Oracle: push the level's cables along each motion (the Model's polyline push, reading the
    words with the moved rays) and compare with the revised cable words the playback shows."""
    level = load_level("paper-fig10")
    for k, sc in enumerate(level.scenarios):
        player = ScenarioPlayer.from_level(level, which=[k])
        cables = [list(c) for c in level.cables]
        steps = 199  # prime: no sample falls on a stage, where two rays coincide
        for j in range(1, steps + 1):
            before = sc.environment_at(level.environment, (j - 1) / steps)
            after = sc.environment_at(level.environment, j / steps)
            for oid in sc.moves:
                p, q = before.obstacle(oid).rep, after.obstacle(oid).rep
                cables = [push_polyline(c, p, q) for c in cables]
            env = after
            if j % 20 and j != steps:
                continue
            player.scrub(player.segments[0].t0 + j / steps * (player.segments[0].t1 - player.segments[0].t0))
            f = player.frame()
            assert [homotopy_word(c, env) for c in cables] == list(f.cable_words), (sc.name, j)
        # and the cables drawn are the shortest paths in those classes in the moved scene
        for c, w in zip(f.cables, f.cable_words, strict=True):
            assert homotopy_word(c, env) == w


def test_live_boundary_is_the_revised_classes_and_ends_as_the_deformed_one() -> None:
    level = load_level("paper-fig10")
    player = ScenarioPlayer.from_level(level, which=["P1"])
    seg = player.segments[0]
    for s in (0.1, 0.5, 0.85, 0.99):
        player.scrub(seg.t0 + s * (seg.t1 - seg.t0))
        f = player.frame()
        n = len(level.anchors)
        assert f.environment == level.scenarios[0].environment_at(level.environment, s)
        # the ring is made of one path per anchor pair, each in its revised class
        idx = [f.ring.index(a) for a in level.anchors]
        for k in range(n):
            lo, hi = idx[k], idx[(k + 1) % n] or len(f.ring)
            path = [*f.ring[lo:hi], level.anchors[(k + 1) % n]]
            assert homotopy_word(path, f.environment) == f.words[k]
    player.scrub(player.segments[1].t0)
    f = player.frame()
    conf = player.configuration(0)
    assert f.phase == "result" and f.ring == conf.boundary.ring
    assert math.isclose(f.boundary.area, conf.area)


def test_clock_play_pause_scrub_and_step_back() -> None:
    player = ScenarioPlayer.from_level(load_level("paper-fig10"))
    assert [s.phase for s in player.segments] == ["move", "result"] * 3 + ["expectation"]
    player.advance(1.0)
    assert player.t == pytest.approx(1.0)
    player.toggle()
    player.advance(1.0)
    assert player.t == pytest.approx(1.0)  # paused
    player.scrub(1e9)
    assert player.finished and player.frame().phase == "expectation"
    lines = player.frame().lines
    assert lines[0].startswith("expected area 12791.25")
    assert any(line.startswith("P1: area 11612.50 x p 0.5 = 5806.25") for line in lines)
    stops = player.stops()
    player.scrub(stops[1])
    assert player.step(-1) == pytest.approx(stops[0])
    assert player.step(-1) == 0.0
    player.scrub(-5)
    assert player.t == 0.0


def test_bad_choices_are_named() -> None:
    level = load_level("paper-fig10")
    with pytest.raises(CablebotError, match="no scenario 'P9'; the level has P1, P2, P3"):
        ScenarioPlayer.from_level(level, which=["P9"])
    with pytest.raises(CablebotError, match="no scenarios"):
        Model(load_level("one-square")).play_scenarios()


def test_announce_sweep_names_the_point() -> None:
    from cablebot.core.revision import Sweep

    text = announce(Sweep(0.5, "a", 1, "right"), ["c1", "c2"])
    assert text.startswith("a's ray sweeps over c2 to the right: paths ending there gain a")


# ------------------------------------------------------------------------------ what-if

def test_whatif_drag_lists_stages_and_matches_the_pushed_cables() -> None:
    """Drag a in paper-fig10 right over b's and g's rays, as P1 does: the panel lists both
    stages, and its revised words equal the words read off the Model's pushed cables."""
    model = Model(load_level("paper-fig10"))
    w = model.start_drag_whatif("a")
    for x, y in [(35, 150)] + [(35 + 5 * i, 150) for i in range(1, 23)]:
        rep = model.env.obstacle("a").rep
        model.move_obstacle("a", x - rep[0], y - rep[1])
    assert [e.short for e in w.events] == ["a crosses b's ray left to right",
                                          "a crosses g's ray left to right"]
    assert list(w.words) == model.words()
    lines = w.lines()
    assert lines[0] == "dragging a: 2 stage(s)" and "cables" in lines[2]
    model.end_drag_whatif()
    assert model.drag_whatif is None


def test_whatif_back_and_forth_cancels() -> None:
    model = Model(load_level("paper-fig10"))
    before = model.words()
    w = model.start_drag_whatif("a")
    for x in (60, 110, 60, 35):  # over b's ray (x = 105) and back
        rep = model.env.obstacle("a").rep
        model.move_obstacle("a", x - rep[0], 150 - rep[1])
    assert len(w.events) == 2 and list(w.words) == before == model.words()


def test_whatif_panel_stays_small_on_a_long_drag() -> None:
    """Six times across b's ray: six stages; the panel shows the latest three (each with its
    words) and says how many it leaves out, so it covers a strip of the picture, not a third."""
    model = Model(load_level("paper-fig10"))
    w = model.start_drag_whatif("a")
    for x in (*(60, 110) * 3, 60):
        rep = model.env.obstacle("a").rep
        model.move_obstacle("a", x - rep[0], 150 - rep[1])
    lines = w.lines()
    assert len(w.events) == 6 and lines[0] == "dragging a: 6 stage(s)"
    assert lines[1] == "    stages 1-3 not shown (the latest count)"
    assert [line.split(".")[0] for line in lines[2::2]] == ["4", "5", "6"] and len(lines) == 8


def test_whatif_without_moves_says_so() -> None:
    level = load_level("paper-fig10")
    w = DragWhatIf(level.environment, "a", level.anchors, level.robot, [Word.parse("a")])
    assert w.lines()[-1] == "no ray crossed yet: the words stay a"


def test_app_drag_shows_the_whatif_panel_while_dragging() -> None:
    import os

    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App
    from cablebot.sandbox.render.canvas import RecordingCanvas
    from cablebot.sandbox.render.scene import draw_scene

    app = App(load_level("paper-fig10"), headless=True, recompute="sync")
    try:
        steps = [{"do": "mouse_down", "world": [35, 125]}, {"do": "mouse_move", "world": [35, 150]}]
        steps += [{"do": "mouse_move", "world": [35 + 5 * i, 150]} for i in range(1, 23)]
        run_script(app, steps)
        panel = list(app.scene().drag_panel)
        canvas = RecordingCanvas(app.view)
        draw_scene(canvas, app.scene())
        drawn = [c.args["text"] for c in canvas.in_layer("scenario", "text")]
        run_script(app, [{"do": "mouse_up", "world": [145, 150]}])
        after = app.scene().drag_panel
    finally:
        app.close()
    assert panel[0] == "dragging a: 2 stage(s)"
    assert panel[1] == "1. a crosses b's ray left to right: a -> b^-1 a b"
    assert panel[3] == "2. a crosses g's ray left to right: a -> g^-1 a g"
    assert panel[4].endswith("(empty) | b^-1 g^-1 a g b | b^-1 g^-1 | g^-1")
    assert panel[1] in drawn
    assert not after and "2 stage(s)" in app.message


def test_physics_pushed_chains_carry_the_revised_words() -> None:
    """Oracle: the pymunk scene (kinematic obstacles pushing real chains) ends each scenario
    with the words the revision gives, read off the chains; the chains stay out of obstacles."""
    model = Model(load_level("paper-fig10"))
    player = model.play_scenarios(physics=True)
    for k in player.chosen:
        seg = next(s for s in player.segments if s.phase == "result" and s.index == k)
        player.scrub(seg.t0)
        f = player.frame()
        assert f.physical and len(f.physical) == 4
        assert [homotopy_word(c, f.environment) for c in f.physical] == list(f.cable_words)
        assert f.lines[-1].startswith("physics: every chain carries its revised word")
        assert f.penetration is not None and f.penetration < 1.0
    player.scrub(0.5)  # back in time: the scene starts again
    assert player.frame().physical


def test_physics_needs_cables() -> None:
    model = Model(load_level("paper-fig11"))
    with pytest.raises(CablebotError, match="no robot and cables"):
        model.play_scenarios(physics=True)


def test_no_workspace_and_no_cables_is_named() -> None:
    model = Model(load_level("paper-fig11"))
    model.set_limit(10)  # no valid workspace this short
    with pytest.raises(CablebotError, match="no workspace to play the scenarios on"):
        model.play_scenarios()


def test_whatif_leg_by_leg_equals_the_whole_track_as_one_scenario() -> None:
    """The incremental reading of a drag equals motion_stages over the whole track at once."""
    from cablebot.core.level import Scenario
    from cablebot.sandbox.model.scenarios import scenario_events

    level = load_level("paper-fig10")
    env = level.environment
    cable_words = [homotopy_word(c, env) for c in level.cables]
    w = DragWhatIf(env, "a", level.anchors, level.robot, cable_words)
    track = [(0, 25), (40, 25), (90, 30), (120, 26), (70, 26), (75, 28), (115, 27)]
    for dx, dy in track:
        w.moved_to((35 + dx, 125 + dy))
    whole = scenario_events(env, level.anchors, [Word()] * 4, Scenario("t", 1.0, {"a": tuple(track)}),
                            level.robot, cable_words)
    assert [(e.number, e.text, e.cable_words) for e in w.events] == \
        [(e.number, e.text, e.cable_words) for e in whole]
    assert len(whole) == 4  # legs end exactly on the rays of g and b: the tie rule holds too


def _clear_motion(env, oid: str, d: tuple[float, float], keep) -> bool:
    """Does obstacle ``oid`` sweep (straight, by ``d``) clear of the others and the points?"""
    from shapely.geometry import Point as P
    from shapely.ops import unary_union

    o = env.obstacle(oid)
    swept = unary_union([o.polygon, o.translated(*d).polygon]).convex_hull.buffer(1.0)
    x0, y0, x1, y1 = swept.bounds
    if x0 < 0 or y0 < 0 or x1 > env.width or y1 > env.height:
        return False
    return (not any(u.id != oid and swept.intersects(u.polygon) for u in env.obstacles)
            and not any(swept.contains(P(*p)) for p in keep))


def _random_case(seed: int):
    """A random scene with corner winches, straight cables, and the clear straight motion of one
    obstacle that crosses the most rays (None when the scene has no clear motion)."""
    import random

    from cablebot.core.level import Scenario
    from cablebot.core.reconfigure import motion_stages
    from cablebot.core.search import shortest_path
    from cablebot.core.visibility import VisibilityGraph
    from cablebot.core.workspace import WorkspaceError, boundary_from_cables
    from tests.scenes import random_environment

    rng = random.Random(seed)
    env = random_environment(5, seed)
    w = env.width
    anchors = [(0.0, 0.0), (0.0, w), (w, w), (w, 0.0)]
    robot = next(p for p in ((rng.uniform(5, w - 5), rng.uniform(5, w - 5)) for _ in range(999))
                 if env.contains_free(p))
    g = VisibilityGraph(env, [*anchors, robot])
    cables = [list(shortest_path(g, robot, a).points) for a in anchors]
    moves = [Scenario("s", 1.0, {o.id: ((rng.uniform(-w, w) / 2, rng.uniform(-w, w) / 10),)})
             for o in env.obstacles for _ in range(6)]
    clear = [m for m in moves for oid, (d,) in m.moves.items() if _clear_motion(env, oid, d, [*anchors, robot])]
    if not clear:
        return None
    sc = max(clear, key=lambda m: len(motion_stages(env, m, [*anchors, robot])))
    try:
        words = boundary_from_cables(env, anchors, robot, cables).words
    except WorkspaceError:
        return None
    return env, anchors, robot, cables, sc, words


def test_random_scenes_playback_matches_the_polyline_push() -> None:
    """Random scenes: one obstacle moves straight over rays; at every sampled instant the cables
    shown carry the words of the explicitly pushed polylines, and each boundary path its
    revised word (in the environment as it is then)."""
    with_stages = 0
    for seed in range(12):
        case = _random_case(seed)
        if case is None:
            continue
        env, anchors, robot, cables, sc, words = case
        [oid] = sc.moves
        player = ScenarioPlayer(env, anchors, words, [sc], robot=robot, cables=cables)
        with_stages += bool(player.events[0])
        steps, seg = 101, player.segments[0]
        for j in range(1, steps + 1):
            p, q = (sc.environment_at(env, (j - 1) / steps).obstacle(oid).rep,
                    sc.environment_at(env, j / steps).obstacle(oid).rep)
            cables = [push_polyline(c, p, q) for c in cables]
            if j % 10 and j != steps:
                continue
            f = player.frame_at(seg.t0 + j / steps * (seg.t1 - seg.t0))
            assert [homotopy_word(c, f.environment) for c in cables] == list(f.cable_words), seed
            assert [homotopy_word(c, f.environment) for c in f.cables] == list(f.cable_words), seed
            idx = [f.ring.index(a) for a in anchors]
            for k in range(4):
                lo, hi = idx[k], idx[(k + 1) % 4] or len(f.ring)
                path = [*f.ring[lo:hi], anchors[(k + 1) % 4]]
                assert homotopy_word(path, f.environment) == f.words[k], seed
    assert with_stages >= 9  # the oracle is exercised on real crossings, not only still words


def test_docstring_examples_run() -> None:
    import doctest

    import cablebot.sandbox.model.scenarios as module

    result = doctest.testmod(module)
    assert result.attempted >= 2 and result.failed == 0


def test_app_space_pauses_and_restarts_a_finished_playback() -> None:
    import os

    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("paper-fig10"), headless=True, recompute="sync", physics=False)
    try:
        run_script(app, [{"do": "key", "key": "m"}, {"do": "key", "key": "space"}])
        sp = app.model.scenario
        assert sp.paused and app.playback is None  # space drove the scenarios, not a tour
        sp.scrub(sp.duration)
        run_script(app, [{"do": "key", "key": "space"}])
        assert not sp.paused and sp.t < 0.1
        run_script(app, [{"do": "key", "key": "escape"}])
        assert app.model.scenario is None
    finally:
        app.close()
