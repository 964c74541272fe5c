"""Hovering a cable shows its wraps in the window and the widget (issue 25, Deliver 1: "shown in the
front ends (hover or select)").

The oracle for the corners and angles is the level's own polyline: each interior point must be a
corner of some obstacle (found by scanning the obstacles' points here), and the angle there the
arccos of the two segments' unit vectors -- written apart from ``core.wraps``.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from cablebot.core import Environment, Obstacle, load_level
from cablebot.sandbox.controller.cables import cable_lines, hovered_cable
from cablebot.sandbox.controller.controller import Controller


def expected_wraps(env, cable):
    """``[(obstacle#corner from 1, degrees)]`` along ``cable`` (robot first)."""
    out = []
    for a, b, c in zip(cable, cable[1:], cable[2:]):
        u, v = np.subtract(b, a), np.subtract(c, b)
        ang = math.degrees(math.acos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1, 1)))
        names = [f"{o.id}#{k + 1}" for o in env.obstacles for k, q in enumerate(o.points) if math.dist(q, b) < 1e-9]
        assert len(names) == 1, (b, names)
        out.append((names[0], round(ang, 1)))
    return out


def shown_wraps(lines):
    return [(m[0], float(m[1])) for m in re.findall(r"(\w+#\d+) at \([^)]*\): ([\d.]+) deg", lines[1])]


@pytest.fixture
def fig7():
    c = Controller(load_level("paper-fig7"))
    yield c
    c.close()


def test_hovering_each_cable_of_fig7_shows_its_corners_angles_and_free_segment(fig7):
    c, env = fig7, fig7.model.env
    cables = c.planned_cables()
    assert len(cables) == 4 and sum(len(x) - 2 for x in cables) >= 4  # three cables bend
    for i, cable in enumerate(cables):
        a, b = cable[0], cable[1]
        c.move(((a[0] + 3 * b[0]) / 4, (a[1] + 3 * b[1]) / 4))
        assert c.hovered == i
        lines = c.scene().cable_panel
        assert lines[0] == f"cable b{i + 1}: {str(c.model.words()[i]) or '(empty)'}"
        want, shown = expected_wraps(env, cable), shown_wraps(lines)
        assert [n for n, _ in shown] == [n for n, _ in want]
        assert [d for _, d in shown] == pytest.approx([d for _, d in want], abs=0.051)
        assert want or "no corner" in lines[1]
        total = float(re.search(r"theta ([\d.]+) deg", lines[2])[1]) if want else 0.0
        assert total == pytest.approx(sum(d for _, d in want), abs=0.1) and (want or "wrap angle 0" in lines[2])
        assert f"{math.dist(a, b):.1f} long" in lines[3]
        assert lines[4] == "    crosses no other cable"


def test_no_panel_away_from_the_cables_during_a_drag_or_with_the_cables_hidden(fig7):
    c = fig7
    c.move((199.0, 100.0))  # by the right wall, far from every cable
    assert c.hovered is None and c.scene().cable_panel == ()
    a, b = c.planned_cables()[1][:2]
    c.move(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
    assert c.scene().cable_panel
    c.layers.discard("cables")
    assert c.scene().cable_panel == ()


def test_crossing_cables_name_each_other():
    env = Environment(100, 100, (Obstacle.make("a", [(40, 40), (60, 40), (60, 60), (40, 60)], (50, 50)),))
    cables = [((20.0, 90.0), (80.0, 70.0)), ((70.0, 90.0), (40.0, 60.0), (30.0, 0.0)), ((5.0, 5.0), (5.0, 95.0))]
    assert hovered_cable(cables, (50.0, 80.0), 1.0) == 0
    assert hovered_cable(cables, (50.0, 83.0), 1.0) is None
    lines = cable_lines(env, cables, 1, "a")
    (name, deg), = expected_wraps(env, cables[1])
    assert lines[1] == f"    wraps {name} at (40.0, 60.0): {deg:.1f} deg" and name == "a#4" and 30 < deg < 40
    assert lines[4] == "    crosses b1" and cable_lines(env, cables, 0, "")[4] == "    crosses b2"
    assert cable_lines(env, cables, 2, "")[4] == "    crosses no other cable"


def test_the_window_lists_the_hovered_cable_in_its_side_panel():
    from cablebot.sandbox.app.side import side_sections
    from cablebot.sandbox.app.window import App
    from cablebot.sandbox.render.canvas import RecordingCanvas
    from cablebot.sandbox.render.scene import draw_scene

    app = App(load_level("paper-fig7"), headless=True, recompute="sync", physics=False, panel=True, size=(1280, 720))
    try:
        app.frame([])
        a, b = app.controller.planned_cables()[2][:2]
        x, y = app.view.to_screen(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2))
        x0, y0 = app.split.scene[:2]
        app.frame([app.pg.event.Event(app.pg.MOUSEMOTION, pos=(round((x + x0) * app.zoom), round((y + y0) * app.zoom)),
                                      rel=(0, 0), buttons=(0, 0, 0))])
        scene = app.scene()
        detail = [s.lines for s in side_sections(app, scene) if s.kind == "detail"]
        assert detail and detail[-1][0].startswith("cable b3:") and "b#" in detail[-1][1]
        rec = RecordingCanvas(app.view)
        draw_scene(rec, scene, app.controller.shown_layers())
        assert not rec.in_layer("scenario", "text")  # beside the room, not over it
    finally:
        app.close()


def test_the_widget_redraws_with_the_hovered_cable_in_a_box_over_the_room():
    from cablebot.sandbox.notebook.widget import CablebotWidget
    from cablebot.sandbox.render.canvas import RecordingCanvas
    from cablebot.sandbox.render.scene import draw_scene, make_view

    w = CablebotWidget(load_level("paper-fig7"))
    try:
        a, b = w.controller.planned_cables()[1][:2]
        before = w.draws
        w._on_mouse_move(*w.view.to_screen(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)))
        assert w.draws == before + 1  # the hovered cable changed: redrawn
        scene = w.scene()
        assert scene.cable_panel and scene.cable_panel[0] == "cable b2: a"
        rec = RecordingCanvas(make_view(scene.environment))
        draw_scene(rec, scene, w.controller.shown_layers())
        texts = [call.args.get("text") for call in rec.in_layer("scenario", "text")]
        assert any(t and "a#3" in t for t in texts)
        w._on_mouse_move(*w.view.to_screen(((a[0] + b[0]) / 2 + 0.01, (a[1] + b[1]) / 2)))
        assert w.draws == before + 1  # the same cable: no redraw
    finally:
        w.controller.close()


def test_with_a_friction_the_hover_gives_the_capstan_range_in_numbers(fig7):
    """With the wrench layer's mu set, the panel says e^(+-mu theta) as numbers (it printed
    'T e^(-0.680 mu)' whatever mu the load named)."""
    from cablebot.core import MOVE, Limits

    c = fig7
    c.set_load(Limits(0.0, 100.0), 0.3, MOVE)
    a, b = c.planned_cables()[1][:2]
    c.move(((a[0] + 3 * b[0]) / 4, (a[1] + 3 * b[1]) / 4))
    line = c.scene().cable_panel[2]
    theta = float(re.search(r"\(([\d.]+) rad\)", line)[1])
    lo, hi = (float(x) for x in re.search(r"holds T with ([\d.]+) T \.\. ([\d.]+) T", line).groups())
    assert "mu 0.3" in line and "e^(" not in line
    assert (lo, hi) == pytest.approx((math.exp(-0.3 * theta), math.exp(0.3 * theta)), abs=2e-3)
