"""Honest topology in the app (issue 14, item 5) and one numbering from 1 (docs/design.md §3).

A cable cannot change class without moving: the app refuses a tour in a workspace other than
the cables' own instead of re-winding them silently; the highlight follows the cables' own
workspace whenever it is listed again; a tour leaves the robot where it ends; the status line
says what the last action did, and names L once.
"""

from __future__ import annotations

import pytest

from cablebot.core.level import load_level, parse_level
from cablebot.sandbox.app.script import app_state, run_script
from tests.scenes import SQUARE

pygame = pytest.importorskip("pygame")


def test_space_in_another_workspace_is_refused_and_the_cables_keep_their_words(make_app):
    app = make_app(load_level("two-obstacles"))
    before = app_state(app)
    assert before["selected"] == app.model.own == 0
    run_script(app, [{"do": "key", "key": "tab"}, {"do": "key", "key": "space"}])
    after = app_state(app)
    assert app.playback is None and "tour" not in after
    assert after["cable_words"] == before["cable_words"]
    assert "no tour in workspace #2" in app.message and "tab to #1" in app.message
    assert "cannot change class without moving" in app.message
    run_script(app, [{"do": "key", "key": "tab", "mod": "shift"}, {"do": "key", "key": "space"}])
    assert app.playback is not None and "tour:" in app.message


def test_highlight_follows_the_cables_own_workspace_when_it_is_listed_again(make_app):
    app = make_app(load_level("paper-fig7"))
    run_script(app, [{"do": "drag", "from": [35, 125], "to": [100, 170], "steps": 20},
                     {"do": "wait", "until": "idle"}])
    assert app.model.own is None
    for _ in range(12):  # raise L until the deformed own boundary fits again
        run_script(app, [{"do": "key", "key": "]"}, {"do": "wait", "until": "idle"}])
        if app.model.own is not None:
            break
    assert app.model.own is not None
    assert app.model.selected == app.model.own
    from cablebot.sandbox.render.scene import _workspace_line

    assert "(the cables' own)" in _workspace_line(app.scene())


def test_highlight_follows_the_own_workspace_through_a_drag_across_a_ray(make_app):
    """Dragging a over b's ray changes the cables' words, so their own workspace is another
    entry of the list: the highlight goes with it (L raised so that it stays listed)."""
    app = make_app(load_level("paper-fig10"))
    app.model.set_limit(1400)
    app.model.settle()
    own0 = app.model.own
    assert own0 is not None and app.model.selected == own0
    words0 = app_state(app)["cable_words"]
    run_script(app, [{"do": "drag", "from": [35, 125], "to": [35, 150], "steps": 4},
                     {"do": "drag", "from": [35, 150], "to": [115, 150], "steps": 12},
                     {"do": "wait", "until": "idle"}])
    assert app_state(app)["cable_words"] != words0
    assert app.model.own is not None and app.model.own != own0
    assert app.model.selected == app.model.own


def test_after_a_tour_the_state_is_the_tours_end(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "key", "key": "space"}, {"do": "wait", "frames": 40}])
    pb = app.playback
    end = pb.sample()
    words = [str(c.word) for c in end.cables]
    run_script(app, [{"do": "key", "key": "escape"}])
    assert app.playback is None and "tour stopped" in app.message
    assert app.model.robot == pytest.approx(end.robot)
    assert app.model.robot != pytest.approx(tuple(SQUARE["robot"]))
    assert app_state(app)["cable_words"] == words
    # an edit now starts from there, not from before the tour
    run_script(app, [{"do": "mouse_down", "world": list(app.model.tasks[0]), "button": 3}])
    assert app.model.robot == pytest.approx(end.robot) and "removed task t1" in app.message


