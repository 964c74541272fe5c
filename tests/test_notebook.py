"""The notebook front end: the live-canvas widget driven like a person drives the app, the HTML
canvas backend checked against the recording canvas, and the teaching notebooks run by a real kernel."""

from __future__ import annotations

import asyncio

import pytest

from cablebot.core.level import load_level
from cablebot.core.revision import revise

pytest.importorskip("ipywidgets")
pytest.importorskip("ipycanvas")
pygame = pytest.importorskip("pygame")

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def make_widget():
    from cablebot.sandbox.notebook.widget import CablebotWidget

    made = []

    def make(level="paper-fig7", **kw):
        kw.setdefault("size", 480)
        w = CablebotWidget(level, **kw)
        made.append(w)
        return w

    yield make
    for w in made:
        w.model.close()


class Recorder:
    """A stand-in for an ipycanvas ``Canvas``: records method calls and attribute writes."""

    def __init__(self):
        object.__setattr__(self, "log", [])

    def __setattr__(self, name, value):
        self.log.append(("set", name, value))

    def __getattr__(self, name):
        return lambda *args: self.log.append((name, *args))


def test_html_canvas_paints_what_the_renderer_records():
    """Every recorded polygon, circle and label reaches the HTML canvas at its screen point."""
    from cablebot.sandbox.controller.scene import level_scene
    from cablebot.sandbox.render.canvas import RecordingCanvas
    from cablebot.sandbox.render.html import HtmlCanvas
    from cablebot.sandbox.render.scene import draw_scene, make_view

    level = load_level("paper-fig7")
    scene = level_scene(level)
    view = make_view(level.environment, (480, 480))
    rec, target = RecordingCanvas(view), Recorder()
    html = HtmlCanvas(target, view)
    draw_scene(rec, scene)
    draw_scene(html, scene)
    texts = [c.args["text"] for c in rec.calls if c.op == "text"]
    assert [e[1] for e in target.log if e[0] == "fill_text"] == texts
    obstacle_fills = [c.args["points"] for c in rec.in_layer("obstacles", "polygon")]
    painted = [e[1] for e in target.log if e[0] == "fill_polygon"]
    for pts in obstacle_fills:
        assert [view.to_screen(p) for p in pts] in painted
    circles = [view.to_screen(c.args["center"]) for c in rec.calls if c.op == "circle" and c.args["fill"]]
    assert circles == [(e[1], e[2]) for e in target.log if e[0] == "fill_circle"]
    dashes = [e[1] for e in target.log if e[0] == "set_line_dash"]
    assert [9.0, 6.0] in dashes and [] in dashes  # the rays are dashed, the cables are not


def test_every_html_frame_names_its_canvas_and_sets_its_styles():
    """Voila drops the commands sent before the page shows the canvas: a frame that relied on an
    earlier "switch to this canvas" or on styles set earlier would draw nothing (found in Chromium)."""
    import ipycanvas
    from ipycanvas.canvas import _CANVAS_MANAGER, COMMANDS

    from cablebot.sandbox.controller.scene import level_scene
    from cablebot.sandbox.render.html import HtmlCanvas
    from cablebot.sandbox.render.scene import draw_scene, make_view

    level = load_level("one-square")
    view = make_view(level.environment, (200, 200))
    html = HtmlCanvas(ipycanvas.Canvas(width=200, height=200), view)
    scene = level_scene(level)
    sent = []
    real = _CANVAS_MANAGER._send_custom
    _CANVAS_MANAGER._send_custom = lambda command, buffers=(): sent.append(command)
    try:
        for _ in range(2):
            with html.frame():
                draw_scene(html, scene)
    finally:
        _CANVAS_MANAGER._send_custom = real
    assert len(sent) == 2  # one message a frame
    for batch in sent:
        assert batch[0][0] == COMMANDS["switchCanvas"]
        assert sum(1 for c in batch if c[0] == COMMANDS["set"]) > 5
    assert len(sent[0]) == len(sent[1])


def test_widget_draws_the_level_on_a_live_canvas(make_widget):
    import ipycanvas

    w = make_widget()
    assert isinstance(w.canvas, ipycanvas.Canvas) and w.draws >= 1
    assert w.words() == ["(empty)", "a", "b^-1 g^-1", "g^-1"]
    assert "b2: a" in w.words_html.value and "5 workspaces" in w.status.value
    assert bytes(w.png()).startswith(PNG)
    bundle = w._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle and "image/png" in bundle


def test_mouse_drag_across_rays_revises_words(make_widget):
    """Fig. 10's P1 by mouse: zeta_a crosses r_b then r_g left to right; b2 = a is revised twice."""
    w = make_widget()
    before = w.words()
    w.drag((35, 125), (35, 150), steps=5)
    w.drag((35, 150), (145, 150), steps=30)
    assert w.model.env.obstacle("a").rep == pytest.approx((145, 150))
    want = revise(revise(before[1], "a", "b^-1"), "a", "g^-1")
    assert w.words()[1] == str(want) == "b^-1 g^-1 a g b"
    assert w.words()[2:] == before[2:]


