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
from dataclasses import replace
from pathlib import Path
from typing import Any

from cablebot.core import CablebotError, Level
from cablebot.sandbox.controller.controller import Controller
from cablebot.sandbox.controller.front import FrontEnd
from cablebot.sandbox.controller.keys import HELP_KEYS
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.model.pointer import EDIT_KEYS, Drag, coalesce_motions
from cablebot.sandbox.progress import default_output, unwritable
from cablebot.sandbox.render.backdrop import Backdrop
from cablebot.sandbox.render.canvas import PygameCanvas
from cablebot.sandbox.render.design import draw_design_panel
from cablebot.sandbox.render.scene import Scene, draw_scene, make_view
from cablebot.sandbox.render.view import View

from .layout import DEFAULT_SIZE, fit_window, split
from .layout import projector as projector_size
from .side import draw_side, room_status, title_beside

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

    def __init__(self, level: Level, *, size: tuple[int, int] | None = None, headless: bool = False,
                 recompute: str = "process", save_path: str | Path | None = None,
                 physics: bool = True, zoom: float = 1.0, panel: bool | None = None,
                 projector: bool = False) -> None:
        import pygame

        if headless:
            os.environ["SDL_VIDEODRIVER"] = "dummy"
        pygame.display.init()
        pygame.font.init()
        self.pg = pygame
        if not 0.25 <= zoom <= 4:
            raise CablebotError(f"zoom {zoom:g} out of range (0.25 .. 4)")
        # SDL falls back to an off-screen driver when no display can be opened
        self.headless = headless or pygame.display.get_driver() in ("dummy", "offscreen")
        # the window: a side panel beside the room, never larger than the display (issue 22)
        self.panel = (not self.headless or projector) if panel is None else panel
        displays = [] if self.headless else pygame.display.get_desktop_sizes()
        desktop = displays[0] if displays else None
        if projector:  # the whole display (its size is the window's, so nothing to fit)
            size, zoom = projector_size(desktop or size or (1280, 720))
        else:
            size, zoom = fit_window(size or (DEFAULT_SIZE if self.panel else (800, 800)), zoom, desktop)
        self.zoom = zoom
        flags = 0 if self.headless else pygame.RESIZABLE
        self.window = pygame.display.set_mode((round(size[0] * zoom), round(size[1] * zoom)), flags)
        pygame.display.set_caption(f"cablebot - {level.title or level.name}")
        self.level = level
        self.controller = c = Controller(level, recompute=recompute, physics=physics)
        c.save_path = Path(save_path) if save_path else default_output(f"{level.name}-edited.json")
        c.default_save = save_path is None  # only the default folder (./cablebot-out/) is created
        self._layout(size)
        self.show_help = False  # this mode's keys (h), in the side panel
        self.show_info = False  # the level's description (i)
        self.mode = "explore"  # chosen by its key (modes.MODE_KEYS); see side.current_mode
        self._quit_asked = False
        self.next_level: str | None = None  # ctrl-n at the end of a lesson: the window opens it
        self.painted: Any = None  # what the side panel drew where (tests)
        self.running = True
        self.shots = self.frames = 0
        self.frame_seconds = 1 / FPS

    def _layout(self, size: tuple[int, int]) -> None:
        """Surfaces, view and canvases for a logical ``size`` (the window is ``size x zoom``): the
        scene in its part of the window, the side panel beside it."""
        self.screen = self.window if self.zoom == 1 else self.pg.Surface(size)
        self.split = split(size) if self.panel else None
        rect = self.split.scene if self.split else (0, 0, *size)
        self.scene_surface = self.screen.subsurface(rect) if self.split else self.screen
        self.canvas = PygameCanvas(self.scene_surface, View(1, 1, self.scene_surface.get_size()))
        self.remake_view()
        self.panel_canvas = PygameCanvas(self.screen, View(1, 1, size))
        self.backdrop = Backdrop()  # the room and the workspaces, kept while they do not change

    def remake_view(self) -> None:
        """The room's view.  With the side panel it is the same in every mode: sketch mode does
        not move the room (the sketches' words and the lesson go beside it)."""
        c = self.controller
        size = self.scene_surface.get_size()
        panel = self.split is not None
        self.view = self.canvas.view = make_view(c.model.env, size, sketch=c.sketching and not panel,
                                                 lesson=self.level.lesson is not None and not panel)
        self._view_key = self._wanted_view()
        c.pixel = 1 / self.view.scale

    def resize(self, window_size: tuple[int, int]) -> None:
        """The window was resized: lay the scene and the panel out again at the same zoom."""
        w, h = max(320, window_size[0]), max(240, window_size[1])
        self.window = self.pg.display.set_mode((w, h), 0 if self.headless else self.pg.RESIZABLE)
        self._layout((round(w / self.zoom), round(h / self.zoom)))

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
            elif ev.type == pg.VIDEORESIZE:
                self.resize(ev.size)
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
        name = pg.key.name(ev.key)
        if not c.typing and name == "n" and ev.mod & pg.KMOD_CTRL:
            self.next_lesson()
            return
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
        named = path is not None
        if path is None:
            self.shots += 1
            path = default_output(f"{self.level.name}-{self.shots:03d}.png")
        path = Path(path)
        why = unwritable(path) if named else unwritable(path.parent, folder=True)  # before drawing into it
        if why is not None:
            self.message = f"no screenshot: cannot write {str(path)!r}: {why}"
            raise CablebotError(self.message)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.draw()
        if self.window is not self.screen:
            self.pg.transform.smoothscale(self.screen, self.window.get_size(), self.window)
        self.pg.image.save(self.window, str(path))
        self.message = f"screenshot {path}"
        return path

    def toggle_help(self) -> None:
        self.show_help = not self.show_help

    def quit(self) -> None:
        """``q``: quit, but first ask when there are edits ctrl-s has not saved."""
        if self.controller.unsaved and not self._quit_asked:
            self._quit_asked = True
            self.message = "unsaved edits: ctrl-s saves them; q again quits without saving"
            return
        self.running = False

    def toggle_info(self) -> None:
        """``i``: the level's description in the side panel."""
        self.show_info = not self.show_info
        self.message = "the level's description is beside the room (i hides it)" if self.show_info \
            else "description hidden"

    def enter_mode(self, mode: str) -> None:
        """``x`` explore, ``r`` tour: leave sketch mode and the edit tool (the other modes have
        their own keys: e, w, m, d)."""
        c = self.controller
        if c.sketching:
            c.set_sketching(False)
        if getattr(c.pointer, "tool", "") == "edit":
            c.key("e")
        self.mode = mode
        self.message = {"explore": "explore: drag obstacles and winches; tab: the next workspace",
                        "tour": "tour: click to add tasks; space plans the tour and plays it"}[mode]

    def next_lesson(self) -> None:
        """``ctrl-n`` after a lesson's last step: the window closes and the next lesson opens."""
        lesson = self.model.lesson
        if lesson is None or not lesson.finished or lesson.lesson.next is None:
            self.message = "ctrl-n opens the next lesson once this one is complete"
            return
        self.next_level = lesson.lesson.next
        self.running = False

    # -- frame --------------------------------------------------------------------------
    def update(self, dt: float) -> None:
        self.controller.tick(dt)

    def scene(self) -> Scene:
        if self.split is None:
            return self.controller.scene(extra=self._fps())
        # beside the room: the message, the lesson, the diagnostics; the room keeps its own state
        scene = self.controller.scene()
        title = "" if title_beside(self, scene.title) else scene.title  # too long: in the panel
        return replace(scene, title=title, status=room_status(self), lesson=(), panels_outside=True)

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
            self.remake_view()
        scene = self.scene()
        draw_scene(self.canvas, scene, c.shown_layers(), self.backdrop)
        if c.whatif.panel_open:
            draw_design_panel(self.canvas, c.whatif)
        if self.split is not None:
            self.painted = draw_side(self, self.panel_canvas, scene)
        elif self.show_help:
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
    "q": App.quit, "h": App.toggle_help, "p": lambda app: app.screenshot(),
    "i": App.toggle_info, "x": lambda app: app.enter_mode("explore"), "r": lambda app: app.enter_mode("tour"),
}
"""The window's own keys (the controller's are :data:`cablebot.sandbox.controller.keys.KEYS`)."""
