"""What the notebook widget shows: the canvas, the controls' state, the words, the status, the table.

A mixin of :class:`~cablebot.sandbox.notebook.widget.CablebotWidget`: :meth:`DisplayPanel.redraw`
draws the controller's scene on the live canvas and sets every control from the controller's state
(quietly, so that no observer acts on it); :meth:`~DisplayPanel.png` draws the same scene on a
pygame surface for a stored notebook.  The methods that read results (``words``, ``workspaces``,
``table_text``) wait for the complete list; the canvas never waits.
"""

from __future__ import annotations

import html
from dataclasses import replace
from typing import Any

from cablebot.sandbox.render.canvas import PygameCanvas
from cablebot.sandbox.render.design import draw_design_panel
from cablebot.sandbox.render.palette import MUTED
from cablebot.sandbox.render.scene import LAYERS, Scene, draw_scene, png_bytes, render_surface
from cablebot.sandbox.render.sketch import sketch_lines

from .host import WidgetHost

__all__ = ["DisplayPanel", "TOOLS"]

TOOLS = {"drag / add": ("move", 1), "remove": ("move", 3), "edit shape": ("edit", 1),
         "remove shape": ("edit", 3)}
"""The mouse tools: the pointer's tool and the app's mouse button each stands for (3 = right-click)."""


class DisplayPanel(WidgetHost):
    """The widget's picture and the state its controls show."""

    size: int
    view: Any
    painter: Any
    draws: int
    canvas: Any
    # the ipywidgets controls this panel sets (built by the widget and its other panels)
    limit: Any
    layer_picker: Any
    tool: Any
    obstacle_picker: Any
    room_w: Any
    room_h: Any
    workspace: Any
    words_html: Any
    status: Any
    table: Any
    detail: Any

    def words(self) -> list[str]:
        """The cables' h-signatures b1..bn (§II-C), robot -> anchor, once the scene is settled."""
        self.settle()
        return [str(x) for x in self.controller.model.words()]

    def scene(self) -> Scene:
        return self.controller.scene()

    def status_text(self) -> str:
        """The controller's status line, and what the wrench layer's map shows (the picture's own
        status leaves that out: its legend needs the rows)."""
        return "  |  ".join([self.controller.status(), *self.controller.heat_label()])

    def png(self, wait: float | None = None) -> bytes:
        """The current picture as PNG bytes (the same renderer, on a pygame surface), once the
        recompute is complete (or ``wait`` seconds have passed: the status line in the picture
        then says how far the listing is)."""
        self.controller.model.settle(timeout=wait)
        self.controller.whatif.settle()  # the strip and the sweep, as the model: a picture shows results
        surface = render_surface(self.scene(), self.controller.shown_layers(), (self.size, self.size))
        if self.controller.whatif.panel_open:
            draw_design_panel(PygameCanvas(surface, self.view), self.controller.whatif)
        return png_bytes(surface)

    def show(self) -> Any:
        """The current picture as an ``IPython.display.Image`` (readable in a stored notebook)."""
        from IPython.display import Image

        return Image(self.png())  # type: ignore[no-untyped-call]

    def settle(self) -> None:
        """Wait for the background recompute (cells that read results call it; the canvas does not wait)."""
        if self.controller.model.pending:
            self.controller.model.settle()
            self.redraw()

    @property
    def workspaces(self) -> list[Any]:
        """The valid workspaces (§III-H) of the current scene, largest first."""
        self.settle()
        return list(self.controller.model.workspaces)

    def table_text(self) -> str:
        """The valid workspaces (§III-H): ``>`` marks the highlighted one, ``*`` the cables' own (§IV-A)."""
        self.settle()
        return self.controller.workspace_table()

    def redraw(self) -> None:
        """Draw the scene on the canvas and update the controls and text around it."""
        scene = self.scene()
        with self.painter.frame():  # the texts go beside the room (detail, under the tabs), not over the room
            draw_scene(self.painter, replace(scene, panels_outside=True), self.controller.shown_layers())
            if self.controller.whatif.panel_open:
                draw_design_panel(self.painter, self.controller.whatif)
        self.draws += 1
        self._quiet(self._sync_workspaces)
        self._quiet(self._show_whatif)
        self._show_status()
        self._show_detail(scene)

    def _show_detail(self, scene: Scene) -> None:
        """Under the canvas: each sketch's words in its colour, the scenario's lines, the drag's
        stages (the window shows them in its side panel)."""
        rows: list[tuple[str, tuple[int, ...]]] = []
        if self.controller.sketching:
            rows += sketch_lines(self.controller.model.sketch)
        frame = scene.scenario
        rows += [(line, MUTED) for line in getattr(frame, "lines", None) or ()]
        rows += [(line, MUTED) for line in scene.drag_panel]
        self.detail.value = "".join(
            f"<div style='color:rgb{tuple(colour[:3])};font-size:15px;line-height:1.3;white-space:normal'>"
            f"{html.escape(line, quote=False)}</div>" for line, colour in rows)

    def _sync_controls(self, selected: str | None) -> None:
        """The controls show the controller's state (set quietly: no observer acts on it)."""
        c = self.controller
        self.limit.max = max(self.limit.max, 2 * c.model.limit)
        self.limit.value = c.model.limit
        self.layer_picker.value = tuple(n for n in LAYERS if n in c.layers)
        tool = next(t for t, (kind, button) in TOOLS.items() if kind == c.pointer.tool and button == 1)
        if TOOLS[self.tool.value][0] != c.pointer.tool:
            self.tool.value = tool
        self._sync_tour_controls()
        self._sync_sketch_controls()
        self._sync_obstacles(selected)

    def _sync_obstacles(self, selected: str | None) -> None:
        env, keep = self.controller.model.env, self.obstacle_picker.value
        self.obstacle_picker.options = list(env.ids)
        pick = selected if selected in env.index else keep if keep in env.index else None
        self.obstacle_picker.value = pick if pick is not None else (env.ids[-1] if env.ids else None)
        self.room_w.value, self.room_h.value = env.width, env.height

    def _sync_workspaces(self) -> None:
        m = self.controller.model
        self.workspace.options = [(f"#{k + 1}: area {b.area:.0f}" + (" (cables' own)" if k == m.own else ""), k)
                                  for k, b in enumerate(m.workspaces)]
        self.workspace.value = m.selected if m.workspaces else None

    def _show_status(self, error: bool = False) -> None:
        m = self.controller.model
        words = "  ".join(f"b{i + 1}: {w}" for i, w in enumerate(str(x) for x in m.words()))
        self.words_html.value = (f"<span class='words'>{html.escape(words or '-', quote=False)}</span>"
                                 f" <span class='draws' style='color:#999'>draws {self.draws}"
                                 f" results {m.updates}</span>")  # counts a benchmark reads
        color = "#b00" if error else "#555"
        self.status.value = f"<span style='color:{color}'>{html.escape(self.status_text(), quote=False)}</span>"
        self.table.value = f"<pre>{html.escape(self.controller.workspace_table())}</pre>"
