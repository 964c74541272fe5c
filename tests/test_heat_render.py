"""The heat map of the capacity margin through the renderer (issue 25: the ``wrench`` layer)."""

from __future__ import annotations

import pytest
import shapely

from cablebot.core import Limits, WorkspaceMotion, boundary_from_cables, load_force, load_level, wrench_feasible_map
from cablebot.sandbox.cli import main
from cablebot.sandbox.render.backdrop import Backdrop
from cablebot.sandbox.render.canvas import PygameCanvas, RecordingCanvas
from cablebot.sandbox.render.heat import NOT_HELD, heat_of
from cablebot.sandbox.render.scene import DEFAULT_LAYERS, Scene, draw_scene, legend, make_view

WITH_HEAT = DEFAULT_LAYERS | {"wrench"}


@pytest.fixture(scope="module")
def fig7_heat():
    lv = load_level("paper-fig7")
    b = boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables)
    ws = WorkspaceMotion.of(lv.environment, b)
    fmap = wrench_feasible_map(ws, Limits(1.0, 100.0, load_force(10.0, (0.0, -9.81))), step=4.0)
    return lv, b, ws, fmap, heat_of(fmap, ws.polygon)


def test_heat_cells_tile_the_workspace_and_the_held_ones_its_feasible_part(fig7_heat):
    _, b, _, fmap, heat = fig7_heat
    area = {color: shapely.union_all([shapely.Polygon(r) for r in rings]).area for color, rings in heat.fills}
    assert sum(area.values()) == pytest.approx(b.area, rel=1e-9)
    assert sum(a for c, a in area.items() if c != NOT_HELD) == pytest.approx(fmap.feasible_area, rel=1e-9)
    assert len(heat.fills) > 5 and heat.top > 0


def test_merged_fills_cover_each_cell_once_in_its_own_colour(fig7_heat):
    """Whole cells are merged into rectangles (fewer polygons per frame): every cell's sample point lies
    in exactly one fill polygon, of the colour of its margin's band, and the polygons do not overlap."""
    import numpy as np

    from cablebot.sandbox.render.design import heat_color
    from cablebot.sandbox.render.heat import BANDS

    _, b, _, fmap, heat = fig7_heat
    polys = [(color, shapely.Polygon(r)) for color, rings in heat.fills for r in rings]
    assert len(polys) < len(fmap.leaves) / 2
    assert sum(p.area for _, p in polys) == pytest.approx(shapely.union_all([p for _, p in polys]).area, rel=1e-9)
    tree = shapely.STRtree([p for _, p in polys])
    band_of = {heat_color((k + 0.5) / BANDS): k for k in range(BANDS)}
    for leaf in fmap.leaves:
        hits = [polys[i] for i in tree.query(shapely.Point(leaf.point), predicate="within")]
        assert len(hits) == 1, leaf
        color = hits[0][0]
        if not leaf.feasible:
            assert color == NOT_HELD
        else:
            k = band_of[color]
            m = min(leaf.margin, heat.top) if np.isfinite(leaf.margin) else heat.top
            assert k * heat.top / BANDS - 1e-9 <= m <= (k + 1) * heat.top / BANDS + 1e-9 or (k == BANDS - 1)


def test_the_wrench_layer_draws_under_the_rest_and_names_its_colours(fig7_heat):
    lv, b, _, _, heat = fig7_heat
    scene = Scene(lv.environment, lv.anchors, workspaces=[b], highlight=0, heat=heat)
    c = RecordingCanvas(make_view(lv.environment))
    draw_scene(c, scene, WITH_HEAT)
    layers = [call.layer for call in c.calls]
    assert c.in_layer("wrench", "polygons") and layers.index("wrench") < layers.index("obstacles")
    words = [text for _, _, text in legend(scene, WITH_HEAT)]
    assert "load not held" in words and any(w.startswith("capacity margin up to") for w in words)
    c2 = RecordingCanvas(make_view(lv.environment))
    draw_scene(c2, scene, DEFAULT_LAYERS)  # the heat map is asked for, not a default
    assert not c2.in_layer("wrench")


