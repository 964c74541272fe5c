"""The sandbox in Jupyter (docs/design.md §5): the scene on a live HTML canvas, driven like the app.

``CablebotWidget("paper-fig7")`` shows the level on an ipycanvas canvas, drawn by the same
renderer as the pygame window (:mod:`cablebot.sandbox.render.html`), and calls the same
:class:`~cablebot.sandbox.controller.controller.Controller` as the window: the widget only turns
canvas events (pixels to world points, browser key names to pygame's) and its controls into the
controller's actions, and draws what it returns.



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

import multiprocessing
import time
from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeVar

from cablebot.core import MOVE, CablebotError, Level, Limits, builtin_levels, load_level
from cablebot.sandbox.controller.controller import Controller
from cablebot.sandbox.controller.front import FrontEnd
from cablebot.sandbox.controller.keys import browser_key
from cablebot.sandbox.model.modes import WIDGET_NAMES
from cablebot.sandbox.render.html import HtmlCanvas
from cablebot.sandbox.render.scene import LAYERS, make_view

from .display import TOOLS, DisplayPanel
from .edit import EditControls
from .host import TICK, running_loop
from .sketch import SketchControls
from .tabs import refresh_tabs, widget_box
from .tour import TourControls
from .whatif import WhatIfControls

__all__ = ["CablebotWidget", "TOOLS", "TICK"]

R = TypeVar("R")

KERNEL_MODE = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
"""Where a widget in a kernel recomputes (:data:`~cablebot.sandbox.model.recompute.STREAMING`): the
cables' own workspace first, then the full list streamed in by a worker process that a newer
scene cancels; forked from a clean server (spawned where there is none, Windows), since a kernel
has threads a fork would copy.  On a thread the same stream shares the interpreter lock with the
drawing: fewer canvas updates while dragging (tests/benchmarks/RESULTS.md, notebook-cluttered-20)."""
PICTURE_WAIT = 3.0
"""Seconds the picture stored with a displayed widget waits for the complete list: a level
whose full listing takes minutes still displays at once (with the cables' own workspace)."""
COALESCE = 0.01
"""Seconds a mouse motion waits before it is applied: the motions arriving meanwhile are read
first (cheaply) and only the latest is applied.  With no wait the kernel would apply every
motion the browser sends and fall behind the pointer on a slow machine."""


class CablebotWidget(FrontEnd, DisplayPanel, SketchControls, EditControls, TourControls, WhatIfControls):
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
        self.draws = 0
        self._move_to: tuple[float, float] | None = None
        self._timers: set[str] = set()
        self._busy = False
        self._last_tick = time.perf_counter()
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
        self.layer_picker = w.SelectMultiple(description="layers", options=LAYERS, rows=4)
        self._build_tour_controls(physics)
        self._build_edit_controls()
        self._build_sketch_controls()
        self._build_whatif_controls()
        self.status = w.HTML()
        self.status.add_class("cablebot-status")
        self.words_html = w.HTML()
        self.words_html.add_class("cablebot-words")
        self.table = w.HTML()
        self.detail = w.HTML()  # the sketches' words, the scenario's and the drag's stages: beside the room
        self.detail.add_class("cablebot-detail")

    def _wire(self) -> None:
        g = self._guard
        self.canvas.on_mouse_down(lambda x, y: g(self.mouse_down, x, y, self._button()))
        self.canvas.on_key_down(lambda key, shift, ctrl, meta: g(self.key, key, ctrl or meta, shift))
        self.tool.observe(lambda ch: g(self._set_tool), names="value")
        self.canvas.on_mouse_move(self._on_mouse_move)
        # drawing commands sent before a page shows the canvas are lost (Voila, a reloaded page)
        self.canvas.on_client_ready(lambda: g(self.redraw))
        self.canvas.on_mouse_up(lambda x, y: g(self.mouse_up, x, y))
        self.canvas.on_mouse_out(lambda x, y: g(self.mouse_up, x, y))
        self.level_picker.observe(lambda ch: g(self.load, ch["new"]), names="value")
        self.limit.observe(lambda ch: g(self.set_limit, ch["new"]), names="value")
        self.workspace.observe(lambda ch: g(self.select, ch["new"]), names="value")
        self.layer_picker.observe(lambda ch: g(self.set_layers, ch["new"]), names="value")
        self.prev_button.on_click(lambda _b: g(self.cycle, -1))
        self.next_button.on_click(lambda _b: g(self.cycle, 1))
        self._wire_tour()
        self._wire_edit()
        self._wire_whatif()

    def _guard(self, fn: Callable[..., Any], *args: Any) -> None:
        """Run a control's action; a refusal is already the status message (shown in red), never a
        traceback."""
        if self._busy:
            return
        try:
            fn(*args)
        except CablebotError:
            self._show_status(error=True)

    def _do(self, fn: Callable[..., R], *args: Any, selected: str | None = None, **kwargs: Any) -> R:
        """Call a controller action, then show its result: the controls, the canvas, the timer."""
        try:
            return fn(*args, **kwargs)
        finally:
            self._refresh(selected)

    @property
    def box(self) -> Any:
        """The canvas and, beside it, one tab per mode (:mod:`cablebot.sandbox.notebook.tabs`)."""
        return widget_box(self)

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
        view = self.view
        self._do(self.controller.press, view.to_world((x, y)), button, inside=view.contains_screen((x, y)))

    def _on_mouse_move(self, x: float, y: float) -> None:
        # the browser sends every motion; a busy kernel applies only the latest one
        if self.pointer.drag is None and not self.model.sketch.drawing:
            before = self.controller.hovered
            self.controller.move(self.view.to_world((x, y)))  # where the editing keys act
            # the outline being drawn follows the pointer; a cable's wraps show while it is hovered
            if (self.pointer.draft or self.controller.hovered != before) and not self._later(
                    "hover", COALESCE, lambda: self._guard(self.redraw)):
                self._guard(self.redraw)  # no event loop (a script, a test): now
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
        self._do(self.controller.move, self.view.to_world((x, y)))

    def mouse_up(self, x: float | None = None, y: float | None = None) -> None:
        self._flush_move()
        if self.pointer.drag is not None or self.model.sketch.drawing:
            self._do(self.controller.release)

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

    def key(self, name: str, ctrl: bool = False, shift: bool = False) -> None:
        """A key pressed on the canvas, by the browser's name: the window's keys (tab, space, [ ],
        ctrl-z, o, t, l, ...; :mod:`cablebot.sandbox.controller.keys`)."""
        self._do(self.controller.key, browser_key(name), ctrl=ctrl, shift=shift, char=name if len(name) == 1 else "")

    # -- actions (also the public, scriptable API) ---------------------------------------
    def load(self, level: str | Level) -> None:
        """Open a built-in level by name, a level file, or a :class:`Level`."""
        lv = level if isinstance(level, Level) else load_level(level)
        mode = self.recompute
        if mode == "auto":
            mode = KERNEL_MODE if running_loop() is not None else "sync"
        if hasattr(self, "controller"):
            self.controller.close()
        self.level = lv
        self.controller = Controller(lv, recompute=mode, whatif="thread", physics=self.physics_box.value)
        if self.controller.model.lesson is not None:  # the lesson's texts name this widget's buttons
            self.controller.model.lesson.names = dict(WIDGET_NAMES)
        self.pointer.tool = TOOLS[self.tool.value][0]
        self.view = self.make_view()
        self._view_key = self._wanted_view()
        self.controller.pixel = 1 / self.view.scale
        self.painter = HtmlCanvas(self.canvas, self.view)
        self._quiet(self._sync_level)
        refresh_tabs(self)
        self._refresh(None)

    def _wanted_view(self) -> tuple[float, float]:
        env = self.controller.model.env
        return (env.width, env.height)

    def make_view(self) -> Any:
        """The standard view (the app's too), with room for the lesson; the same in every mode:
        sketch mode does not move the room (the sketches' words go beside it, under the tabs, issue 22)."""
        return make_view(self.model.env, (self.size, self.size), lesson=self.model.lesson is not None)

    def _quiet(self, fn: Callable[[], None]) -> None:
        """Set controls without their observers acting on it."""
        self._busy = True
        try:
            fn()
        finally:
            self._busy = False

    def _sync_level(self) -> None:
        if self.level.name in self.level_picker.options:
            self.level_picker.value = self.level.name
        self._new_whatif()

    def set_limit(self, limit: float) -> None:
        """The cables' length limit L (§III-F): fewer or more valid workspaces."""
        self._do(self.controller.set_limit, limit)

    def select(self, k: int | None) -> None:
        """Highlight valid workspace ``k`` (0-based, shown as #k+1)."""
        if k is not None:
            self._do(self.controller.select, k)

    def cycle(self, step: int = 1) -> None:
        """Next (or with ``step=-1`` previous) workspace, as tab / shift-tab in the app."""
        self._do(self.controller.cycle, step)

    def set_layers(self, layers: Sequence[str]) -> None:
        self._do(self.controller.set_layers, list(layers))

    def set_load(self, limits: Limits, mu: float | Mapping[str, float] = 0.0, mode: str = MOVE) -> None:
        """The wrench layer maps this load (``cablebot.core.Limits``: winch limits and the force at the
        robot), with friction ``mu`` on the wrapped corners, and is shown (issue 25)."""
        self._do(self.controller.set_load, limits, mu, mode)

    def move(self, oid: str, dx: float, dy: float) -> bool:
        """Move obstacle ``oid`` by ``(dx, dy)`` as a drag would (cables pushed); True if it moved."""
        return self._do(self.controller.move_obstacle, oid, dx, dy)

    def add_anchor(self, p: Sequence[float]) -> int:
        """A winch at the boundary point nearest ``p``; returns its index (c{index+1})."""
        return self._do(self.controller.add_anchor, p)

    def remove_anchor(self, i: int) -> None:
        self._do(self.controller.remove_anchor, i)

    def slide_anchor(self, i: int, p: Sequence[float]) -> bool:
        """Slide anchor ``i`` along the boundary to the point nearest ``p`` (not past its neighbours)."""
        return self._do(self.controller.slide_anchor, i, p)

    def add_task(self, p: Sequence[float]) -> None:
        self._do(self.controller.add_task, p)

    def remove_task(self, i: int = -1) -> None:
        self._do(self.controller.remove_task, i)

    def show_path(self, points: Sequence[Sequence[float]], label: str = "",
                  color: tuple[int, int, int] = (20, 140, 60)) -> None:
        """Draw an extra path with a label (teaching: a path and its word); :meth:`clear_paths` removes them."""
        self._do(self.controller.show_path, points, label, color)

    def clear_paths(self) -> None:
        self._do(self.controller.clear_paths)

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

    def _refresh(self, selected: str | None = None) -> None:
        """After an action: the view (the room resized), the controls, the
        canvas, and the timer while something plays or is awaited."""
        c = self.controller
        if self._wanted_view() != self._view_key:
            self.view = self.painter.view = self.make_view()
            self._view_key = self._wanted_view()
            c.pixel = 1 / self.view.scale
        self._quiet(lambda: self._sync_controls(selected))
        self.redraw()
        self._wake()

    def _wake(self) -> None:
        if self.controller.animating and not self._timers & {"tick"}:
            self._last_tick = time.perf_counter()
            self._later("tick", TICK, self._tick)

    def _tick(self) -> None:
        """The kernel's timer: time passes for the tour, the scenarios, the pull-taut animation and
        the background results; redrawn when anything changed."""
        now = time.perf_counter()
        changed = self.controller.tick(min(0.2, now - self._last_tick))
        self._last_tick = now
        if changed:
            self.redraw()
        if self.controller.animating:
            self._later("tick", TICK, self._tick)