def test_notebook_move_passes_another_ray_line(make_widget):
    """The issue's bug: moves stopped at x = 103, short of b's ray at 105, and then never passed it."""
    w = make_widget()
    assert w.move("a", 0, 25) and w.move("a", 110, 0)
    assert w.model.env.obstacle("a").rep[0] == pytest.approx(145)
    assert w.words()[1] == "b^-1 g^-1 a g b"
    w = make_widget()
    w.move("a", 0, 25)
    for _ in range(22):
        assert w.move("a", 5, 0)
    assert w.model.env.obstacle("a").rep[0] > 140 and w.words()[1] == "b^-1 g^-1 a g b"


def test_widget_and_app_push_cables_alike(make_widget):
    """The same pixels into the app and the widget: the same obstacles, cables and workspaces."""
    from cablebot.sandbox.app.window import App

    level = load_level("paper-fig7")
    app = App(level, headless=True, size=(480, 480), recompute="sync", physics=False)
    w = make_widget(size=480)
    a = tuple(round(v) for v in app.view.to_screen((35, 125)))
    path = [a] + [(a[0] + 7 * k, a[1] - (6 * k if k < 8 else 48)) for k in range(1, 26)]
    ev = pygame.event.Event
    app.handle(ev(pygame.MOUSEBUTTONDOWN, pos=a, button=1))
    w.mouse_down(*a)
    for p in path[1:]:
        app.handle(ev(pygame.MOUSEMOTION, pos=p, rel=(0, 0), buttons=(1, 0, 0)))
        w.mouse_move(*p)
    app.handle(ev(pygame.MOUSEBUTTONUP, pos=path[-1], button=1))
    w.mouse_up(*path[-1])
    app.model.settle()
    w.model.settle()
    assert w.model.env == app.model.env and w.model.cables == app.model.cables
    assert [b.words for b in w.model.workspaces] == [b.words for b in app.model.workspaces]
    assert w.words()[1] != "a"
    app.close()


def test_mouse_adds_slides_and_removes_anchors_and_tasks(make_widget):
    w = make_widget()
    to = w.view.to_screen
    w.mouse_down(*to((100, 1)))  # near the bottom wall: a new winch
    w.mouse_up()
    assert (100.0, 0.0) in w.model.anchors and len(w.model.anchors) == 5
    i = w.model.anchors.index((100.0, 0.0))
    w.drag((100, 0), (150, 0), steps=5)
    assert w.model.anchors[i] == (150.0, 0.0)
    w.mouse_down(*to((60, 30)))  # free space: a task
    w.mouse_up()
    assert w.model.tasks == [(60.0, 30.0)]
    w.tool.value = "remove"
    w.canvas._handle_frontend_event(None, {"event": "mouse_down", **dict(zip("xy", to((60, 30))))}, [])
    assert w.model.tasks == []
    w.canvas._handle_frontend_event(None, {"event": "mouse_down", **dict(zip("xy", to((150, 0))))}, [])
    assert len(w.model.anchors) == 4 and "removed anchor" in w.status.value


def test_controls_drive_the_model(make_widget):
    w = make_widget("paper-fig10")
    k, draws = w.model.selected, w.draws
    w.next_button.click()
    assert w.model.selected == (k + 1) % len(w.model.workspaces) and w.draws > draws
    w.prev_button.click()
    assert w.model.selected == k
    n = len(w.model.workspaces)
    w.limit.value = 940.0
    assert w.model.limit == 940.0 and 0 < len(w.model.workspaces) < n
    w.workspace.value = 0
    assert w.model.selected == 0
    w.layer_picker.value = ("obstacles", "graph")
    assert w.layers == {"obstacles", "graph"}
    w.level_picker.value = "one-square"
    assert w.level.name == "one-square" and w.model.env.ids == ("a",)


def test_tour_plays_with_the_apps_speed_controls(make_widget):
    w = make_widget()
    w.plan_button.click()
    assert "no tasks" in w.status.value and w.playback is None  # paper-fig7 has none: said so
    w.add_task((60, 30))
    w.add_task((100, 60))
    w.plan_button.click()
    pb = w.playback
    assert pb is not None and pb.paused and pb.t == 0
    w.faster_button.click()
    assert pb.speed == 2.0
    w.slower_button.click()
    w.slower_button.click()
    assert pb.speed == 0.5
    w.step_button.click()
    assert 0 < pb.t < pb.duration
    w.run(pb.duration * 4)
    assert pb.finished and pb.tasks_done() == frozenset({0, 1})
    w.stop_button.click()
    assert w.playback is None
    w.remove_task()
    w.physics_box.value = True
    w.play_button.click()
    assert w.playback is not None and w.playback.scene is not None  # pymunk cables pull the robot
    w.run(1.0)
    assert "physics: robot" in w.status.value and "from the plan" in w.status.value