def test_the_backdrop_keeps_the_heat_map_until_a_new_one_arrives(fig7_heat):
    import pygame

    lv, b, ws, fmap, heat = fig7_heat
    scene = Scene(lv.environment, lv.anchors, workspaces=[b], highlight=0, heat=heat)
    surface = pygame.Surface((400, 400))
    canvas = PygameCanvas(surface, make_view(lv.environment, (400, 400)))
    kept = Backdrop()
    for _ in range(3):
        draw_scene(canvas, scene, WITH_HEAT, backdrop=kept)
    assert kept.redraws == 1
    scene.heat = heat_of(fmap, ws.polygon)  # a new result, equal in value: drawn again
    draw_scene(canvas, scene, WITH_HEAT, backdrop=kept)
    assert kept.redraws == 2


def test_statics_map_png_shows_held_and_unheld_parts(tmp_path, capsys):
    import pygame

    out = tmp_path / "heat.png"
    code = main(["statics", "paper-fig7", "--map", "--mass", "10", "--tension-min", "1", "--tension-max", "100",
                 "--step", "4", "-o", str(out)])
    assert code == 0 and out.exists()
    img = pygame.image.load(str(out))
    view = make_view(load_level("paper-fig7").environment, img.get_size())
    px = lambda p: tuple(int(v) for v in view.to_screen(p))  # noqa: E731
    assert tuple(img.get_at(px((100.0, 185.0))))[:3] == NOT_HELD   # under the top winches: cables too flat
    r, g, bl = tuple(img.get_at(px((75.0, 25.0))))[:3]               # low in the middle: a large margin
    assert r > 150 and bl < 120


def test_the_window_maps_the_chosen_workspace_off_the_frame_and_draws_it(make_app):
    """``f`` switches the wrench layer on; the map arrives from the worker thread, is kept per workspace
    and drawn in the backdrop; the frame that asks first does not wait for it."""
    import time

    app = make_app(load_level("paper-fig7"))
    app.frame([])
    app.handle(app.pg.event.Event(app.pg.KEYDOWN, key=app.pg.key.key_code("f"), mod=0))
    c = app.controller
    assert "wrench" in c.layers and c.message == "layer wrench on"
    t0 = time.perf_counter()
    assert c.scene().heat is None  # asked, not waited for
    assert time.perf_counter() - t0 < 0.2 and c.wrench.busy and c.animating
    assert "making the wrench layer's map" in c.status()  # said while it is made ...
    c.wrench.wait()
    heat = c.scene().heat
    assert "making the wrench layer's map" not in c.status()  # ... and no longer once it is there
    assert heat is not None and heat.fills and c.scene().heat is heat  # kept
    before = app.backdrop.redraws
    app.frame([])
    app.frame([])
    assert app.backdrop.redraws == before + 1  # drawn once, then copied


def test_the_widget_draws_the_wrench_layer_when_picked():
    from cablebot.sandbox.notebook.widget import CablebotWidget

    w = CablebotWidget(load_level("paper-fig7"))
    c = w.controller
    w.set_layers([*c.layers, "wrench"])
    c.wrench.wait()
    scene = c.scene()
    assert scene.heat is not None and scene.heat.fills
    rec = RecordingCanvas(make_view(scene.environment))
    draw_scene(rec, scene, c.layers)
    assert rec.in_layer("wrench", "polygons")


