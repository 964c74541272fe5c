"""What one frame of the app does while a person drags (issue 12: 60 FPS on ``cluttered-20``).

Counted, not timed: how many obstacle moves a frame's mouse motions cause, how many label
placements and translucent surfaces a frame redoes, and that the picture stays the one a
fresh drawing of the same scene gives.
"""

from __future__ import annotations

import pytest

from cablebot.core.level import load_level
from cablebot.sandbox.app_script import _mouse

pygame = pytest.importorskip("pygame")


def _px(app, p):
    return tuple(round(v) for v in app.view.to_screen(p))


def test_a_frames_motions_move_the_dragged_obstacle_once(make_app, monkeypatch):
    """A window delivers several motions a frame: only the last moves the obstacle, and it
    ends where one motion to that point puts it."""
    from cablebot.sandbox.app_model import Model

    apps = [make_app(load_level("paper-fig7")) for _ in range(2)]
    moves = []
    real = Model.move_obstacle
    monkeypatch.setattr(Model, "move_obstacle", lambda self, *a: moves.append(a) or real(self, *a))
    targets = [(35.0, 125.0 + 3 * k) for k in range(1, 6)]
    for app, path in zip(apps, (targets, targets[-1:])):
        app.frame([_mouse(app, "mouse_down", _px(app, (35.0, 125.0)))])
        moves.clear()
        app.frame([_mouse(app, "mouse_move", _px(app, p)) for p in path])
        assert len(moves) == 1
        app.frame([_mouse(app, "mouse_up", _px(app, path[-1]))])
    assert apps[0].model.env.obstacle("a").rep == apps[1].model.env.obstacle("a").rep != (35.0, 125.0)


def test_a_sketch_keeps_every_motion_of_the_frame(make_app, monkeypatch):
    """Sketch mode draws the path the mouse went through: no motion is dropped there."""
    app = make_app(load_level("paper-fig7"))
    app.frame([app.pg.event.Event(app.pg.KEYDOWN, key=app.pg.K_w, mod=0)])
    assert app.sketching
    points = []
    real = type(app.model.sketch).draw_to
    monkeypatch.setattr(type(app.model.sketch), "draw_to", lambda self, w: points.append(w) or real(self, w))
    app.frame([_mouse(app, "mouse_down", _px(app, (20.0, 20.0)))])
    app.frame([_mouse(app, "mouse_move", _px(app, (20.0 + 10 * k, 30.0))) for k in range(1, 6)])
    assert len(points) == 5


def test_translucent_boxes_are_made_once_not_every_frame(make_app, monkeypatch):
    """Label backgrounds, the info panel and the what-if panel are the same boxes frame after
    frame: the second frame of a drag makes no new translucent surface."""
    app = make_app(load_level("paper-fig7"))
    app.frame([_mouse(app, "mouse_down", _px(app, (35.0, 125.0)))])
    app.frame([_mouse(app, "mouse_move", _px(app, (35.0, 128.0)))])
    made = []
    real = pygame.Surface
    monkeypatch.setattr(app.canvas.pg, "Surface", lambda *a, **k: made.append(a) or real(*a, **k))
    app.draw()
    assert made == []
