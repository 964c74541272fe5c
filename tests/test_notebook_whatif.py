"""The notebook widget's what-ifs, driven through its controls and simulated canvas mouse events:
scenario playback (§IV-C, checked against Table I of the paper), the drag what-if (checked
against the free-group revision), the heat strip of a dragged winch and the design panel
(checked against :mod:`cablebot.core.design`'s own evaluation of each position)."""

from __future__ import annotations

import pytest

from cablebot.core.design import DesignProblem, evaluate, wall_parameter, winch_positions
from cablebot.core.freegroup import Word
from cablebot.core.level import load_level
from cablebot.core.revision import revise
from tests.test_scenario_play import TABLE_I, TABLE_I_CURRENT, expected_announcement, paper

pytest.importorskip("ipywidgets")
pytest.importorskip("ipycanvas")
pytest.importorskip("pygame")


def _words(w):
    return w.model.scenario.state_dict()["words"]


@pytest.mark.parametrize("name", ["P1", "P3"])
def test_scenario_controls_step_through_table_i(make_widget, name) -> None:
    """Pick a scenario, press play, then 'stage ▶': each stage's words are Table I's row."""
    w = make_widget("paper-fig10")
    labels = [label for label, _ in w.scenario_picker.options]
    assert labels == ["all scenarios", "P1", "P2", "P3"]
    w.scenario_picker.value = labels.index(name)
    w.scenario_play_button.click()
    sp = w.model.scenario
    assert sp is not None and [sp.all_scenarios[k].name for k in sp.chosen] == [name]
    assert _words(w) == [paper(x) for x in TABLE_I_CURRENT]
    for mover, along, table in TABLE_I[name]:
        w.stage_next_button.click()
        assert sp.paused and _words(w) == [paper(x) for x in table]
        assert sp.state_dict()["stages"][-1] == expected_announcement(mover, along)
        assert w.scene().scenario is not None and w.scene().workspaces[0].words == tuple(sp.frame().boundary.words)
    assert "scenarios paused" in w.status.value and w.scenario_clock.value == pytest.approx(sp.t, abs=0.03)
    w.scenario_clock.value = 0.0  # the scrub slider
    assert sp.t == 0 and _words(w) == [paper(x) for x in TABLE_I_CURRENT]
    w.stage_back_button.click()
    assert sp.t == 0
    w.scenario_picker.value = labels.index("P2")  # another pick while playing plays it
    assert w.model.scenario is not sp and w.model.scenario.chosen == (1,)
    w.scenario_stop_button.click()
    assert w.model.scenario is None and w.scene().scenario is None


def test_scripted_scenarios_play_to_the_end_and_an_edit_stops_them(make_widget) -> None:
    w = make_widget("paper-fig10")
    sp = w.play_scenarios([1])  # P2, by index
    assert w.scenario_picker.label == "P2"
    w.run_scenarios(sp.duration + 1)
    assert sp.finished and sp.state_dict()["phase"] == "expectation"
    assert w.png().startswith(b"\x89PNG")
    w.key(".")  # while scenarios play, '.' steps stages instead of growing an obstacle
    assert w.model.env.obstacle("a").polygon.area == load_level("paper-fig10").environment.obstacle("a").polygon.area
    w.scrub(0)
    w.move("g", 0, -5)
    assert w.model.scenario is None and "scenarios stopped" in w.message
    w.add_task((60, 60))
    w.play_scenarios()
    w.plan()  # a tour and the scenarios never play at once (as in the app)
    assert w.model.scenario is None and w.playback is not None
    w.play_scenarios()
    assert w.playback is None


def test_dragging_an_obstacle_on_the_canvas_lists_its_stages(make_widget) -> None:
    """Mouse down on a, drag it over b and across the rays of b and g (P1): the drag panel
    lists both stages and the words the revision gives; the release leaves a message."""
    w = make_widget("paper-fig10")
    to = w.view.to_screen
    before = w.words()
    w.mouse_down(*to((35, 125)))
    assert w.model.drag_whatif is not None
    for p in [(35, 150), *[(35 + 5 * i, 150) for i in range(1, 23)]]:
        w.mouse_move(*to(p))
    panel = list(w.scene().drag_panel)
    assert panel[0] == "dragging a: 2 stage(s)"
    want = str(revise(revise(Word.parse(before[1]), "a", "b^-1"), "a", "g^-1"))
    assert panel[4].split(" | ")[1] == want
    w.mouse_up()
    assert w.scene().drag_panel == () and "2 stage(s)" in w.message


