"""The interactive sandbox, ``cablebot play`` (docs/design.md §5): pygame-ce, a window or headless.

The loop is: events, then a fixed-step update, then draw.  The app edits a
:class:`~cablebot.sandbox.model.model.Model` (which recomputes the valid workspaces, §III-H, off the main
loop so dragging keeps the frame rate; the status line says "pending" meanwhile), plans tours
with :func:`cablebot.core.tour.plan_tour` (§VI) and plays them (:mod:`cablebot.sandbox.model.playback`).

Mouse: drag an obstacle to move it; drag an anchor to slide it along the boundary; click near
the boundary to add an anchor; click in free space to add a task; right-click an anchor or a
task to remove it.  Keys: see :data:`HELP` (``h`` shows it on screen).

Headless (``SDL_VIDEODRIVER=dummy``) the same app runs a script of input events
(:mod:`cablebot.sandbox.app.script`), which is how the tests drive it.
"""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Any

from cablebot.core import EMPTY, CablebotError, Level, VisibilityGraph, fitting_level, plan_tour, save_level
from cablebot.sandbox.controller.whatif import (
    begin_drag,
    end_drag,
    overlay,
    scenario_choices,
    scenario_state,
    start_scenarios,
    tick_scenarios,
)
from cablebot.sandbox.model.design import WhatIf
from cablebot.sandbox.model.model import Model
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.model.pointer import EDIT_KEYS, PICK_PX, Drag, Pointer, coalesce_motions
from cablebot.sandbox.model.sketch import SKETCH_HIDES
from cablebot.sandbox.physics.polyline import robot_first
from cablebot.sandbox.progress import count, default_output
from cablebot.sandbox.render.backdrop import Backdrop
from cablebot.sandbox.render.canvas import PygameCanvas
from cablebot.sandbox.render.design import draw_design_panel
from cablebot.sandbox.render.scene import DEFAULT_LAYERS, LAYERS, Scene, draw_scene, make_view, statics_arrows
from cablebot.sandbox.render.view import View

from .layout import DEFAULT_SIZE, fit_window, split
from .layout import projector as projector_size
from .side import draw_side, room_status
from .teach import sketch_key, type_key, view_options

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # keep stdout for results

__all__ = ["App", "HELP", "has_display"]

