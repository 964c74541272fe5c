"""The sandbox in Jupyter (docs/design.md §5): the scene on a live HTML canvas, driven like the app.

``CablebotWidget("paper-fig7")`` shows the level on an ipycanvas canvas, drawn by the same
renderer as the pygame window (:mod:`cablebot.sandbox.render.html`), and edits the same
:class:`~cablebot.sandbox.model.model.Model` through the same :class:`~cablebot.sandbox.model.pointer.Pointer`:

- **mouse on the canvas**: drag an obstacle (the cables are pushed and their words revised as
  the obstacle's point crosses rays, §IV-C; the workspaces follow, §III-H), drag an anchor along
  the boundary, click near the boundary to add an anchor, click in free space to add a task;
  with the *remove* tool a click removes an anchor or a task;
- **controls** for what a mouse cannot do: level, the length limit L (§III-F), previous / next
  workspace, the tour (§VI: plan and play, pause, single step, slower / faster, stop), physics
  on / off, layers, the scenarios and the design what-if (:mod:`cablebot.sandbox.notebook.whatif`).

Every control is also a method (:meth:`~CablebotWidget.drag`, :meth:`~CablebotWidget.plan`,
:meth:`~CablebotWidget.run`, ...), so a notebook can script what a person does, and
:meth:`~CablebotWidget.show` returns the current picture as a PNG for outputs that must read
without a kernel.  Inside a running kernel the recompute streams as in the app
(:mod:`cablebot.sandbox.model.recompute`): the cables' own workspace first, then the full list from a
worker process with its progress on the status line, a newer scene cancelling the stale search;
tours play on a timer.  Elsewhere (tests, scripts) everything happens at once, in order.  Cells
that read results (:meth:`~CablebotWidget.settle`, ``workspaces``, ``words``) wait for the
complete list; the canvas never waits.
"""

from __future__ import annotations

import html
import multiprocessing
from collections.abc import Callable, Sequence
from typing import Any

from cablebot.core import EMPTY, CablebotError, Level, VisibilityGraph, builtin_levels, load_level
from cablebot.sandbox.controller.whatif import begin_drag, end_drag, overlay, scenario_state
from cablebot.sandbox.model.model import Model
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.model.pointer import PICK_PX, Pointer
from cablebot.sandbox.render.canvas import PygameCanvas
from cablebot.sandbox.render.design import draw_design_panel
from cablebot.sandbox.render.html import HtmlCanvas
from cablebot.sandbox.render.scene import (
    DEFAULT_LAYERS,
    LAYERS,
    Scene,
    draw_scene,
    png_bytes,
    render_surface,
    statics_arrows,
)

from .edit import EditControls
from .host import running_loop
from .sketch import SketchControls
from .tour import TICK, TourControls
from .whatif import WhatIfControls

__all__ = ["CablebotWidget", "TOOLS", "TICK"]

TOOLS = {"drag / add": ("move", 1), "remove": ("move", 3), "edit shape": ("edit", 1),
         "remove shape": ("edit", 3)}
"""The mouse tools: the pointer's tool and the app's mouse button each stands for (3 = right-click)."""
KERNEL_MODE = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
"""Where a widget in a kernel recomputes (:data:`~cablebot.sandbox.model.recompute.STREAMING`): the
cables' own workspace first, then the full list streamed in by a worker process that a newer
scene cancels; forked from a clean server (spawned where there is none, Windows), since a kernel
has threads a fork would copy.  On a thread the same stream shares the interpreter lock with the
drawing: fewer canvas updates while dragging (tests/benchmarks/RESULTS.md, notebook-cluttered-20)."""
PICTURE_WAIT = 3.0
"""Seconds the picture stored with a displayed widget waits for the complete list: a level
whose full listing takes minutes still displays at once (with the cables' own workspace)."""
POLL = 0.03
"""Seconds between looks for a finished background recompute."""
COALESCE = 0.01
"""Seconds a mouse motion waits before it is applied: the motions arriving meanwhile are read
first (cheaply) and only the latest is applied.  With no wait the kernel would apply every
motion the browser sends and fall behind the pointer on a slow machine."""