def test_errors_go_to_the_status_line(make_widget):
    w = make_widget()
    w.mouse_down(*w.view.to_screen((100, 105)))  # inside b, but b is there: a drag, no task
    w.mouse_up()
    assert w.model.tasks == []
    w._guard(w.add_task, (35, 125))
    assert "not in free space" in w.status.value
    w._guard(w.move, "zz", 1, 0)
    assert "no obstacle 'zz'" in w.status.value


def test_in_a_kernel_moves_coalesce_and_tours_play_on_a_timer(make_widget):
    """Inside an event loop (a kernel): a burst of motions is applied once, the tour advances by
    itself, and the workspaces are recomputed by a streaming worker (tests/test_notebook_stream.py)."""
    from cablebot.sandbox.notebook.widget import KERNEL_MODE

    async def main():
        w = make_widget()
        assert w.model.mode == KERNEL_MODE == "forkserver"
        to = w.view.to_screen
        w.mouse_down(*to((35, 125)))
        draws, applied = w.draws, []
        move = w.model.move_obstacle
        w.model.move_obstacle = lambda *a: applied.append(a) or move(*a)
        for k in range(1, 11):
            w._on_mouse_move(*to((35, 125 + 2 * k)))
        await asyncio.sleep(0.1)
        assert len(applied) == 1 and w.model.env.obstacle("a").rep == pytest.approx((35, 145))
        w.mouse_up()
        for _ in range(200):
            if not w.model.pending:
                break
            await asyncio.sleep(0.01)
        assert not w.model.pending
        w.add_task((60, 30))
        w.play()
        await asyncio.sleep(0.3)
        assert w.playback.t > 0 and w.draws > draws + 3

    asyncio.run(main())


ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "sandbox" / "examples").glob("*.ipynb"))


def run_notebook(path):
    """Execute a notebook on a real kernel (nbclient); returns it with fresh outputs."""
    import os

    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    old = os.environ.copy()
    os.environ.update(env)
    try:
        NotebookClient(nb, kernel_name="python3", timeout=300,
                       resources={"metadata": {"path": str(path.parent)}}).execute()
    finally:
        os.environ.clear()
        os.environ.update(old)
    return nb


def _stream(nb):
    return "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs
                   if o.output_type == "stream")


CLAIMS = {
    "00-first-steps": ["after two undos: 4 winches, tasks []", "winch c3 added: 5 winches",
                       "c2 at (0.0, 150.0): area 15000; best along its walls: area 20000 with c2 at (0.0, 200.0)"],
    "01-rays-and-words": ["letters written: g b b^-1 g^-1\nword: (empty)", "backwards: g b a"],
    "02-homotopy-vs-homology": ["h = (empty)          H = (0, 0)", "h = a b a^-1 b^-1    H = (0, 0)",
                                "H at (100, 60) and (100, 150): [1 0]"],
    "03-workspaces-and-proposition-1": ["L = 900: 0 valid workspaces", "product: b^-1"],
    "04-moving-obstacles-and-revision": ["revise says b2 becomes: b^-1 g^-1 a g b\n"
                                         "b2 on the canvas:       b^-1 g^-1 a g b",
                                         "point-push:    b^-1 a b b",
                                         "P1 stage 2: a crosses g's ray left to right: a -> g^-1 a g\n"
                                         "    boundary words b^-1 g^-1 a g b | b^-1 g^-1 a^-1 | g b g^-1 | g",
                                         "P3 stage 1: b crosses a's ray right to left: b -> a b a^-1"],
    "05-tours": ["refused: t3 (150, 40) is outside the workspace the cables define (#5: ", ": length 120.0",
                 "units from the plan",
                 "tour done: True, tasks visited [1, 2]"],
    "06-building-scenes": ["refused: cannot move corner 4 of obstacle a", "saved and loaded back: True"],
}
"""What each notebook's text says its cells show (the cells must do what the text says)."""


def test_every_notebook_is_stored_with_outputs_and_pictures():
    import nbformat

    assert [p.stem for p in NOTEBOOKS] == sorted(CLAIMS)
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert code and all(c.outputs for c in code), f"{path.name}: a code cell without stored output"
        data = [o.get("data", {}) for c in code for o in c.outputs]
        assert any("image/png" in d for d in data) and not any(
            "application/vnd.jupyter.widget-view+json" in d for d in data), path.name


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_example_notebooks_run_on_a_real_kernel(path):
    nb = run_notebook(path)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    errors = [o for o in outputs if o.output_type == "error"]
    assert not errors, errors[0].get("evalue") if errors else ""
    views = [o for o in outputs if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert views and all("image/png" in o["data"] for o in views), "the widget shows, with a picture"
    text = _stream(nb)
    for line in text.splitlines():
        assert "length 0.0" not in line and "tour through tasks []" not in line  # the old broken demo
    for claim in CLAIMS[path.stem]:
        assert claim in text, f"{path.name}: {claim!r} not in the output"
    if "cable words before" in text:
        before = next(ln for ln in text.splitlines() if ln.startswith("cable words before"))
        after = next(ln for ln in text.splitlines() if ln.startswith("cable words after"))
        assert before.split(":", 1)[1] != after.split(":", 1)[1]