FPS = 60
HELP = (
    ("drag obstacle", "move it (workspaces follow)"),
    ("drag anchor", "slide it along the boundary"),
    ("click boundary", "add an anchor"),
    ("click free space", "add a task"),
    ("right-click", "remove an anchor or a task"),
    ("tab / shift-tab", "next / previous workspace"),
    ("[ / ]", "L down / up by 5%"),
    ("space", "plan the tour and play / pause"),
    ("w", "sketch mode: drag to draw a path, see its ray crossings and word"),
    ("t / c", "in sketch mode: pull taut / compare the two sketches (right-click clears)"),
    ("enter", "lesson: type a prediction (enter again when done)"),
    ("d / shift-d", "design: best winch positions / next objective (drag a winch: heat strip)"),
    ("n", "single step (paused)"),
    ("- / =", "slower / faster"),
    ("y", "physics on / off for the tour and the scenarios"),
    ("escape", "stop the tour or the scenarios"),
    ("m", "scenarios (§IV-C): all, then each alone, then off; space pauses"),
    (", / .", "scenarios: previous / next stage (pauses)"),
    ("left / right", "scenarios: scrub back / forward 0.5 s"),
    ("1 .. 5", "layers: " + "  ".join(f"{i + 1} {n}" for i, n in enumerate(LAYERS[:5]))),
    ("6 .. 0", "layers: " + "  ".join(f"{(i + 6) % 10} {n}" for i, n in enumerate(LAYERS[5:10]))),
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


class App:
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
        desktop = None if self.headless else (pygame.display.get_desktop_sizes() or [None])[0]
        if projector:  # the whole display (its size is the window's, so nothing to fit)
            size, zoom = projector_size(desktop or size or (1280, 720))
        else:
            size, zoom = fit_window(size or (DEFAULT_SIZE if self.panel else (800, 800)), zoom, desktop)
        self.zoom = zoom
        flags = 0 if self.headless else pygame.RESIZABLE
        self.window = pygame.display.set_mode((round(size[0] * zoom), round(size[1] * zoom)), flags)
        pygame.display.set_caption(f"cablebot - {level.title or level.name}")
        self.level = level
        self.model = Model(level, mode=recompute)
        # the what-if heat strip never blocks the frame: a "sync" app still scores it on a thread
        self.whatif = WhatIf(self.model, mode="thread" if recompute == "sync" else recompute)
        self.sketching = False
        self._layout(size)
        self.backdrop = Backdrop()  # the room and the workspaces, kept while they do not change
        self.layers = set(DEFAULT_LAYERS)
        self.pointer = Pointer(self.model)
        self.playback: Playback | None = None
        self.physics = physics
        self.show_help = False  # this mode's keys (h), in the side panel
        self.show_info = False  # the level's description (i)
        self.mode = "explore"  # chosen by its key (modes.MODE_KEYS); see side.current_mode
        self.scenario_rate: float | None = None  # scenario clock seconds per real second
        self._quit_asked = False
        self._saved_edits = 0
        self.next_level: str | None = None  # ctrl-n at the end of a lesson: the window opens it
        self.running, self.message = True, "h: this mode's keys"
        self.save_path = Path(save_path) if save_path else default_output(f"{level.name}-edited.json")
        self._default_save = save_path is None  # only the default folder (./cablebot-out/) is created
        self.save_error: str | None = None  # why the last ctrl-s did not save (scripts exit 2 on it)
        self._may_overwrite: set[Path] = set()
        self.shots = self.frames = 0
        self.frame_seconds = 1 / FPS
        self.plan_seconds: float | None = None
        self._plan_edits = -1
        self._graph: Any = None
        self._graph_key: Any = None
        self._statics_key: Any = None
        self._statics: tuple[list[Any], str] = ([], "")

    def _layout(self, size: tuple[int, int]) -> None:
        """Surfaces, view and canvases for a logical ``size`` (the window is ``size x zoom``): the
        scene in its part of the window, the side panel beside it."""
        pg = self.pg
        self.screen = self.window if self.zoom == 1 else pg.Surface(size)
        self.split = split(size) if self.panel else None
        rect = self.split.scene if self.split else (0, 0, *size)
        self.scene_surface = self.screen.subsurface(rect) if self.split else self.screen
        self.remake_view()
        self.panel_canvas = PygameCanvas(self.screen, View(1, 1, size))
        self.backdrop = Backdrop()

    def remake_view(self) -> None:
        """The room's view; with the side panel it is the same in every mode (sketch mode does
        not move the room: the sketches' words go beside it)."""
        size = self.scene_surface.get_size()
        opts = view_options(self.level, size)
        if self.split:
            opts["lesson"] = False
        sketch = self.sketching and not self.split
        self.view = make_view(self.model.env, size, sketch=sketch, **opts)
        if getattr(self, "canvas", None) is None or self.canvas.surface is not self.scene_surface:
            self.canvas = PygameCanvas(self.scene_surface, self.view)
        self.canvas.view = self.view

    def resize(self, window_size: tuple[int, int]) -> None:
        """The window was resized: lay the scene and the panel out again at the same zoom."""
        w, h = max(320, window_size[0]), max(240, window_size[1])
        if not self.headless:
            self.window = self.pg.display.set_mode((w, h), self.pg.RESIZABLE)
        else:
            self.window = self.pg.display.set_mode((w, h))
        self._layout((round(w / self.zoom), round(h / self.zoom)))

    # -- events -------------------------------------------------------------------------
    def handle(self, ev: Any) -> None:
        """Dispatch one pygame event; user errors become a status message, never a crash."""
        pg = self.pg
        touring = self.playback is not None and not self.playback.finished
        try:
            if ev.type == pg.QUIT:
                self.running = False
            elif ev.type == pg.VIDEORESIZE:
                self.resize(ev.size)
            elif ev.type == pg.MOUSEBUTTONDOWN:
                self._mouse_down(self._unzoom(ev.pos), ev.button)
            elif ev.type == pg.MOUSEMOTION:
                self._mouse_move(self._unzoom(ev.pos))
            elif ev.type == pg.MOUSEBUTTONUP:
                self._mouse_up()
            elif ev.type == pg.KEYDOWN:
                if self.model.lesson is not None and self.model.lesson.typing is not None:
                    type_key(self, ev)
                else:
                    self._key(ev.key, ev.mod)
        except CablebotError as exc:
            self.message = str(exc)
        if touring and self.playback is None and not self.message.startswith("tour stopped"):
            self.message = f"tour stopped where the robot was; {self.message}"

    def _unzoom(self, pos: tuple[int, int]) -> tuple[int, int]:
        """Window pixels to the scene's pixels."""
        return (round(pos[0] / self.zoom), round(pos[1] / self.zoom))

    def _mouse_down(self, pos: tuple[int, int], button: int) -> None:
        w = self.view.to_world(pos)
        if self.sketching:  # sketch mode (:mod:`cablebot.sandbox.model.sketch`): the mouse draws
            if button == 3:
                self.model.sketch.clear()
            elif button == 1:
                self.model.sketch.begin(w, snap=PICK_PX / self.view.scale)
            self.message = self.model.sketch.message
            return
        if button in (1, 3):
            self.end_tour()  # an edit starts from where the tour left the robot
        msg = self.pointer.press(w, button, radius=PICK_PX / self.view.scale,
                                 inside=self.view.contains_screen(pos))
        if msg is not None:
            self.message = msg
        begin_drag(self.model, self.whatif, self.pointer.drag)

    def _mouse_move(self, pos: tuple[int, int]) -> None:
        if self.sketching and self.model.sketch.drawing:
            self.model.sketch.draw_to(self.view.to_world(pos))
            self.message = self.model.sketch.message
            return
        d, m = self.pointer.drag, self.model
        before = (m.env, tuple(m.anchors))
        self.pointer.move(self.view.to_world(pos))
        if d is not None and d.kind == "obstacle" and m.env is not before[0]:
            z = m.env.obstacle(d.key).rep
            self.message = f"moved obstacle {d.key} (its point to ({z[0]:.1f}, {z[1]:.1f}))"
        elif d is not None and d.kind == "anchor" and tuple(m.anchors) != before[1]:
            a = m.anchors[d.key]
            self.message = f"moved anchor c{d.key + 1} to ({a[0]:g}, {a[1]:g})"

    def _mouse_up(self) -> None:
        self.message = end_drag(self.model, self.whatif) or self.message
        self.pointer.release()
        if self.sketching and self.model.sketch.drawing:
            self.model.sketch.end(snap=12 / self.view.scale)
            self.message = self.model.sketch.message

    @property
    def drag(self) -> Drag | None:
        return self.pointer.drag

    def _key(self, key: int, mod: int) -> None:
        pg, m = self.pg, self.model
        name = pg.key.name(key)
        if self.whatif.panel_open and self._panel_key(name):
            return
        if name == "w" or (self.sketching and name in ("t", "c")):
            sketch_key(self, name)  # sketch mode: before the edit keys (t drops a triangle)
            return
        # while scenarios play, , and . step their stages; otherwise they resize an obstacle
        scenario_key = m.scenario is not None and name in (",", ".")
        edit = None if scenario_key else self.pointer.key(name, ctrl=bool(mod & pg.KMOD_CTRL),
                                                           shift=bool(mod & pg.KMOD_SHIFT))
        if edit is not None:
            self.message = edit
        elif name == "d":
            self._design_key(bool(mod & pg.KMOD_SHIFT))
        elif name == "q":
            self._quit()
        elif name == "h" or key == pg.K_F1:
            self.show_help = not self.show_help
        elif name == "i":
            self.show_info = not self.show_info
            self.message = "the level's description: i hides it" if self.show_info else "description hidden"
        elif name in ("x", "r"):
            self._enter_mode("explore" if name == "x" else "tour")
        elif name == "n" and mod & pg.KMOD_CTRL:
            self._next_lesson()
        elif name in ("tab", "[", "]"):
            self._workspace_key(name, bool(mod & pg.KMOD_SHIFT))
        elif name == "s" and mod & pg.KMOD_CTRL:
            self.save()
        elif name == "p":
            self.screenshot()
        elif name in ("m", ",", ".", "left", "right") or (name == "space" and m.scenario):
            self._scenario_key(name)
        elif name == "space":
            self._toggle_play()
        elif name == "return":
            sketch_key(self, name)  # a lesson's prediction
        elif name == "n" and self.playback is not None:
            self.playback.paused = True
            self.playback.advance(1 / FPS * 10, force=True)
        elif name in ("-", "=") and self.playback is not None and not mod & pg.KMOD_CTRL:
            self.playback.speed = max(0.25, min(16.0, self.playback.speed * (0.5 if name == "-" else 2)))
            self.message = f"speed {self.playback.speed:g}x"
        elif name == "y":
            self.physics = not self.physics
            self.message = f"physics {'on' if self.physics else 'off'} (next tour or scenarios)"
        elif name == "escape":
            self._escape()
        elif name.isdigit():
            i = (int(name) - 1) % 10
            if i < len(LAYERS):
                self.layers ^= {LAYERS[i]}
                self.message = f"layer {LAYERS[i]} {'on' if LAYERS[i] in self.layers else 'off'}"

    def _quit(self) -> None:
        """``q``: quit, but first ask when there are edits ctrl-s has not saved."""
        unsaved = self.model.edits != self._saved_edits
        if unsaved and not self._quit_asked:
            self._quit_asked = True
            self.message = "unsaved edits: ctrl-s saves them; q again quits without saving"
            return
        self.running = False

    def _enter_mode(self, mode: str) -> None:
        """``x`` explore, ``r`` tour: leave sketch mode and the edit tool (the other modes have
        their own keys: e, w, m, d)."""
        if self.sketching:
            sketch_key(self, "w")
        if getattr(self.pointer, "tool", "") == "edit":
            self.pointer.key("e", ctrl=False, shift=False)
        self.mode = mode
        self.message = {"explore": "explore: drag obstacles and winches, tab: next workspace",
                        "tour": "tour: click to add tasks, space plans the tour and plays it"}[mode]

    def _next_lesson(self) -> None:
        """``ctrl-n`` after a lesson's last step: open the next lesson of the course."""
        lesson = self.model.lesson
        if lesson is None or not lesson.finished or lesson.lesson.next is None:
            raise CablebotError("ctrl-n opens the next lesson once this one is complete")
        self.next_level = lesson.lesson.next
        self.running = False

    def _escape(self) -> None:
        """``escape``: stop the tour (the robot stays where it is) and the scenario playback."""
        touring = self.playback is not None
        self.end_tour()
        self.model.stop_scenarios()
        self.message = ("tour stopped: the robot and cables stay where it left them" if touring
                        else "stopped")

    def _design_key(self, shift: bool) -> None:
        """``d``: the design panel; ``shift-d``: its next objective."""
        if shift:
            self.message = f"design objective: {self.whatif.cycle_objective()}"
        else:
            self.whatif.start_design()

    def _workspace_key(self, name: str, shift: bool) -> None:
        """``tab`` / ``shift-tab``: the next / previous workspace; ``[`` ``]``: L down / up 5%."""
        m = self.model
        if name == "tab":
            m.cycle(-1 if shift else 1)
            own = " (the cables' own)" if m.selected == m.own else ""
            self.message = f"selected workspace #{m.selected + 1}/{len(m.workspaces)}{own}"
            return
        self.end_tour()
        m.set_limit(round(m.limit * (0.95 if name == "[" else 1.05), 1))
        self.message = f"{'lowered' if name == '[' else 'raised'} the length limit by 5%"

    def _panel_key(self, name: str) -> bool:
        """Keys of the open design panel: digits choose, return applies, escape closes."""
        w = self.whatif
        if name.isdigit() and name != "0":
            w.choose(int(name) - 1)
        elif name == "return":
            w.apply()
            self.message = w.message
        elif name == "escape":
            w.close_panel()
        else:
            return False
        return True

    # -- actions ------------------------------------------------------------------------
    def _scenario_key(self, name: str) -> None:
        """Scenario playback (§IV-C): m cycles all / each / off; space, ',', '.', arrows drive it."""
        m = self.model
        if name == "m":
            choices = [which for _, which in scenario_choices(self.level)]
            k = self._scenario_choice = (getattr(self, "_scenario_choice", -1) + 1) % (len(choices) + 1)
            if k == len(choices):
                m.stop_scenarios()
                self.message = "scenarios off"
                return
            self.playback = None
            self.message = start_scenarios(m, choices[k], self.physics) + " (y: physics, m: next choice)"
            self._scenario_edits = m.edits
            return
        sp = m.scenario
        if sp is None:
            self.message = "m plays the level's scenarios first"
        elif name == "space" and sp.finished:
            sp.scrub(0.0)  # from the start again
            sp.paused = False
        elif name == "space":
            sp.toggle()
        elif name in (",", "."):
            sp.step(-1 if name == "," else 1)
        else:
            sp.paused = True
            sp.scrub(sp.t + (-0.5 if name == "left" else 0.5))

    def _toggle_play(self) -> None:
        if self.playback is not None and not self.playback.finished and self._plan_edits == self.model.edits:
            self.playback.paused = not self.playback.paused
            return
        self.play()

    def play(self) -> Playback:
        """Plan the tour in the selected workspace (§VI) and start playing it."""

        m = self.model
        m.settle(partial=True)  # the cables' own workspace is enough to plan in
        if not m.workspaces:
            m.settle()
        if m.robot is None:
            raise CablebotError("this level has no robot: nothing to play")
        self.end_tour()
        m.settle()
        self._require_own_workspace()
        level = m.to_level()
        t0 = time.perf_counter()
        plan = plan_tour(level, workspace=m.selected, boundaries=m.workspaces)
        self.plan_seconds = time.perf_counter() - t0
        self.playback = Playback(level, plan, physics=self.physics)
        self._plan_edits = m.edits
        self.message = self.playback.physics_error or (
            f"tour: {count(len(plan.order), 'task')}, length {plan.length:.1f}")
        return self.playback

    def _require_own_workspace(self) -> None:
        """A tour moves the robot inside the workspace its cables define (§IV-A): a cable cannot
        change class without moving, so a tour in another workspace is refused, not faked."""
        m = self.model
        if m.own is None:
            raise CablebotError("no tour: the cables' own workspace is not listed (longer than L "
                                "or invalid); raise L with ] until it is")
        if m.selected != m.own:
            raise CablebotError(
                f"no tour in workspace #{m.selected + 1}: its sides need other cable classes, and "
                f"a cable cannot change class without moving; tab to #{m.own + 1}, the cables' own")

    def end_tour(self) -> None:
        """Stop the tour and keep its state: the robot and cables stay where the tour left them."""
        pb, self.playback = self.playback, None
        if pb is None:
            return
        s = pb.sample()
        self.model.place_robot(s.robot, [robot_first(c.points, s.robot) for c in s.cables])
        self._plan_edits = self.model.edits

    def save(self) -> Path:
        """Save atomically; an existing file is overwritten only on a second ctrl-s (it says so)."""

        self.model.settle(partial=True)  # the taut cables come with the first result
        path = self.save_path
        if path.exists() and path not in self._may_overwrite:
            self._may_overwrite.add(path)
            self.save_error = f"{path} exists: not overwritten (ctrl-s again overwrites it)"
            self.message = self.save_error
            return path
        try:
            level, notes = fitting_level(self.model.to_level())
            if self._default_save:
                path.parent.mkdir(parents=True, exist_ok=True)
            save_level(level, path)
        except (CablebotError, OSError) as exc:
            self.save_error = f"not saved: {exc}"
            raise CablebotError(self.save_error) from None
        self._may_overwrite.add(path)
        self.save_error = None
        self.message = "; ".join([f"saved {path}", *notes])
        self._saved_edits, self._quit_asked = self.model.edits, False
        return path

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

    # -- frame --------------------------------------------------------------------------
    def update(self, dt: float) -> None:
        self.model.poll()
        self.whatif.poll()
        if self.playback is not None and self._plan_edits != self.model.edits:
            self.playback = None  # the scene changed under the tour: its plan no longer holds
            self.message = "scene changed: tour stopped (space plans it again)"
        if self.playback is not None:
            self.playback.advance(dt)
        self.model.sketch.advance(dt)
        done = self.playback is not None and self.playback.finished
        if self.model.lesson is not None and self.model.lesson.update(tour_done=done):
            self.message = self.model.lesson.feedback
        self.message = tick_scenarios(self.model, dt, getattr(self, "_scenario_edits", None)) or self.message

    def scene(self) -> Scene:
        m = self.model
        robot, cables = m.robot, [tuple(c) for c in m.cables]
        done: frozenset[int] = frozenset()
        tour: tuple[Any, ...] = ()
        ghost = None
        if self.playback is not None:
            robot, cables, done = self.playback.state()
            tour = self.playback.plan.path
            ghost = self.playback.planned_robot() if self.playback.scene is not None else None
        forces = self.forces(robot, cables)
        scene = Scene(
            m.env, tuple(m.anchors), title=self.level.title or self.level.name, tasks=tuple(m.tasks),
            tasks_done=done, robot=robot, cables=cables, workspaces=m.workspaces,
            highlight=m.selected if m.workspaces else None, graph=self.graph(), tour=tour,
            forces=forces[0], statics=forces[1], status=room_status(self) if self.split else self.status(),
            selected=self.pointer.dragged_obstacle,
            own=m.own if self.playback is None else None, ghost=ghost, pending=m.pending,
            paths=self.pointer.draft_paths(),
            cable_words=None if self.playback is not None else [str(w) or EMPTY for w in m.words()],
            sketch=m.sketch if self.sketching else None,
            lesson=m.lesson.lines() if m.lesson is not None and self.split is None else (),
            panels_outside=self.split is not None,
        )
        return overlay(scene, m, self.whatif)

    def graph(self) -> Any:
        if "graph" not in self.layers:
            return None
        key = (self.model.env, tuple(self.model.anchors))
        if key != self._graph_key:

            self._graph, self._graph_key = VisibilityGraph(*key), key
        return self._graph

    def forces(self, robot: Any, cables: list[tuple[Any, ...]]) -> tuple[list[Any], str]:
        if "statics" not in self.layers or robot is None or not cables:
            return [], ""

        key = (robot, tuple(c[1] for c in cables if len(c) >= 2), self.model.env)
        if key != self._statics_key and (self.drag is None or not self._statics[0]):
            # while dragging the cables change every frame: keep the frame rate, update on release
            self._statics, self._statics_key = statics_arrows(robot, cables, self.model.env), key
        return self._statics

    def status(self) -> str:
        parts = self.model.status_parts()
        fps = 1 / self.frame_seconds if self.frame_seconds > 0 else 0
        parts.append(f"{fps:.0f} fps")
        sp = self.model.scenario
        if sp is not None:
            parts.append(scenario_state(sp))
        pb = self.playback
        if pb is not None:
            parts += pb.status_parts()
            if self.plan_seconds is not None:
                parts.append(f"planned in {1000 * self.plan_seconds:.0f} ms")
        parts.append(self.message)
        return "  |  ".join(parts)

    def draw(self) -> None:
        env = self.model.env
        if (self.view.width, self.view.height) != (env.width, env.height):  # the room was resized
            self.remake_view()
        # sketch mode shows what words are made of: rays and obstacles, not the workspaces
        layers = self.layers - SKETCH_HIDES if self.sketching else self.layers
        scene = self.scene()
        draw_scene(self.canvas, scene, layers, self.backdrop)
        if self.whatif.panel_open:
            draw_design_panel(self.canvas, self.whatif)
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
        self.whatif.close()
        self.model.close()
        self.pg.display.quit()