def test_render_draws_the_window_map_when_the_layer_is_asked_for_without_a_load(tmp_path, capsys):
    """``render --layers +wrench`` with no load draws the window's map (no load, winch tensions 0..1):
    deep in workspace #2 the margin is high (a top band's colour)."""
    import pygame

    from cablebot.sandbox.render.design import heat_color
    from cablebot.sandbox.render.heat import BANDS

    out = tmp_path / "ws2.png"
    assert main(["render", "paper-fig7", "--workspace", "2", "--layers", "+wrench", "-o", str(out)]) == 0
    img = pygame.image.load(str(out))
    view = make_view(load_level("paper-fig7").environment, img.get_size())
    x, y = (int(v) for v in view.to_screen((130.0, 100.0)))
    top = {heat_color((b + 0.5) / BANDS) for b in range(BANDS - 3, BANDS)}
    assert tuple(img.get_at((x, y)))[:3] in top
    plain = tmp_path / "plain.png"
    assert main(["render", "paper-fig7", "--workspace", "2", "-o", str(plain)]) == 0
    assert tuple(pygame.image.load(str(plain)).get_at((x, y)))[:3] not in top


def test_the_window_says_what_its_map_shows_beside_the_room_and_keeps_the_legend():
    """With the side panel: the map's load, limits and areas in a side section, the room's status
    without them (its legend keeps the heat map's rows); a script's idle wait waits for the map."""
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.side import room_status, side_sections
    from cablebot.sandbox.app.window import App

    app = App(load_level("paper-fig7"), headless=True, recompute="sync", physics=False, panel=True, size=(1280, 720))
    try:
        run_script(app, [{"do": "key", "key": "f"}, {"do": "wait", "until": "idle"}])
        c = app.controller
        assert not c.wrench.busy and c.scene().heat is not None  # idle: the map is in
        scene = app.scene()
        detail = [line for s in side_sections(app, scene) if s.kind == "detail" for line in s.lines]
        assert "wrench layer, no load, winch tensions 0..1: wrench-feasible 16,200 of 16,200 (100 %)" in detail
        assert "wrench layer" not in room_status(app) and "wrench layer" not in scene.status
        words = [text for _, _, text in legend(scene, c.shown_layers())]
        assert any(w.startswith("capacity margin up to") for w in words)
    finally:
        app.close()


def test_the_widget_status_says_what_its_map_shows():
    from cablebot.sandbox.notebook.widget import CablebotWidget

    w = CablebotWidget(load_level("paper-fig7"))
    try:
        w.set_layers([*w.controller.layers, "wrench"])
        w.controller.wrench.wait()
        w.redraw()
        assert "wrench-feasible 16,200 of 16,200 (100 %)" in w.status.value
        w.set_load(Limits(1.0, 100.0, load_force(10.0, (0.0, -9.81))))
        w.controller.wrench.settle(w.controller.model, True)
        w.redraw()
        assert "load (0, -98.1); winch tensions in [1, 100]; mu 0; winches haul and pay out" in w.status.value
        assert "wrench-feasible 16,200 of" not in w.status.value
    finally:
        w.controller.close()


def test_a_load_set_on_the_controller_is_mapped_and_replaces_the_kept_maps(fig7_heat):
    """``set_load``: the layer is shown and maps the load (grey where it is not held, the same feasible
    part as ``core.feasible`` at the window's step); the unloaded map kept before is not shown again."""
    from cablebot.sandbox.controller.controller import Controller

    lv = fig7_heat[0]
    c = Controller(lv)
    try:
        c.set_layers([*c.layers, "wrench"])
        unloaded = c.wrench.settle(c.model, True)
        assert unloaded is not None and NOT_HELD not in [color for color, _ in unloaded.fills]
        limits = Limits(1.0, 100.0, load_force(10.0, (0.0, -9.81)))
        c.set_load(limits, 0.3)
        assert "wrench" in c.layers and "load (0, -98.1); winch tensions in [1, 100]; mu 0.3" in c.message
        assert c.scene().heat is None  # the kept map was for no load: a new one is being made
        c.wrench.wait()
        heat = c.scene().heat
        assert heat is not None and heat is not unloaded and NOT_HELD in [color for color, _ in heat.fills]
        ws = WorkspaceMotion.of(lv.environment, c.model.workspaces[c.model.selected])
        want = wrench_feasible_map(ws, limits, 0.3, step=2.0)
        assert f"wrench-feasible {want.feasible_area:,.0f} of {want.area:,.0f}" in heat.label
        assert "mu 0.3" in heat.label
        with pytest.raises(Exception, match="mu names no obstacle of the scene: z"):
            c.set_load(limits, {"z": 0.1})
    finally:
        c.close()


