"""The design what-if (sandbox/model/design.py): the heat strip of a dragged winch, the design panel,
and their wiring into the app -- checked against the planner's own evaluation of each position."""

from __future__ import annotations

import pytest

from cablebot.core.design import DesignProblem, evaluate, wall_point, winch_positions
from cablebot.core.level import load_level
from cablebot.sandbox.model.design import WhatIf
from cablebot.sandbox.model.model import Model
from cablebot.sandbox.render.canvas import RecordingCanvas
from cablebot.sandbox.render.design import PENDING, draw_design_panel, heat_color, strip_cells
from cablebot.sandbox.render.scene import Scene, draw_scene, make_view


@pytest.fixture
def three() -> Model:
    return Model(load_level("three-winches"))


def test_strip_values_are_the_planners_and_the_best_is_marked(three: Model) -> None:
    w = WhatIf(three, mode="sync", step=10)
    strip = w.strip_for(1)
    assert strip.complete and not w.busy
    sub, ts = winch_positions(DesignProblem.from_level(three.level), three.anchors, 1, 10)
    assert strip.positions == ts
    want = {t: evaluate(sub, [t]).value for t in ts}
    assert {t: e.value for t, e in strip.values.items()} == want
    best = strip.best()
    assert best is not None and best.value == max(v for v in want.values() if v is not None) == 20000
    assert wall_point(best.free[0], 200, 200) == (0.0, 200.0)  # the first of the tying positions along the wall
    assert strip.value_at((0, 150)) == 15000  # the level's own winch

    canvas = RecordingCanvas(make_view(three.env, (600, 600)))
    draw_scene(canvas, Scene(three.env, tuple(three.anchors), strip=strip))
    lines = canvas.in_layer("anchors", "polyline")
    assert len(lines) >= len(ts) and {c.args["color"] for c in lines} >= {heat_color(0.0), heat_color(1.0)}
    marks = [c.args["center"] for c in canvas.in_layer("anchors", "circle")]
    assert (0.0, 200.0) in marks
    texts = [c.args["text"] for c in canvas.in_layer("anchors", "text")]
    assert "best area 20000, here 15000   (blue 1000 .. red 20000)" in texts


def test_strip_streams_in_the_background_and_is_dropped_when_the_scene_changes(three: Model) -> None:
    w = WhatIf(three, mode="thread", step=10)
    strip = w.strip_for(1)
    cells = strip_cells(strip)
    assert any(color == PENDING for _, _, color in cells) or strip.complete
    w.settle()
    assert strip.complete and w.strip is strip
    w.strip_for(1)
    three.move_obstacle("a", -10, 0)
    w.poll()
    assert w.strip is None  # scored for the old room
    w.close()


def test_sliding_the_dragged_winch_keeps_the_strip(three: Model) -> None:
    w = WhatIf(three, mode="sync", step=20)
    strip = w.strip_for(1)
    assert three.slide_anchor(1, (0, 180))  # three winches slide (fails with the old insert-index rule)
    w.poll()
    assert w.strip is strip and strip.value_at(three.anchors[1]) == 18000


def test_three_winches_cannot_pass_a_neighbour(three: Model) -> None:
    assert three.slide_anchor(1, (100, 200))
    assert not three.slide_anchor(1, (200, 40))  # beyond c3
    assert not three.slide_anchor(1, (30, 0))  # beyond c1
    assert three.anchors == [(0, 0), (100, 200), (200, 50)]


def test_design_panel_finds_and_applies_the_best_design(three: Model) -> None:
    w = WhatIf(three, mode="thread", step=25, top=3)
    w.start_design()
    assert w.panel_open and w.busy and "evaluated" in w.panel_lines()[0]
    w.settle()
    assert w.result is not None and w.result.best[0].value == 20000
    lines = w.panel_lines()
    assert lines[1].startswith(">") and "20000" in lines[1] and lines[-1].startswith("1..9")
    assert lines[-2].split() == ["now", "15000", "(0,0)", "(0,150)", "(200,50)"]  # the level's own winches
    canvas = RecordingCanvas(make_view(three.env, (600, 600)))
    w.choose(1)
    draw_design_panel(canvas, w)
    assert {c.args["center"] for c in canvas.calls if c.op == "circle"} == set(w.result.best[1].anchors)
    assert w.apply() and not w.panel_open
    three.settle()
    assert tuple(three.anchors) == w.result.best[1].anchors
    assert three.workspaces[0].area == 20000
    w.close()


def test_a_sweep_for_a_changed_scene_is_not_applied(three: Model) -> None:
    w = WhatIf(three, mode="thread", step=25)
    w.start_design()
    three.set_limit(900)
    w.settle()
    assert w.result is None and "scene changed" in w.panel_lines()[0]
    w.close()


def test_set_anchors_refuses_points_off_the_walls(three: Model) -> None:
    from cablebot.core.errors import CablebotError

    with pytest.raises(CablebotError, match="not on the walls"):
        three.set_anchors([(0, 0), (50, 50), (200, 0)])
    with pytest.raises(CablebotError, match="at least two"):
        three.set_anchors([(0, 0)])
    square = Model(load_level("one-square"))  # a robot: its cables start taut to the new winches
    square.set_anchors([(0, 0), (0, 200), (200, 200), (150, 0)])
    square.settle()
    assert [c[-1] for c in square.cables] == [(0, 0), (0, 200), (200, 200), (150, 0)]
    assert all(c[0] == square.robot for c in square.cables) and square.own is not None


