"""Sketch mode and lessons in the notebook widget (issue 14), driven by simulated canvas mouse
events and its buttons; words checked against :func:`homotopy_word` / :func:`homology_vector`,
pull taut against :func:`shortest_in_class`, lesson steps against their checks."""

from __future__ import annotations

import pytest

from cablebot.core.homotopy import homology_vector, homotopy_word
from cablebot.core.search import shortest_in_class
from cablebot.core.visibility import VisibilityGraph
from tests.lesson_course import A_LEFT, A_RIGHT, A_THEN_B_INVERSE, B_THEN_A
from tests.test_sketch import A_B_AINV, THERE_AND_BACK

pytest.importorskip("ipywidgets")
pytest.importorskip("ipycanvas")
pytest.importorskip("pygame")


def _mouse_drag(w, points, step=4.0):
    """Canvas pixel events along the world polyline, as the browser sends them."""
    to = w.view.to_screen
    w.mouse_down(*to(points[0]))
    for p, q in zip(points, points[1:]):
        n = max(1, int(((q[0] - p[0]) ** 2 + (q[1] - p[1]) ** 2) ** 0.5 // step))
        for k in range(1, n + 1):
            w.mouse_move(*to((p[0] + (q[0] - p[0]) * k / n, p[1] + (q[1] - p[1]) * k / n)))
    w.mouse_up()


def test_canvas_sketch_shows_badges_word_and_pulls_taut(make_widget):
    w = make_widget("two-obstacles", size=500)
    before = [tuple(map(tuple, o.points)) for o in w.model.env.obstacles]
    w.sketch_toggle.value = True  # the button, as a person clicks it
    assert w.sketching
    _mouse_drag(w, A_B_AINV)
    sk = w.model.sketch.state()["sketches"][-1]
    assert [b["letter"] for b in sk["badges"]] == ["a", "b", "a^-1"]
    drawn = [tuple(p) for p in sk["points"]]
    assert sk["raw"] == "a b a^-1" == str(homotopy_word(drawn, w.model.env))
    assert sk["homology"] == homology_vector(drawn, w.model.env).tolist()
    w.taut_button.click()  # no kernel loop: the animation ends at once
    taut = w.model.sketch.state()["taut"]
    best = shortest_in_class(VisibilityGraph(w.model.env), drawn[0], drawn[-1], "a b a^-1")
    assert set(taut["words"]) == {"a b a^-1"}
    assert taut["lengths"][-1] == pytest.approx(best.length)
    # in sketch mode the mouse draws: no obstacle moved under the drag
    assert [tuple(map(tuple, o.points)) for o in w.model.env.obstacles] == before


def test_canvas_there_and_back_cancels_and_compare(make_widget):
    w = make_widget("two-obstacles", size=500)
    w.key("w")
    _mouse_drag(w, THERE_AND_BACK)
    sk = w.model.sketch.state()["sketches"][-1]
    assert sk["raw"] == "a a^-1" and sk["reduced"] == "(empty)"
    w.clear_sketches()
    w.sketch_path([A_B_AINV[0], A_B_AINV[-1]])  # straight: the empty word
    w.sketch_path(A_B_AINV)
    assert w.compare() == "different classes ((empty) vs a b a^-1) and different H-signatures"
    w.key("w")
    assert not w.sketching


def test_lesson_steps_met_from_the_canvas(make_widget):
    w = make_widget("lesson-1-words", size=500)
    w.set_sketching(True)
    _mouse_drag(w, A_LEFT)
    assert "step 1 done" in w.message
    for path in (A_RIGHT, A_THEN_B_INVERSE, B_THEN_A):
        _mouse_drag(w, path)
    assert w.model.lesson.finished and "lesson complete" in w.message


def test_sketch_mode_keeps_the_widgets_room_and_writes_the_words_under_the_canvas(make_widget):
    """Issue 22: pressing "sketch a path" does not shrink or move the room on the canvas; the
    sketches' words go beside it (under the tabs) (each in its sketch's colour), not over the room."""
    import contextlib

    from cablebot.sandbox.render.canvas import RecordingCanvas

    w = make_widget("lesson-1-words", size=560)
    corners = [(0, 0), (200, 200)]
    before = [w.view.to_screen(p) for p in corners]
    w.sketch_toggle.value = True
    assert w.sketching
    _mouse_drag(w, A_LEFT)
    assert [w.view.to_screen(p) for p in corners] == before, "sketch mode moved the room"
    assert "sketch 1: raw a" in w.detail.value and "rgb(40, 50, 170)" in w.detail.value
    rec = RecordingCanvas(w.view)
    rec.frame = contextlib.nullcontext  # the HTML canvas's batch, not needed to record
    w.painter = rec
    w.redraw()
    texts = [c.args["text"] for c in rec.calls if c.op == "text"]
    assert texts and not [t for t in texts if t.startswith("sketch 1")], "the words are drawn on the canvas"
    # the lesson's band (under the title) covers no ray letter, anchor or label of the room
    from cablebot.sandbox.render.labels import overlap
    from tests.test_labels import _boxes

    labels, markers = _boxes(rec)
    bands = [c.args["rect"] for c in rec.calls if c.op == "panel" and c.layer == "info"]
    assert any(y > 28 for _x, y, _w, _h in bands), "the lesson's band is drawn"
    for x, y, bw, bh in bands:
        for rect, call in labels + markers:
            what = call.args.get("text", call.op)
            assert overlap(rect, (x, y, x + bw, y + bh)) == 0, f"the band at y={y} covers {what!r}"