def test_dragging_a_winch_shows_the_planners_heat_strip(make_widget) -> None:
    """Press on winch c2: its strip holds the planner's value of every position (oracle: a
    direct :func:`cablebot.core.design.evaluate` of each), the best marked; release drops it."""
    w = make_widget("three-winches")
    w.whatif.step = 10
    w.mouse_down(*w.view.to_screen(w.model.anchors[1]))
    w.whatif.settle()
    w.mouse_move(*w.view.to_screen((0, 140)))
    strip = w.scene().strip
    assert strip is not None and strip.anchor == 1 and strip.complete
    sub, ts = winch_positions(DesignProblem.from_level(w.level), w.level.anchors, 1, 10)
    want = {t: evaluate(sub, [t]).value for t in ts}
    assert strip.best().value == max(v for v in want.values() if v is not None) == 20000
    w.mouse_up()
    assert w.scene().strip is None and w.model.anchors[1] == (0.0, 140.0)
    kept = w.show_strip(0)  # a script keeps one on screen
    assert kept.complete and w.scene().strip is kept


def test_design_panel_buttons_find_choose_and_apply(make_widget) -> None:
    w = make_widget("three-winches")
    w.whatif.step, w.whatif.top = 25, 3
    w.design_button.click()
    r = w.whatif.result
    assert r is not None and "best 3 designs" in w.design_html.value and len(w.design_picker.options) == 3
    w.design_picker.value = 1
    assert w.whatif.chosen == 1 and w.png().startswith(b"\x89PNG")
    w.apply_button.click()
    w.settle()
    chosen = r.best[1]
    assert set(w.model.anchors) == set(chosen.anchors) and w.design_html.value == ""
    problem = w.whatif.problem()
    free = [wall_parameter(a, 200, 200) for a in w.model.anchors]
    assert evaluate(problem, free).value == chosen.value == w.workspaces[0].area == 20000
    assert w.undo() and tuple(w.model.anchors) == w.level.anchors
    assert w.cycle_objective() == "cable-length"  # no tasks, no scenarios: area, then cable length
    assert w.objective_button.description == "objective: cable-length" and w.whatif.result is None


def test_in_a_kernel_the_scenarios_play_and_the_strip_fills_in_on_timers(make_widget) -> None:
    """With a running event loop (a kernel) nothing waits: timers advance the clock and pick
    up the strip's cells as the worker thread scores them, redrawing the canvas each time."""
    import asyncio

    async def main() -> None:
        w = make_widget("three-winches")
        w.whatif.step = 10
        w.mouse_down(*w.view.to_screen(w.model.anchors[1]))
        draws = w.draws
        for _ in range(500):
            if w.whatif.strip.complete:
                break
            await asyncio.sleep(0.01)
        await asyncio.sleep(0.1)
        assert w.whatif.strip.complete and w.draws > draws  # the poll timer redrew with the cells
        w.mouse_up()
        w.whatif.step = 25
        settle, w.whatif.settle = w.whatif.settle, lambda: pytest.fail("the design button waited")
        w.design_button.click()  # returns at once; the sweep's result arrives on the timer
        w.whatif.settle = settle
        assert w.whatif.panel_open
        for _ in range(1000):
            if w.whatif.result is not None:
                break
            await asyncio.sleep(0.01)
        await asyncio.sleep(0.1)
        assert w.whatif.result.best[0].value == 20000 and "best 5 designs" in w.design_html.value
        s = make_widget("paper-fig10")
        sp = s.play_scenarios(["P1"])
        draws = s.draws
        await asyncio.sleep(0.3)
        assert not sp.paused and sp.t > 0 and s.draws > draws  # the timer advanced and redrew
        s.scenario_clock.value -= s.scenario_clock.step
        assert not sp.paused  # a late echo from the browser of the clock it was shown
        s.scenario_clock.value = 0.0
        assert sp.paused and sp.t == 0  # a person's scrub
        s.scenario_play_button.click()  # play on from there
        await asyncio.sleep(0.2)
        assert not sp.paused and sp.t > 0
        s.scenario_play_button.click()  # pause
        t = sp.t
        await asyncio.sleep(0.1)
        assert sp.paused and sp.t == t

    asyncio.run(main())