def test_app_drag_shows_the_strip_and_d_applies_a_design(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from cablebot.sandbox.app.script import app_state, run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("three-winches"), headless=True, size=(600, 600), recompute="sync")
    try:
        app.whatif.step = 20
        run_script(app, [{"do": "mouse_down", "world": [0, 150]}, {"do": "mouse_move", "world": [0, 170]},
                         {"do": "wait", "until": "idle"}])
        strip = app.scene().strip
        assert strip is not None and strip.complete and strip.anchor == 1
        import pygame

        image = pygame.image.load(str(app.screenshot(tmp_path / "strip.png")))
        x, y = app.view.to_screen((4, 200))  # just outside the top wall near c2's best position (0, 200)
        got = image.get_at((round(x), round(y) - 6))[:3]
        assert max(abs(a - b) for a, b in zip(got, heat_color(1.0))) < 40, got
        x, y = app.view.to_screen((0, 20))  # outside the left wall by c1: the worst position, (0, 20)
        got = image.get_at((round(x) - 6, round(y)))[:3]
        assert max(abs(a - b) for a, b in zip(got, heat_color(0.0))) < 40, got
        run_script(app, [{"do": "mouse_up", "world": [0, 170]}])
        assert app.scene().strip is None
        app.whatif.step = 50
        run_script(app, [{"do": "key", "key": "d"}, {"do": "wait", "until": "idle"}, {"do": "key", "key": "return"},
                         {"do": "wait", "until": "idle"}])
        state = app_state(app)
        assert state["workspaces"][0]["area"] == 20000
        assert "applied design 1" in app.message
    finally:
        app.close()


def test_a_wait_for_idle_leaves_the_worker_threads_time(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """Frames spun back to back starved the strip's worker thread (minutes for a 0.2 s strip, in a
    fresh clone): while background work runs, each waited frame sleeps, releasing the lock."""
    from cablebot.sandbox.app import script
    from cablebot.sandbox.app.window import App

    app = App(load_level("three-winches"), headless=True, size=(300, 300), recompute="sync")
    slept: list[float] = []
    real_sleep = script.time.sleep
    monkeypatch.setattr(script.time, "sleep", lambda s: (slept.append(s), real_sleep(s)))
    try:
        app.whatif.step = 20
        script.run_script(app, [{"do": "mouse_down", "world": [0, 150]}, {"do": "mouse_move", "world": [0, 170]}])
        assert app.whatif.busy  # a strip is being scored on the worker thread
        script.run_script(app, [{"do": "wait", "until": "idle"}])
        assert slept and set(slept) == {script.IDLE_POLL_SECONDS} and not app.whatif.busy
        slept.clear()
        script.run_script(app, [{"do": "wait", "until": "idle"}])  # nothing running: no sleep
        assert slept == []
    finally:
        app.close()


def test_docstring_examples_run() -> None:
    import doctest

    import cablebot.sandbox.render.design as module

    result = doctest.testmod(module)
    assert result.attempted >= 1 and result.failed == 0


def test_objective_cycles_through_what_the_scene_supports() -> None:
    w = WhatIf(Model(load_level("paper-fig10")), mode="sync", step=50)
    assert w.objectives() == ["area", "expected-area", "cable-length"]  # no tasks in paper-fig10
    assert [w.cycle_objective() for _ in range(3)] == ["expected-area", "cable-length", "area"]
    w.cycle_objective()
    strip = w.strip_for(1)
    assert strip.objective == "expected-area" and strip.complete
    sub, _ = winch_positions(w.problem(), w.model.anchors, 1, 50)
    t = strip.positions[0]
    assert strip.values[t].value == evaluate(sub, [t]).value and sub.objective == "expected-area"


def test_a_refused_sweep_is_reported_in_the_panel() -> None:
    model = Model(load_level("one-square"))
    model.add_anchor((100, 0))  # five winches ...
    w = WhatIf(model, mode="thread", step=1000)  # ... but a grid of the four corners only
    w.start_design()
    w.settle()  # the sweep raised on its thread; the panel says why instead of the app crashing
    assert w.result is None and "grid points" in w.panel_lines()[0]
    w.close()


def test_applying_a_design_keeps_the_winch_numbering() -> None:
    model = Model(load_level("paper-fig7"))  # c1 (0, 0), c2 (0, 200), c3 (200, 200), c4 (200, 0)
    w = WhatIf(model, mode="sync")
    from cablebot.core.design import Evaluation
    from cablebot.core.design_search import DesignResult

    moved = ((200.0, 0.0), (0.0, 20.0), (0.0, 200.0), (200.0, 200.0))  # as design_search lists it
    w.result = DesignResult(w.problem(), (Evaluation((), moved, 1.0),), (), (), True, 0.0)
    assert w.apply()
    assert model.anchors == [(0.0, 20.0), (0.0, 200.0), (200.0, 200.0), (200.0, 0.0)]
