"""The interactive sandbox, ``cablebot play`` (docs/design.md §5): pygame-ce, a window or headless.

The loop is: events, then a fixed-step update, then draw.  The window holds no rule of its
own: it turns pygame events into calls of the one
:class:`~cablebot.sandbox.controller.controller.Controller` (window pixels to world points, key
codes to key names) and draws the controller's scene.  Its own keys are quit, help and
screenshot (:data:`WINDOW_KEYS`).

Mouse: drag an obstacle to move it; drag an anchor to slide it along the boundary; click near
the boundary to add an anchor; click in free space to add a task; right-click an anchor or a
task to remove it.  Keys: see :data:`HELP` (``h`` shows it on screen).

Headless (``SDL_VIDEODRIVER=dummy``) the same app runs a script of input events
(:mod:`cablebot.sandbox.app.script`), which is how the tests drive it.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cablebot.core import CablebotError, Level
from cablebot.sandbox.controller.controller import Controller
from cablebot.sandbox.controller.front import FrontEnd
from cablebot.sandbox.controller.keys import HELP_KEYS
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.model.pointer import EDIT_KEYS, Drag, coalesce_motions
from cablebot.sandbox.progress import default_output
from cablebot.sandbox.render.backdrop import Backdrop
from cablebot.sandbox.render.canvas import PygameCanvas
from cablebot.sandbox.render.design import draw_design_panel
from cablebot.sandbox.render.scene import Scene, draw_scene, make_view

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # keep stdout for results

__all__ = ["App", "HELP", "has_display"]

FPS = 60
HELP = (
    ("drag obstacle", "move it (workspaces follow)"),
    ("drag anchor", "slide it along the boundary"),
    ("click boundary", "add an anchor"),
    ("click free space", "add a task"),
    ("right-click", "remove an anchor or a task"),
    *HELP_KEYS,
    *EDIT_KEYS,
    ("ctrl-s", "save the level"),
    ("p", "screenshot (PNG)"),
    ("h", "this help"),
    ("q", "quit"),
)


def has_display() -> bool:
    """Is there a screen to open a window on?"""
    if os.environ.get("SDL_VIDEODRIVER") in ("dummy", "offscreen"):
        return False
    if os.name == "nt" or os.uname().sysname == "Darwin":
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


class App(FrontEnd):
    """One level in a pygame window (or an off-screen surface when headless)."""

    def __init__(self, level: Level, *, size: tuple[int, int] = (800, 800), headless: bool = False,
                 recompute: str = "process", save_path: str | Path | None = None,
                 physics: bool = True, zoom: float = 1.0) -> None:
        import pygame

        if headless:
            os.environ["SDL_VIDEODRIVER"] = "dummy"
        pygame.display.init()
        pygame.font.init()
        self.pg = pygame
        if not 0.25 <= zoom <= 4:
            raise CablebotError(f"zoom {zoom:g} out of range (0.25 .. 4)")
        self.zoom = zoom
        self.window = pygame.display.set_mode((round(size[0] * zoom), round(size[1] * zoom)))
        # the scene is drawn at ``size`` and scaled to the window, so a projector gets big text
        self.screen = self.window if zoom == 1 else pygame.Surface(size)
        # SDL falls back to an off-screen driver when no display can be opened
        self.headless = headless or pygame.display.get_driver() in ("dummy", "offscreen")
        pygame.display.set_caption(f"cablebot - {level.title or level.name}")
        self.level = level
        self.controller = c = Controller(level, recompute=recompute, physics=physics)
        c.save_path = Path(save_path) if save_path else default_output(f"{level.name}-edited.json")
        c.default_save = save_path is None  # only the default folder (./cablebot-out/) is created
        self.view = make_view(level.environment, size, lesson=level.lesson is not None)
        self.canvas = PygameCanvas(self.screen, self.view)
        self._view_key = self._wanted_view()
        c.pixel = 1 / self.view.scale
        self.backdrop = Backdrop()  # the room and the workspaces, kept while they do not change
        self.show_help = False
        self.running = True
        self.shots = self.frames = 0
        self.frame_seconds = 1 / FPS

    @property
    def drag(self) -> Drag | None:
        """The drag in progress (the window's mouse), if any."""
        return self.controller.pointer.drag

    # -- events -------------------------------------------------------------------------
    def handle(self, ev: Any) -> None:
        """Turn one pygame event into a controller call; a refusal is already the status message."""
        pg, c = self.pg, self.controller
        try:
            if ev.type == pg.QUIT:
                self.running = False
            elif ev.type == pg.MOUSEBUTTONDOWN:
                pos = self._unzoom(ev.pos)
                c.press(self.view.to_world(pos), ev.button, inside=self.view.contains_screen(pos))
            elif ev.type == pg.MOUSEMOTION:
                c.move(self.view.to_world(self._unzoom(ev.pos)))
            elif ev.type == pg.MOUSEBUTTONUP:
                c.release()
            elif ev.type == pg.KEYDOWN:
                self._key(ev)
        except CablebotError:
            pass  # the controller put the reason on the status line

    def _unzoom(self, pos: tuple[int, int]) -> tuple[int, int]:
        """Window pixels to the scene's pixels."""
        return (round(pos[0] / self.zoom), round(pos[1] / self.zoom))

    def _key(self, ev: Any) -> None:
        pg, c = self.pg, self.controller
        name = "f1" if ev.key == pg.K_F1 else pg.key.name(ev.key)
        if not c.typing and name in WINDOW_KEYS:
            WINDOW_KEYS[name](self)
            return
        c.key(name, ctrl=bool(ev.mod & pg.KMOD_CTRL), shift=bool(ev.mod & pg.KMOD_SHIFT),
              char=getattr(ev, "unicode", "") or "")

    # -- actions ------------------------------------------------------------------------
    def play(self) -> Playback:
        """Plan the tour in the highlighted workspace (§VI) and start playing it."""
        return self.controller.play()

    def end_tour(self) -> None:
        self.controller.end_tour()

    def save(self) -> Path:
        """Save the level (ctrl-s): see :meth:`~cablebot.sandbox.controller.edit.EditActions.save`."""
        return self.controller.save()

    def screenshot(self, path: str | Path | None = None) -> Path:
        self.draw()
        if path is None:
            self.shots += 1
            path = default_output(f"{self.level.name}-{self.shots:03d}.png")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        if self.window is not self.screen:
            self.pg.transform.smoothscale(self.screen, self.window.get_size(), self.window)
        self.pg.image.save(self.window, str(path))
        self.message = f"screenshot {path}"
        return path

    def toggle_help(self) -> None:
        self.show_help = not self.show_help

    def quit(self) -> None:
        self.running = False

    # -- frame --------------------------------------------------------------------------
    def update(self, dt: float) -> None:
        self.controller.tick(dt)

    def scene(self) -> Scene:
        return self.controller.scene(extra=self._fps())

    def status(self) -> str:
        return self.controller.status(extra=self._fps())

    def _fps(self) -> list[str]:
        """The window's own parts of the status line: its frame rate and the help key."""
        fps = 1 / self.frame_seconds if self.frame_seconds > 0 else 0
        return [f"{fps:.0f} fps", "h: help"]

    def _wanted_view(self) -> tuple[float, float, bool]:
        env = self.controller.model.env
        return (env.width, env.height, self.controller.sketching)

    def draw(self) -> None:
        c = self.controller
        if self._wanted_view() != self._view_key:  # the room was resized, or sketch mode's panel
            self.view = self.canvas.view = make_view(c.model.env, self.view.size, sketch=c.sketching,
                                                     lesson=self.level.lesson is not None)
            self._view_key = self._wanted_view()
            c.pixel = 1 / self.view.scale
        draw_scene(self.canvas, self.scene(), c.shown_layers(), self.backdrop)
        if c.whatif.panel_open:
            draw_design_panel(self.canvas, c.whatif)
        if self.show_help:
            self._draw_help()

    def _draw_help(self) -> None:
        c = self.canvas
        w, h = self.view.size
        row = min(26, (h - 110) // len(HELP))  # every line fits a small window too
        c.panel((40, 60, w - 80, 44 + row * len(HELP)), (20, 20, 30, 225))
        c.text((60, 72), "cablebot: keys and mouse", color=(255, 230, 120), size=26,
               anchor="topleft", screen=True)
        for i, (k, what) in enumerate(HELP):
            y = 104 + row * i
            c.text((60, y), k, color=(255, 255, 255), size=min(21, row - 3), anchor="topleft", screen=True)
            c.text((230, y), what, color=(210, 210, 220), size=min(21, row - 3), anchor="topleft",
                   screen=True)

    def frame(self, events: list[Any] | None = None, dt: float = 1 / FPS) -> None:
        """One turn of the loop: events, update, draw."""
        t0 = time.perf_counter()
        events = self.pg.event.get() if events is None else events
        if not self.sketching:  # a sketch keeps every point the mouse went through
            events = coalesce_motions(events, self.pg.MOUSEMOTION)
        for ev in events:
            self.handle(ev)
        self.update(dt)
        self.draw()
        if self.window is not self.screen:
            self.pg.transform.smoothscale(self.screen, self.window.get_size(), self.window)
        if not self.headless:
            self.pg.display.flip()
        self.frames += 1
        self.frame_seconds = 0.9 * self.frame_seconds + 0.1 * (time.perf_counter() - t0)

    def run(self) -> int:
        """The interactive loop (a window)."""
        while self.running:
            self.frame()
            self.pace()
        self.close()
        return 0

    def pace(self) -> None:
        """Wait for the next 1/60 s tick: sleep most of it, spin the last millisecond
        (a plain sleep overshoots on a busy machine and the frame rate falls short of 60)."""
        period = 1 / FPS
        now = time.perf_counter()
        deadline = getattr(self, "_deadline", now) + period
        if deadline < now - period:  # fell behind: do not try to catch up with a burst
            deadline = now
        if deadline - now > 0.002:
            time.sleep(deadline - now - 0.0015)
        while time.perf_counter() < deadline:
            pass
        self._deadline = deadline

    def close(self) -> None:
        self.controller.close()
        self.pg.display.quit()


WINDOW_KEYS: dict[str, Callable[[App], object]] = {
    "q": App.quit, "h": App.toggle_help, "f1": App.toggle_help, "p": lambda app: app.screenshot(),
}
"""The window's own keys (the controller's are :data:`cablebot.sandbox.controller.keys.KEYS`)."""