class CablebotWidget(SketchControls, EditControls, TourControls, WhatIfControls):
    """A level in a notebook: ``CablebotWidget("paper-fig7")`` displays itself."""

    def __init__(self, level: str | Level = "paper-fig7", *, size: int = 640,
                 recompute: str = "auto", physics: bool = False) -> None:
        import ipycanvas
        import ipywidgets as w

        self.w = w
        self.size = size
        self.recompute = recompute
        self.canvas = ipycanvas.Canvas(width=size, height=size,
                                       layout=w.Layout(width=f"{size}px", height=f"{size}px", flex="none"))
        self.canvas.add_class("cablebot-canvas")
        self.layers = set(DEFAULT_LAYERS)
        self.playback: Playback | None = None
        self.message = "drag an obstacle or an anchor; click to add anchors and tasks"
        self.draws = 0
        self.paths: list[tuple[list[tuple[float, float]], str, tuple[int, int, int]]] = []
        self._plan_edits = -1
        self._move_to: tuple[float, float] | None = None
        self._timers: set[str] = set()
        self._busy = False
        self._build_controls(physics)
        self._wire()
        self.load(level)

    # -- layout and events ------------------------------------------------------------
    def _build_controls(self, physics: bool) -> None:
        w = self.w
        names = [p.stem for p in builtin_levels()]
        self.level_picker = w.Dropdown(description="level", options=names or ["(none)"])
        self.limit = w.FloatSlider(description="L", min=100, max=4000, step=10,
                                   continuous_update=False, readout_format=".0f")
        self.workspace = w.Dropdown(description="workspace")
        self.prev_button, self.next_button = w.Button(description="◀ previous"), w.Button(description="next ▶")
        self.tool = w.ToggleButtons(description="mouse", options=list(TOOLS), value="drag / add")
        self.plan_button = w.Button(description="plan tour", button_style="primary")
        labels = ("▶ play / pause", "step", "slower", "faster", "stop")
        self.play_button, self.step_button, self.slower_button, self.faster_button, self.stop_button = (
            w.Button(description=d, layout=w.Layout(width="auto")) for d in labels)
        self.physics_box = w.Checkbox(description="physics (cables pull the robot)", value=physics)
        self.layer_picker = w.SelectMultiple(description="layers", options=LAYERS,
                                             value=tuple(n for n in LAYERS if n in self.layers), rows=4)
        self._build_edit_controls()
        self._build_sketch_controls()
        self._build_whatif_controls()
        self.status = w.HTML()
        self.status.add_class("cablebot-status")
        self.words_html = w.HTML()
        self.words_html.add_class("cablebot-words")
        self.table = w.HTML()

    def _wire(self) -> None:
        self.canvas.on_mouse_down(lambda x, y: self._guard(self.mouse_down, x, y, self._button()))
        self.canvas.on_key_down(lambda key, shift, ctrl, meta: self._guard(self.key, key, ctrl or meta, shift))
        self.tool.observe(lambda ch: self._guard(self._set_tool), names="value")
        self.canvas.on_mouse_move(self._on_mouse_move)
        # drawing commands sent before a page shows the canvas are lost (Voila, a reloaded page)
        self.canvas.on_client_ready(lambda: self._guard(self.redraw))
        self.canvas.on_mouse_up(lambda x, y: self._guard(self.mouse_up, x, y))
        self.canvas.on_mouse_out(lambda x, y: self._guard(self.mouse_up, x, y))
        self.level_picker.observe(lambda ch: self._guard(self.load, ch["new"]), names="value")
        self.limit.observe(lambda ch: self._guard(self.set_limit, ch["new"]), names="value")
        self.workspace.observe(lambda ch: self._guard(self.select, ch["new"]), names="value")
        self.layer_picker.observe(lambda ch: self._guard(self.set_layers, ch["new"]), names="value")
        self.physics_box.observe(lambda ch: self._guard(self.set_physics, ch["new"]), names="value")
        clicks: list[tuple[Any, Callable[[], Any]]] = [
            (self.prev_button, lambda: self.cycle(-1)), (self.next_button, lambda: self.cycle(1)),
            (self.plan_button, self.plan), (self.play_button, self.toggle_play),
            (self.step_button, self.step), (self.slower_button, self.slower),
            (self.faster_button, self.faster), (self.stop_button, self.stop)]
        clicks += [
            (self.drop_button, lambda: self.drop_shape(self.shape_picker.value)),
            (self.grow_button, lambda: self.resize_obstacle(self.obstacle_picker.value, 1.1)),
            (self.shrink_button, lambda: self.resize_obstacle(self.obstacle_picker.value, 1 / 1.1)),
            (self.remove_obstacle_button, lambda: self.remove_obstacle(self.obstacle_picker.value)),
            (self.close_button, self.finish_shape),
            (self.room_button, lambda: self.resize_room(self.room_w.value, self.room_h.value)),
            (self.undo_button, self.undo), (self.redo_button, self.redo),
            (self.save_button, lambda: self.save(self.save_path.value))]
        for button, action in clicks:
            button.on_click(lambda _b, action=action: self._guard(action))
        self._wire_whatif()

    def _guard(self, fn: Callable[..., Any], *args: Any) -> None:
        """Run a control's action; a user error goes to the status line, not a traceback."""
        if self._busy:
            return
        try:
            fn(*args)
        except CablebotError as exc:
            self.message = str(exc)
            self._show_status(error=True)

    @property
    def box(self) -> Any:
        w = self.w
        tour = w.HBox([self.plan_button, self.play_button, self.step_button, self.slower_button,
                       self.faster_button, self.stop_button])
        side = w.VBox([self.level_picker, self.limit, self.workspace,
                       w.HBox([self.prev_button, self.next_button]), self.tool, tour,
                       self.physics_box, self.layer_picker, self._edit_box(), self._sketch_box(), self._whatif_box(),
                       self.table])
        return w.VBox([w.HBox([self.canvas, side], layout=w.Layout(align_items="flex-start")),
                       self.words_html, self.status])

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        """The live widget, plus the picture as PNG for readers without a kernel (a stored notebook)."""
        import base64

        bundle = dict(self.box._repr_mimebundle_(**kwargs))
        # the live canvas shows at once; the stored picture waits a little for the full list
        bundle["image/png"] = base64.b64encode(self.png(wait=PICTURE_WAIT)).decode("ascii")
        return bundle

    def _button(self) -> int:
        return TOOLS[self.tool.value][1]

    def _set_tool(self) -> None:
        self.pointer.tool = TOOLS[self.tool.value][0]
        self.pointer.draft = []
        self.redraw()

    # -- the mouse, in canvas pixels (what ipycanvas reports) --------------------------
    def mouse_down(self, x: float, y: float, button: int = 1) -> None:
        """A press at canvas pixel ``(x, y)``: button 1 drags or adds, 3 removes (as in the app)."""
        if self.sketching:
            self.sketch_press(x, y, button)
            return
        view = self.view
        msg = self.pointer.press(view.to_world((x, y)), button, radius=PICK_PX / view.scale,
                                 inside=view.contains_screen((x, y)))
        if msg is not None:
            self.message = msg
        begin_drag(self.model, self.whatif, self.pointer.drag)  # the strip or the drag what-if
        self._edited()
        self._poll_whatif()

    def _on_mouse_move(self, x: float, y: float) -> None:
        # the browser sends every motion; a busy kernel applies only the latest one
        if self.sketching:
            self.sketch_move(x, y)
            return
        if self.pointer.drag is None:
            self.pointer.hover = self.view.to_world((x, y))  # where the editing keys act
            if self.pointer.draft:  # the outline being drawn follows the pointer
                self._later("hover", COALESCE, lambda: self._guard(self.redraw))
            return
        self._move_to = (x, y)
        if not self._later("move", COALESCE, self._flush_move):
            self._flush_move()

    def _flush_move(self) -> None:
        if self._move_to is not None:
            x, y = self._move_to
            self._move_to = None
            self._guard(self.mouse_move, x, y)

    def mouse_move(self, x: float, y: float) -> None:
        """The pointer moved to canvas pixel ``(x, y)`` (drags follow it; in sketch mode it draws)."""
        if self.sketching:
            self.sketch_move(x, y)
            return
        if self.pointer.drag is None:
            return
        self.pointer.move(self.view.to_world((x, y)))
        self._edited()

    def mouse_up(self, x: float | None = None, y: float | None = None) -> None:
        self._flush_move()
        if self.sketching:
            self.sketch_release()
        elif self.pointer.drag is not None:
            self.message = end_drag(self.model, self.whatif) or self.message
            self.pointer.release()
            self._edited()

    def drag(self, start: Sequence[float], end: Sequence[float], steps: int = 20) -> None:
        """Drag with the mouse from world point ``start`` to ``end`` in ``steps`` motions (a
        refused motion, such as a corner that would make the outline cross itself, leaves the
        reason on the status line, as the app does)."""
        to = self.view.to_screen
        self.mouse_down(*to(start))
        if self.pointer.drag is None:
            raise CablebotError(f"nothing to drag at ({start[0]:g}, {start[1]:g})")
        for k in range(1, steps + 1):  # a refused motion is reported and the drag goes on, as in the app
            t = k / steps
            self._guard(self.mouse_move, *to((start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1]))))
        self.mouse_up()

    # -- actions (also the public, scriptable API) ---------------------------------------
    def load(self, level: str | Level) -> None:
        """Open a built-in level by name, a level file, or a :class:`Level`."""
        lv = level if isinstance(level, Level) else load_level(level)
        mode = self.recompute
        if mode == "auto":
            mode = KERNEL_MODE if running_loop() is not None else "sync"
        if hasattr(self, "model"):
            self.model.close()
        self.level, self.model = lv, Model(lv, mode=mode)
        self.pointer = Pointer(self.model)
        self.pointer.tool = TOOLS[self.tool.value][0]
        self.sketching = False
        self.view = self.make_view()
        self.painter = HtmlCanvas(self.canvas, self.view)
        self.playback = None
        self._new_whatif()
        self._quiet(self._sync_limit)
        self._quiet(lambda: self._sync_obstacles(None))
        self.redraw()
        if self.model.pending:  # the cables' own workspace is shown; the full list streams in
            self._later("poll", POLL, self._poll)

    def _quiet(self, fn: Callable[[], None]) -> None:
        """Set controls without their observers acting on it."""
        self._busy = True
        try:
            fn()
        finally:
            self._busy = False

    def _sync_limit(self) -> None:
        if self.level.name in self.level_picker.options:
            self.level_picker.value = self.level.name
        self.limit.max = max(self.limit.max, 2 * self.model.limit)
        self.limit.value = self.model.limit

    def set_limit(self, limit: float) -> None:
        """The cables' length limit L (§III-F): fewer or more valid workspaces."""
        self.model.set_limit(float(limit))
        self.message = f"L = {self.model.limit:g}"
        self._quiet(lambda: setattr(self.limit, "value", self.model.limit))
        self._edited()

    def select(self, k: int | None) -> None:
        """Highlight valid workspace ``k`` (0-based, shown as #k+1)."""
        if k is not None and 0 <= k < len(self.model.workspaces):
            self.model.selected = k
            self.redraw()

    def cycle(self, step: int = 1) -> None:
        """Next (or with ``step=-1`` previous) workspace, as tab / shift-tab in the app."""
        self.model.cycle(step)
        self.redraw()

    def set_layers(self, layers: Sequence[str]) -> None:
        unknown = set(layers) - set(LAYERS)
        if unknown:
            raise CablebotError(f"unknown layer {sorted(unknown)[0]!r}; layers are {', '.join(LAYERS)}")
        self.layers = set(layers)
        self._quiet(lambda: setattr(self.layer_picker, "value", tuple(n for n in LAYERS if n in self.layers)))
        self.redraw()

    def move(self, oid: str, dx: float, dy: float) -> bool:
        """Move obstacle ``oid`` by ``(dx, dy)`` as a drag would (cables pushed); True if it moved."""
        if oid not in self.model.env.index:
            raise CablebotError(f"no obstacle {oid!r}; obstacles are {', '.join(self.model.env.ids)}")
        rep = self.model.env.obstacle(oid).rep
        moved = self.model.move_obstacle(oid, dx, dy)
        now = self.model.env.obstacle(oid).rep
        if (now[0] - rep[0], now[1] - rep[1]) != (dx, dy):
            self.message = f"obstacle {oid} stopped at ({now[0]:g}, {now[1]:g}): it would hit something"
        self._edited()
        return moved

    def add_anchor(self, p: Sequence[float]) -> int:
        """A winch at the boundary point nearest ``p``; returns its index (c{index+1})."""
        i = self.model.add_anchor(p)
        self._edited()
        return i

    def remove_anchor(self, i: int) -> None:
        self.model.remove_anchor(i)
        self._edited()

    def slide_anchor(self, i: int, p: Sequence[float]) -> bool:
        """Slide anchor ``i`` along the boundary to the point nearest ``p`` (not past its neighbours)."""
        ok = self.model.slide_anchor(i, p)
        self._edited()
        return ok

    def add_task(self, p: Sequence[float]) -> None:
        self.model.add_task(p)
        self._edited()

    def remove_task(self, i: int = -1) -> None:
        if not self.model.tasks:
            raise CablebotError("there are no tasks to remove")
        self.model.remove_task(i)
        self._edited()

    def show_path(self, points: Sequence[Sequence[float]], label: str = "",
                  color: tuple[int, int, int] = (20, 140, 60)) -> None:
        """Draw an extra path with a label (teaching: a path and its word); :meth:`clear_paths` removes them."""
        self.paths.append(([(float(x), float(y)) for x, y in points], label, color))
        self.redraw()

    def clear_paths(self) -> None:
        self.paths = []
        self.redraw()

    # -- building the scene (scene_edit) -------------------------------------------------
    def key(self, name: str, ctrl: bool = False, shift: bool = False) -> None:
        """A key pressed on the canvas: the app's editing keys (ctrl-z, ctrl-shift-z, o, t, l, ...),
        and while scenarios play ``,`` ``.`` step their stages and space pauses them."""
        if self._whatif_key(name.lower(), shift):
            return
        if name.lower() == "w" or (self.sketching and name.lower() in ("t", "c")):
            {"w": lambda: self.set_sketching(not self.sketching), "t": self.pull_taut,
             "c": self.compare}[name.lower()]()  # sketch mode, as the app's keys
            return
        msg = self.pointer.key(name, ctrl=ctrl, shift=shift)
        if msg is not None:
            self.message = msg
            tool = next(t for t, (kind, button) in TOOLS.items() if kind == self.pointer.tool and button == 1)
            self._quiet(lambda: setattr(self.tool, "value", tool))
            self._edited()

    # -- timers (only inside a running event loop, i.e. a kernel) -------------------------
    def _later(self, name: str, delay: float, fn: Callable[[], None]) -> bool:
        """Run ``fn`` once after ``delay`` on the kernel's loop; False when there is no loop."""
        loop = running_loop()
        if loop is None:
            return False
        if name not in self._timers:
            self._timers.add(name)

            def fire() -> None:
                self._timers.discard(name)
                fn()

            loop.call_later(delay, fire)
        return True

    def _edited(self, selected: str | None = None) -> None:
        env = self.model.env
        if (self.view.width, self.view.height) != (env.width, env.height):  # the room was resized
            self.view = self.painter.view = self.make_view()
        self._quiet(lambda: self._sync_obstacles(selected))
        if self.playback is not None and self._plan_edits != self.model.edits:
            self.playback = None
            self.message = "scene changed: tour stopped (plan it again)"
        self._tick_scenarios(0.0)  # an edit stops the scenarios, as in the app
        self.redraw()
        if self.model.pending:
            self._later("poll", POLL, self._poll)

    def _poll(self) -> None:
        if self.model.poll() | self.whatif.poll():
            self.redraw()
        if self.model.pending or self.whatif.busy:
            self._later("poll", POLL, self._poll)

    # -- output ---------------------------------------------------------------------
    def words(self) -> list[str]:
        """The cables' h-signatures b1..bn (§II-C), robot -> anchor, once the scene is settled."""
        self.settle()
        return [str(x) or EMPTY for x in self.model.words()]

    def scene(self) -> Scene:
        m = self.model
        robot, cables = m.robot, [tuple(c) for c in m.cables]
        done: frozenset[int] = frozenset()
        tour: Sequence[Any] = ()
        forces: tuple[list[Any], str] = ([], "")
        pb = self.playback
        if pb is not None:
            robot, cables, done = pb.state()
            tour = pb.plan.path
        elif "statics" in self.layers and robot is not None and cables and self.pointer.drag is None:

            forces = statics_arrows(robot, cables, m.env)
        graph = None
        if "graph" in self.layers:

            graph = VisibilityGraph(m.env, m.anchors)
        scene = Scene(
            m.env, tuple(m.anchors), title=self.level.title or self.level.name, tasks=tuple(m.tasks),
            tasks_done=done, robot=robot, cables=cables, workspaces=m.workspaces,
            highlight=m.selected if m.workspaces else None, graph=graph, tour=tour,
            forces=forces[0], statics=forces[1], status=self.status_text(),
            selected=self.pointer.dragged_obstacle, own=m.own if pb is None else None,
            ghost=pb.planned_robot() if pb is not None and pb.scene is not None else None,
            pending=m.pending, paths=self.pointer.draft_paths() + self.paths,
            cable_words=None if pb is not None else [str(x) or EMPTY for x in m.words()],
            sketch=m.sketch if self.sketching else None,
            lesson=m.lesson.lines() if m.lesson is not None else ())
        return overlay(scene, m, self.whatif)

    def status_text(self) -> str:
        parts = self.model.status_parts()
        if self.playback is not None:
            parts += self.playback.status_parts()
        if self.model.scenario is not None:
            parts.append(scenario_state(self.model.scenario))
        parts.append(self.message)
        return "  |  ".join(parts)

    def png(self, wait: float | None = None) -> bytes:
        """The current picture as PNG bytes (the same renderer, on a pygame surface), once the
        recompute is complete (or ``wait`` seconds have passed: the status line in the picture
        then says how far the listing is)."""

        self.model.settle(timeout=wait)
        self.whatif.settle()  # the strip and the sweep, as the model: a picture shows results
        surface = render_surface(self.scene(), self.sketch_layers(self.layers), (self.size, self.size))
        if self.whatif.panel_open:
            draw_design_panel(PygameCanvas(surface, self.view), self.whatif)
        return png_bytes(surface)

    def show(self) -> Any:
        """The current picture as an ``IPython.display.Image`` (readable in a stored notebook)."""
        from IPython.display import Image

        return Image(self.png())  # type: ignore[no-untyped-call]

    def settle(self) -> None:
        """Wait for the background recompute (cells that read results call it; the canvas does not wait)."""
        if self.model.pending:
            self.model.settle()
            self.redraw()

    @property
    def workspaces(self) -> list[Any]:
        """The valid workspaces (§III-H) of the current scene, largest first."""
        self.settle()
        return list(self.model.workspaces)

    def table_text(self) -> str:
        """The valid workspaces (§III-H): ``>`` marks the highlighted one, ``*`` the cables' own (§IV-A)."""
        self.settle()
        return self._table()

    def _table(self) -> str:
        m = self.model
        lines = [f"  #    {'area':>9} {'length':>8}  words of the sides c_i -> c_i+1"]
        for k, b in enumerate(m.workspaces):
            mark = (">" if k == m.selected else " ") + ("*" if k == m.own else " ")
            words = " | ".join(str(x) or EMPTY for x in b.words)
            lines.append(f"{mark}{k + 1:>3}  {b.area:>9.1f} {b.length:>8.1f}  {words}")
        return "\n".join(lines)

    def redraw(self) -> None:
        """Draw the scene on the canvas and update the controls and text around it."""
        self.lesson_tick()
        with self.painter.frame():
            draw_scene(self.painter, self.scene(), self.sketch_layers(self.layers))
            if self.whatif.panel_open:
                draw_design_panel(self.painter, self.whatif)
        self.draws += 1
        self._quiet(self._sync_workspaces)
        self._quiet(self._show_whatif)
        self._show_status()

    def _sync_obstacles(self, selected: str | None) -> None:
        env, keep = self.model.env, self.obstacle_picker.value
        self.obstacle_picker.options = list(env.ids)
        pick = selected if selected in env.index else keep if keep in env.index else None
        self.obstacle_picker.value = pick if pick is not None else (env.ids[-1] if env.ids else None)
        self.room_w.value, self.room_h.value = env.width, env.height

    def _sync_workspaces(self) -> None:
        m = self.model
        self.workspace.options = [(f"#{k + 1}: area {b.area:.0f}" + (" (cables' own)" if k == m.own else ""), k)
                                  for k, b in enumerate(m.workspaces)]
        self.workspace.value = m.selected if m.workspaces else None

    def _show_status(self, error: bool = False) -> None:
        m = self.model
        words = "  ".join(f"b{i + 1}: {w}" for i, w in enumerate(str(x) or EMPTY for x in m.words()))
        self.words_html.value = (f"<span class='words'>{html.escape(words or '-', quote=False)}</span>"
                                 f" <span class='draws' style='color:#999'>draws {self.draws}"
                                 f" results {m.updates}</span>")  # counts a benchmark reads
        color = "#b00" if error else "#555"
        self.status.value = f"<span style='color:{color}'>{html.escape(self.status_text(), quote=False)}</span>"
        self.table.value = f"<pre>{html.escape(self._table())}</pre>"