def test_play_with_a_load_draws_its_map(tmp_path, capsys):
    """``cablebot play LEVEL --mass M ...``: the window's wrench layer maps that load (a scripted
    screenshot shows grey under the top winches); the headless picture too."""
    import json

    import pygame

    shot = tmp_path / "shot.png"
    script = tmp_path / "s.json"
    script.write_text(json.dumps([{"do": "screenshot", "path": str(shot)}]))
    load = ["--mass", "10", "--tension-min", "1", "--tension-max", "100"]
    assert main(["play", "paper-fig7", "--headless", "--no-physics", "--recompute", "sync", "--script", str(script),
                 *load]) == 0
    pic = tmp_path / "pic.png"
    assert main(["play", "paper-fig7", "--headless", "-o", str(pic), *load]) == 0
    for path in (shot, pic):
        img = pygame.image.load(str(path))
        view = make_view(load_level("paper-fig7").environment, img.get_size())
        x, y = (int(v) for v in view.to_screen((100.0, 185.0)))
        assert tuple(img.get_at((x, y)))[:3] == NOT_HELD, path
    code = main(["play", "paper-fig7", "--headless", "--script", str(script), "--mu", "z=1"])
    assert code == 2 and "--mu names no obstacle of the level: z" in capsys.readouterr().err


def test_the_legend_leaves_out_the_chosen_workspace_under_a_heat_map(fig7_heat):
    """The heat map covers the chosen workspace's fill, so its legend row makes room for the map's."""
    lv, b, _, _, heat = fig7_heat
    scene = Scene(lv.environment, lv.anchors, workspaces=[b, b], highlight=0, heat=heat)
    with_heat = [text for _, _, text in legend(scene, WITH_HEAT)]
    without = [text for _, _, text in legend(scene, DEFAULT_LAYERS)]
    assert "chosen workspace" in without and "chosen workspace" not in with_heat
    assert "other workspaces" in with_heat and "load not held" in with_heat


def test_a_short_info_panel_keeps_the_heat_maps_key(capsys):
    """On a 1280 x 720 projector with a load the room's info panel has room for two legend rows:
    they are the heat map's key (margin high, near 0, not held), not the workspaces' fills
    (grey and dark blue went unexplained)."""
    from cablebot.core import MOVE, Limits, load_force
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App
    from cablebot.sandbox.render.canvas import RecordingCanvas
    from cablebot.sandbox.render.scene import draw_scene

    app = App(load_level("paper-fig7"), headless=True, recompute="sync", physics=False, projector=True,
              size=(1280, 720))
    try:
        app.controller.set_load(Limits(1.0, 100.0, load_force(10.0)), 0.0, MOVE)
        run_script(app, [{"do": "wait", "until": "idle"}])
        canvas = RecordingCanvas(app.view)
        draw_scene(canvas, app.scene(), app.controller.shown_layers())
        texts = [c.args["text"] for c in canvas.calls if c.op == "text"]
        first = [w for _k, _c, w in legend(app.scene(), app.controller.shown_layers())][:3]
    finally:
        app.close()
    # the key first: a panel cut short (a long status, a smaller window) drops the rest, not it
    assert first[0].startswith("capacity margin up to") and first[1:] == ["margin near 0: at the limits",
                                                                           "load not held"]
    assert any(t.startswith("capacity margin up to") for t in texts)
    assert "margin near 0: at the limits" in texts and "load not held" in texts, texts
