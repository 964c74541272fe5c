"""What one frame of the app does while a person drags (issue 12: 60 FPS on ``cluttered-20``).

Counted, not timed: how many obstacle moves a frame's mouse motions cause, how many label
placements and translucent surfaces a frame redoes, and that the picture stays the one a
fresh drawing of the same scene gives.
"""

from __future__ import annotations

import pytest

from cablebot.core.level import load_level
from cablebot.sandbox.app.script import _mouse

pygame = pytest.importorskip("pygame")


def _px(app, p):
    return tuple(round(v) for v in app.view.to_screen(p))


def test_a_frames_motions_move_the_dragged_obstacle_once(make_app, monkeypatch):
    """A window delivers several motions a frame: only the last moves the obstacle, and it
    ends where one motion to that point puts it."""
    from cablebot.sandbox.model.model import Model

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


def _fresh(app):
    """The app's frame drawn from scratch on a new surface (no backdrop kept)."""
    from cablebot.sandbox.model.sketch import SKETCH_HIDES
    from cablebot.sandbox.render.canvas import PygameCanvas
    from cablebot.sandbox.render.scene import draw_scene

    surface = pygame.Surface(app.screen.get_size())
    layers = app.layers - SKETCH_HIDES if app.sketching else app.layers
    draw_scene(PygameCanvas(surface, app.view), app.scene(), layers)
    return pygame.image.tobytes(surface, "RGB")


def _drawn(app):
    app.draw()
    return pygame.image.tobytes(app.screen, "RGB")


def _key(app, name, mod=0):
    return app.pg.event.Event(app.pg.KEYDOWN, key=app.pg.key.key_code(name), mod=mod)


def test_backdrop_is_kept_while_only_the_obstacle_moves_and_redrawn_when_it_changes(make_app, monkeypatch):
    """The room and the workspaces are copied from the last frame while a drag waits for its
    result, and drawn again when a result arrives, after an undo, a layer switched, another
    workspace chosen, or a new view; every frame equals a fresh drawing of its scene."""
    app = make_app(load_level("paper-fig7"))
    app.frame([])
    n = app.backdrop.redraws
    assert _drawn(app) == _fresh(app) and app.backdrop.redraws == n
    monkeypatch.setattr(app.model, "poll", lambda: False)  # the worker's result is on its way
    app.frame([_mouse(app, "mouse_down", _px(app, (35.0, 125.0)))])
    for k in range(1, 4):
        app.frame([_mouse(app, "mouse_move", _px(app, (35.0, 125.0 + 4 * k)))])
        assert app.model.pending and _drawn(app) == _fresh(app)
    assert app.backdrop.redraws == n + 1  # once: the highlight turned dashed (pending)
    app.frame([_mouse(app, "mouse_up", _px(app, (35.0, 137.0)))])
    monkeypatch.undo()
    steps = [app.model.settle,  # the result arrived
             lambda: app.handle(_key(app, "z", app.pg.KMOD_CTRL)),  # undo
             lambda: app.handle(_key(app, "1")),  # the workspaces layer off
             lambda: app.handle(_key(app, "1")),  # and on again
             lambda: app.handle(_key(app, "tab")),  # another workspace highlighted
             lambda: app.handle(_key(app, "1")),  # the workspaces layer off again
             lambda: app.handle(_key(app, "w"))]  # sketch mode: a new view (room for its panel)
    for k, step in enumerate(steps):
        before = app.backdrop.redraws
        picture = _drawn(app)
        step()
        app.model.settle()
        assert _drawn(app) != picture and app.backdrop.redraws == before + 1, k
        assert _drawn(app) == _fresh(app) and app.backdrop.redraws == before + 1, k


def test_dashed_segments_from_sprites_set_the_pixels_drawing_them_sets(monkeypatch):
    """A dashed segment (a ray) is blitted from a sprite drawn once: the pixels must be those
    its dashes give drawn directly, for any position, width and colour (translucent ones and
    segments at the top left edge are drawn directly)."""
    import random

    from cablebot.sandbox.render.canvas import PygameCanvas
    from cablebot.sandbox.render.view import View

    rnd = random.Random(5)
    view = View(200, 200, (300, 300), margin=20)
    sprite, direct = (PygameCanvas(pygame.Surface((300, 300)), view) for _ in range(2))
    monkeypatch.setattr(direct, "_blit_dashes", lambda *a: False)
    for _ in range(60):
        a = (rnd.uniform(-5, 205), rnd.uniform(-5, 205))
        b = (a[0], rnd.uniform(-5, 205)) if rnd.random() < 0.6 else (rnd.uniform(-5, 205), rnd.uniform(-5, 205))
        color = rnd.choice([(200, 30, 30), (30, 90, 200, 255), (20, 140, 60, 120)])
        width = rnd.choice([1, 2, 3])
        for c in (sprite, direct):
            c.polyline([a, b], color, width=width, dashed=True)
    assert pygame.image.tobytes(sprite.surface, "RGB") == pygame.image.tobytes(direct.surface, "RGB")
    assert len(sprite._sprites) > 30  # most were blitted


def test_rays_are_not_redrawn_dash_by_dash_while_dragging(make_app, monkeypatch):
    """Once a frame has drawn them, the rays of the obstacles not dragged cost a blit each:
    only the dragged obstacle's ray is drawn dash by dash on the next frame."""
    app = make_app(load_level("paper-fig7"))
    monkeypatch.setattr(app.model, "poll", lambda: False)  # no result: the backdrop is kept
    app.frame([_mouse(app, "mouse_down", _px(app, (35.0, 125.0)))])
    app.frame([_mouse(app, "mouse_move", _px(app, (35.0, 128.0)))])
    from cablebot.sandbox.render import canvas

    dashed = []
    real = canvas._dash_list
    monkeypatch.setattr(canvas, "_dash_list", lambda a, b: dashed.append((a, b)) or real(a, b))
    app.frame([_mouse(app, "mouse_move", _px(app, (35.0, 131.0)))])
    x = app.view.to_screen(app.model.env.obstacle("a").rep)[0]
    assert dashed == [((x, dashed[0][0][1]), (x, dashed[0][1][1]))]  # the dragged ray alone
