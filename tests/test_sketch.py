"""Sketch mode (sandbox/model/sketch.py): ray crossings as they happen, cancellation, pull taut, compare.

The words are checked against :func:`cablebot.core.homotopy.homotopy_word` of the drawn
polyline and the taut end against :func:`cablebot.core.search.shortest_in_class`, both
computed independently of the sketch's incremental record.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.homotopy import homology_vector, homotopy_word
from cablebot.core.level import load_level
from cablebot.core.search import shortest_in_class
from cablebot.core.visibility import VisibilityGraph
from cablebot.sandbox.app.script import app_state, run_script
from cablebot.sandbox.model.sketch import Sketch, Sketchpad, pull_taut

pygame = pytest.importorskip("pygame")

# two-obstacles: a = [40, 70] x [90, 120], ray x = 55 above y = 105; b = [130, 150] x [60, 140],
# ray x = 140 above y = 100.  Crossing a's ray right to left, then b's right to left (after
# going under both), then a's left to right (after going under a again): a b a^-1.
A_B_AINV = [(100, 160), (30, 160), (30, 50), (170, 50), (170, 160), (100, 160), (100, 50),
            (20, 50), (20, 170), (100, 170)]
THERE_AND_BACK = [(100, 160), (30, 160), (100, 160)]


def _drag_steps(points, step=4.0):
    """mouse_down, a mouse_move every ``step`` world units along the polyline, mouse_up."""
    steps = [{"do": "mouse_down", "world": list(points[0])}]
    for p, q in zip(points, points[1:]):
        n = max(1, math.ceil(math.dist(p, q) / step))
        steps += [{"do": "mouse_move", "world": [p[0] + (q[0] - p[0]) * k / n,
                                                 p[1] + (q[1] - p[1]) * k / n]}
                  for k in range(1, n + 1)]
    return steps + [{"do": "mouse_up", "world": list(points[-1])}]


@pytest.fixture
def app():
    from cablebot.sandbox.app.window import App

    a = App(load_level("two-obstacles"), headless=True, size=(600, 600), recompute="sync",
            physics=False)
    yield a
    a.close()


def test_drag_shows_three_badges_word_and_pull_taut_ends_on_shortest_path(app, tmp_path):
    run_script(app, [{"do": "key", "key": "w"}, *_drag_steps(A_B_AINV)])
    sk = app_state(app)["sketch"]["sketches"][-1]
    assert [b["letter"] for b in sk["badges"]] == ["a", "b", "a^-1"]
    assert [b["number"] for b in sk["badges"]] == [1, 2, 3]
    assert sk["raw"] == "a b a^-1" and sk["reduced"] == "a b a^-1"
    drawn = [tuple(p) for p in sk["points"]]
    assert sk["reduced"] == str(homotopy_word(drawn, app.model.env))
    assert sk["homology"] == [0, 1] == homology_vector(drawn, app.model.env).tolist()
    # badges sit on the rays, above their representative points
    for b, x in zip(sk["badges"], (55, 140, 55)):
        assert b["point"][0] == pytest.approx(x) and b["point"][1] > 100
    run_script(app, [{"do": "key", "key": "t"}])
    assert "pulling taut" in app.message and "a b a^-1" in app.message
    run_script(app, [{"do": "wait", "frames": 150},
                     {"do": "screenshot", "path": str(tmp_path / "taut.png")}])
    taut = app_state(app)["sketch"]["taut"]
    assert taut["index"] == taut["frames"] - 1
    assert set(taut["words"]) == {"a b a^-1"}
    assert all(b <= a + 1e-6 for a, b in zip(taut["lengths"], taut["lengths"][1:]))
    best = shortest_in_class(VisibilityGraph(app.model.env), drawn[0], drawn[-1], "a b a^-1")
    assert [c for p in taut["shown"] for c in p] == pytest.approx([c for p in best.points for c in p])
    assert taut["lengths"][-1] == pytest.approx(best.length)
    assert taut["lengths"][0] > 1.5 * best.length


def test_there_and_back_shows_the_cancellation(app):
    run_script(app, [{"do": "key", "key": "w"}, *_drag_steps(THERE_AND_BACK)[:-1]])
    sk = app_state(app)["sketch"]["sketches"][-1]
    assert sk["raw"] == "a a^-1" and sk["reduced"] == "(empty)"
    assert sk["cancellations"] == [[1, 2]]
    assert "crossing 2 (a^-1) cancels crossing 1 (a)" in app.message
    calls = _recorded(app)
    texts = [c.args["text"] for c in calls if c.op == "text"]
    assert "1" in texts and "2" in texts and "(a)" in texts and "(a^-1)" in texts
    assert any("raw a a^-1 (2 cancels 1)  ->  reduced (empty)" in t for t in texts)


def _recorded(app):
    from cablebot.sandbox.render.canvas import RecordingCanvas
    from cablebot.sandbox.render.scene import draw_scene

    canvas = RecordingCanvas(app.view)
    draw_scene(canvas, app.scene(), app.layers)
    return canvas.in_layer("sketch")


def test_compare_homologous_but_not_homotopic(app):
    """The commutator a b a^-1 b^-1 against the empty word: same H-signature, other class."""
    start, end = (100, 170), (100, 180)
    commutator = [start, (30, 170), (30, 50), (170, 50), (170, 165), (100, 165), (100, 50),
                  (20, 50), (20, 175), (175, 175), (175, 40), (100, 40), end]
    straight = [start, end]
    run_script(app, [{"do": "key", "key": "w"}, *_drag_steps(commutator), *_drag_steps(straight),
                     {"do": "key", "key": "c"}])
    words = [s["reduced"] for s in app_state(app)["sketch"]["sketches"]]
    assert words == ["a b a^-1 b^-1", "(empty)"]
    assert "not homotopic" in app.message and "same H-signature" in app.message
    cmp = app.model.sketch.compare()
    assert cmp.same_ends and not cmp.same_class and cmp.same_homology


def test_step_into_an_obstacle_is_refused():
    env = load_level("two-obstacles").environment
    pad = Sketchpad(lambda: env)
    pad.begin((20, 100))
    assert pad.draw_to((60, 100)) == [] and pad.sketches[-1].points == [(20.0, 100.0)]
    assert "obstacle" in pad.message


def test_the_scene_changing_clears_sketches():
    level = load_level("two-obstacles")
    from cablebot.sandbox.model.model import Model

    m = Model(level)
    m.sketch.begin((100, 160))
    m.sketch.draw_to((30, 160))
    m.sketch.end()
    m.move_obstacle("b", 0, -5)
    m.sketch.sync()
    assert m.sketch.sketches == [] and "scene changed" in m.sketch.message


ENV = Environment(100, 100, (Obstacle.make("a", [(20, 40), (35, 40), (35, 55), (20, 55)], (27, 47)),
                             Obstacle.make("b", [(60, 30), (75, 30), (75, 50), (60, 50)], (68, 40))))


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(2, 98), st.floats(2, 98)), min_size=2, max_size=7))
def test_incremental_words_match_homotopy_word_and_taut_keeps_them(pts):
    """Any free polyline: the sketch's reduced word and H-signature are the polyline's, and
    every pull-taut frame has that word, the lengths never grow, the end is shortest_in_class."""
    g = VisibilityGraph(ENV)
    pts = [p for p in pts if ENV.contains_free(p)]
    if len(pts) < 2 or not all(g.visible(p, q) for p, q in zip(pts, pts[1:])) or pts[0] == pts[-1]:
        return
    sk = Sketch(ENV, [pts[0]])
    for p in pts[1:]:
        sk.extend(p)
    assert sk.word == homotopy_word(pts, ENV)
    assert list(sk.homology()) == homology_vector(pts, ENV).tolist()
    frames = pull_taut(sk, g, n=8)
    assert set(frames.words) == {sk.word}
    assert all(b <= a + 1e-6 for a, b in zip(frames.lengths, frames.lengths[1:]))
    assert frames.lengths[-1] == pytest.approx(shortest_in_class(g, pts[0], pts[-1], sk.word).length)


def test_sketch_mode_leaves_out_workspaces_and_cables(app):
    from cablebot.sandbox.render.canvas import RecordingCanvas

    app.canvas = RecordingCanvas(app.view)
    app.draw()
    assert app.canvas.in_layer("workspaces") and app.canvas.in_layer("cables")
    run_script(app, [{"do": "key", "key": "w"}])
    app.canvas = RecordingCanvas(app.view)
    app.draw()
    assert not app.canvas.in_layer("workspaces") and not app.canvas.in_layer("cables")
    assert app.canvas.in_layer("rays") and app.canvas.in_layer("sketch")