def test_an_edit_during_a_tour_keeps_the_robot_where_it_was(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "key", "key": "space"}, {"do": "wait", "frames": 30}])
    here = app.playback.sample().robot
    run_script(app, [{"do": "mouse_down", "world": [30, 150]}, {"do": "mouse_up", "world": [30, 150]}])
    assert app.playback is None and app.model.robot == pytest.approx(here)
    assert "tour stopped" in app.message and "added task t3" in app.message


def test_status_describes_the_last_action_and_names_l_once(make_app):
    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "mouse_down", "world": [100, 199]}, {"do": "mouse_up", "world": [100, 199]}])
    assert app.message.startswith("added anchor")
    a = app.model.anchors[2]
    run_script(app, [{"do": "drag", "from": list(a), "to": [a[0] - 30, a[1]], "steps": 5}])
    assert app.message.startswith("moved anchor c3 to")
    run_script(app, [{"do": "key", "key": "]"}])
    status = app.status()
    assert status.count("L ") == 1 and status.startswith("L 1050")
    assert app.message == "raised the length limit by 5%"
    run_script(app, [{"do": "key", "key": "tab"}])
    assert app.message.startswith("selected workspace #")


def test_cli_numbering_counts_from_one(capsys):
    from cablebot.sandbox.cli import main

    assert main(["tour", "paper-fig15", "--workspace", "1"]) == 0
    out = capsys.readouterr().out
    first = out.splitlines()[0]
    assert first.startswith("workspace #1")
    order = out.splitlines()[1].split()[1:]
    assert order and all(t.startswith("t") and int(t[1:]) >= 1 for t in order)
    assert sorted(int(t[1:]) for t in order) == list(range(1, len(order) + 1))
    import json

    assert main(["tour", "paper-fig15", "--workspace", "1", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["workspace"] == 0 and sorted(doc["order"]) == list(range(len(order)))


def test_render_workspace_flag_counts_from_one(tmp_path, capsys):
    from cablebot.sandbox.cli import main

    assert main(["render", "two-obstacles", "--workspace", "0", "-o", str(tmp_path / "x.png")]) == 2
    assert "numbered from #1" in capsys.readouterr().err
    assert main(["render", "two-obstacles", "--workspace", "7", "-o", str(tmp_path / "x.png")]) == 2
    assert "--workspace 7: the level has 6 valid workspaces (#1 .. #6)" in capsys.readouterr().err
    from cablebot.sandbox.controller.scene import level_scene
    from cablebot.sandbox.render.scene import _workspace_line

    scene = level_scene(load_level("two-obstacles"), workspace=6 - 1)
    assert _workspace_line(scene).startswith("workspace #6/6")


def test_help_fits_a_small_window(make_app):
    from cablebot.sandbox.app.window import HELP
    from cablebot.sandbox.render.canvas import RecordingCanvas

    app = make_app(parse_level(SQUARE))
    run_script(app, [{"do": "key", "key": "h"}])
    app.canvas = RecordingCanvas(app.view)
    app.draw()
    texts = [c for c in app.canvas.calls if c.op == "text" and c.args["screen"] and c.args["pos"][0] == 60]
    assert len(texts) == len(HELP) + 1
    assert max(t.args["pos"][1] + t.args["size"] for t in texts) <= 600


@pytest.mark.parametrize("method", ["held-karp", "reference"])
def test_unreachable_tasks_are_named_from_t1(method):
    """A workspace graph where task vertex 3 has no edges: the message names t2, not 1."""
    from cablebot.core.errors import NoPathError
    from cablebot.core.motion import WorkspaceGraph
    from cablebot.core.tour import tour_search

    pts = ((0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (5.0, 5.0))
    adj = (((1, 1.0),), ((0, 1.0), (2, 1.0)), ((1, 1.0),), ())
    g = WorkspaceGraph(pts, adj, (0, 0, 2, 3))
    with pytest.raises(NoPathError, match=r"^tasks t2 cannot be reached inside the workspace$"):
        tour_search(g, 0, 0, [2, 3], method=method)
