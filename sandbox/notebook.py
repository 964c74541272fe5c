"""The sandbox in Jupyter (DESIGN §5): the rendered scene as an ipywidgets ``Image`` plus controls.

Controls: level, the length limit L (§III-F), which valid workspace to highlight (§III-H),
obstacle moves (pick an obstacle, nudge it with the arrow buttons: cables are pushed and the
workspaces recomputed as in the app), task points (add at x, y; remove the last), and the tour
(§VI): plan it, then play/pause or scrub through its samples.  Every control also has a method
(:meth:`CablebotWidget.move`, :meth:`~CablebotWidget.plan`, ...), so a notebook can script it.

The same :class:`~cablebot.sandbox.app_model.Model` and renderer as the pygame app: the picture is a
pygame surface encoded as PNG (no display needed).
"""

from __future__ import annotations

from typing import Any

from cablebot.core.errors import CablebotError
from cablebot.core.level import Level, builtin_levels, load_level

from .app_model import Model
from .app_play import Playback
from .render import DEFAULT_LAYERS, Scene, level_scene, png_bytes, render_surface

__all__ = ["CablebotWidget"]


class CablebotWidget:
    """A level in a notebook: ``CablebotWidget("paper-fig7")`` displays itself."""

    def __init__(self, level: str | Level = "paper-fig7", *, size: int = 640) -> None:
        import ipywidgets as w

        self.w = w
        self.size = size
        self.playback: Playback | None = None
        self.image = w.Image(format="png", width=size, height=size)
        self.status = w.HTML()
        self.table = w.HTML()
        names = [p.stem for p in builtin_levels()]
        self.level_picker = w.Dropdown(description="level", options=names or ["(none)"])
        self.limit = w.FloatSlider(description="L", min=100, max=4000, step=10,
                                   continuous_update=False, readout_format=".0f")
        self.workspace = w.Dropdown(description="workspace")
        self.obstacle = w.Dropdown(description="obstacle")
        self.nudge = w.FloatText(value=5.0, description="step", layout=w.Layout(width="150px"))
        self.arrows = [w.Button(description=d, layout=w.Layout(width="44px")) for d in "←→↑↓"]
        self.task_x = w.FloatText(description="task x", layout=w.Layout(width="150px"))
        self.task_y = w.FloatText(description="y", layout=w.Layout(width="120px"))
        self.add_task_button = w.Button(description="add task")
        self.remove_task_button = w.Button(description="remove last task")
        self.plan_button = w.Button(description="plan tour", button_style="primary")
        self.player = w.Play(min=0, max=1, step=1, interval=60, description="play")
        self.scrub = w.IntSlider(description="sample", min=0, max=1, continuous_update=True)
        w.jslink((self.player, "value"), (self.scrub, "value"))
        self._wire()
        self.load(level)

    # -- layout and events ------------------------------------------------------------
    def _wire(self) -> None:
        self.level_picker.observe(lambda ch: self._guard(self.load, ch["new"]), names="value")
        self.limit.observe(lambda ch: self._guard(self.set_limit, ch["new"]), names="value")
        self.workspace.observe(lambda ch: self._guard(self.select, ch["new"]), names="value")
        moves = [(-1, 0), (1, 0), (0, 1), (0, -1)]
        for b, (dx, dy) in zip(self.arrows, moves):
            b.on_click(lambda _b, dx=dx, dy=dy: self._guard(
                self.move, self.obstacle.value, dx * self.nudge.value, dy * self.nudge.value))
        self.add_task_button.on_click(lambda _b: self._guard(
            self.add_task, (self.task_x.value, self.task_y.value)))
        self.remove_task_button.on_click(lambda _b: self._guard(self.remove_task))
        self.plan_button.on_click(lambda _b: self._guard(self.plan))
        self.scrub.observe(lambda ch: self._guard(self.frame, ch["new"]), names="value")

    def _guard(self, fn: Any, *args: Any) -> None:
        """Run a control's action; a user error goes to the status line, not a traceback."""
        if getattr(self, "_busy", False):
            return
        try:
            fn(*args)
        except CablebotError as exc:
            self.status.value = f"<b style='color:#b00'>{exc}</b>"

    @property
    def box(self) -> Any:
        w = self.w
        return w.HBox([
            self.image,
            w.VBox([self.level_picker, self.limit, self.workspace,
                    w.HBox([self.obstacle]), w.HBox([self.nudge, *self.arrows]),
                    w.HBox([self.task_x, self.task_y]),
                    w.HBox([self.add_task_button, self.remove_task_button]),
                    w.HBox([self.plan_button, self.player]), self.scrub,
                    self.status, self.table]),
        ])

    def _ipython_display_(self) -> None:
        from IPython.display import display

        display(self.box)  # type: ignore[no-untyped-call]

    # -- actions (also the public, scriptable API) ---------------------------------------
    def load(self, level: str | Level) -> None:
        """Open a built-in level by name, a level file, or a :class:`Level`."""
        lv = level if isinstance(level, Level) else load_level(level)
        self.level = lv
        self.model = Model(lv)
        self.playback = None
        self._busy = True
        try:
            if lv.name in self.level_picker.options:
                self.level_picker.value = lv.name
            self.limit.max = max(self.limit.max, 2 * self.model.limit)
            self.limit.value = self.model.limit
            self.obstacle.options = list(self.model.env.ids)
        finally:
            self._busy = False
        self.refresh()

    def set_limit(self, limit: float) -> None:
        self.model.set_limit(float(limit))
        self.playback = None
        self.refresh()

    def select(self, k: int | None) -> None:
        if k is not None and 0 <= k < len(self.model.workspaces):
            self.model.selected = k
            self.refresh()

    def move(self, oid: str, dx: float, dy: float) -> bool:
        """Move obstacle ``oid`` by ``(dx, dy)`` (as far as it fits); True if it moved."""
        if oid not in self.model.env.index:
            raise CablebotError(f"no obstacle {oid!r}; obstacles are {', '.join(self.model.env.ids)}")
        moved = self.model.move_obstacle(oid, dx, dy)
        self.playback = None
        self.refresh()
        if not moved:
            self.status.value = f"obstacle {oid} cannot move that way (it would hit something)"
        return moved

    def add_task(self, p: tuple[float, float]) -> None:
        self.model.add_task(p)
        self.playback = None
        self.refresh()

    def remove_task(self) -> None:
        if not self.model.tasks:
            raise CablebotError("there are no tasks to remove")
        self.model.remove_task(len(self.model.tasks) - 1)
        self.playback = None
        self.refresh()

    def plan(self) -> Any:
        """Plan the tour in the highlighted workspace and show its first sample."""
        from cablebot.core.tour import plan_tour

        m = self.model
        if m.robot is None:
            raise CablebotError(f"level {self.level.name!r} has no robot: no tour")
        level = m.to_level()
        plan = plan_tour(level, workspace=m.selected, boundaries=m.workspaces)
        self.playback = Playback(level, plan)
        self._busy = True
        try:
            self.scrub.max = self.player.max = len(plan.samples) - 1
            self.scrub.value = self.player.value = 0
        finally:
            self._busy = False
        self.refresh()
        return plan

    def frame(self, k: int) -> None:
        """Show tour sample ``k``."""
        if self.playback is None:
            return
        samples = self.playback.samples
        self.playback.t = samples[max(0, min(int(k), len(samples) - 1))].t
        self.refresh()

    # -- output ---------------------------------------------------------------------
    def scene(self) -> Scene:
        s = level_scene(self.level, model=self.model)
        if self.playback is not None:
            robot, cables, done = self.playback.state()
            s.robot, s.cables, s.tasks_done, s.cable_words = robot, cables, done, None
            s.tour, s.forces, s.statics = self.playback.plan.path, [], ""
        return s

    def png(self) -> bytes:
        """The current picture as PNG bytes."""
        return png_bytes(render_surface(self.scene(), DEFAULT_LAYERS, (self.size, self.size)))

    def table_text(self) -> str:
        from .commands.play import workspace_table

        return workspace_table(self.model.workspaces, self.model.selected)

    def refresh(self) -> None:
        m = self.model
        self._busy = True
        try:
            self.workspace.options = [(f"{k}: area {b.area:.0f}", k) for k, b in enumerate(m.workspaces)]
            self.workspace.value = m.selected if m.workspaces else None
        finally:
            self._busy = False
        self.image.value = self.png()
        words = " | ".join(str(x) or "(empty)" for x in m.words())
        self.status.value = (f"{len(m.workspaces)} valid workspaces with L = {m.limit:g}; "
                             f"cable words {words or '-'}" + (f"; {m.error}" if m.error else ""))
        self.table.value = f"<pre>{self.table_text()}</pre>"
