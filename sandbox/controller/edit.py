"""The controller's scene actions: the mouse, the workspace choice, L, layers, scene edits, undo, save.

The mouse arrives as world points (y up): the window and the notebook turn their pixels into
them with their :class:`~cablebot.sandbox.render.view.View` and set :attr:`ControllerBase.pixel`
so that a press picks what is within :data:`~cablebot.sandbox.model.pointer.PICK_PX` pixels.
Every edit starts from where a tour left the robot (the tour stops first).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from cablebot.core import HOLD, MOVE, CablebotError, Limits, fitting_level, save_level
from cablebot.sandbox.progress import unwritable
from cablebot.sandbox.render.scene import LAYERS

from .base import ControllerBase, action
from .whatif import begin_drag, end_drag
from .wrench import load_text

__all__ = ["EditActions", "RELEASE_SNAP_PX"]

RELEASE_SNAP_PX = 12
"""How near (pixels) a sketch's end must come to a vertex to snap to it."""
EDITING_KEYS = frozenset({"o", "t", "l", "delete", "backspace", ",", "."})
"""Keys that change the scene (with ctrl: undo, redo, the room's size): the tour stops first."""


class EditActions(ControllerBase):
    """What a person does to the scene itself."""

    # -- the mouse --------------------------------------------------------------------------
    @action
    def press(self, p: Sequence[float], button: int = 1, *, inside: bool = True) -> None:
        """A press at world point ``p``: button 1 drags, adds an anchor (near the boundary) or a
        task (in free space; ``inside`` says the press was over the room); 3 removes."""
        pad = self.model.sketch
        if self.sketching:  # sketch mode: the mouse draws (§II-C)
            if button == 3:
                pad.clear()
            elif button == 1:
                pad.begin(p, snap=self.radius)
            self.message = pad.message
            return
        if button in (1, 3):
            self.end_tour()
        msg = self.pointer.press(p, button, radius=self.radius, inside=inside)
        if msg is not None:
            self.message = msg
        begin_drag(self.model, self.whatif, self.pointer.drag)

    @action
    def move(self, p: Sequence[float]) -> None:
        """The pointer moved to world point ``p``: a drag follows it, a sketch grows."""
        pad, m, d = self.model.sketch, self.model, self.pointer.drag
        if self.sketching:
            if pad.drawing:
                pad.draw_to(p)
                self.message = pad.message
            return
        before = (m.env, tuple(m.anchors))
        self.pointer.move(p)
        if d is not None and d.kind == "obstacle" and m.env is not before[0]:
            z = m.env.obstacle(d.key).rep
            self.message = f"moved obstacle {d.key} (its point to ({z[0]:.1f}, {z[1]:.1f}))"
        elif d is not None and d.kind == "anchor" and tuple(m.anchors) != before[1]:
            a = m.anchors[d.key]
            self.message = f"moved anchor c{d.key + 1} to ({a[0]:g}, {a[1]:g})"

    @action
    def release(self) -> None:
        """The button went up: the drag (one undo step) or the sketch ends."""
        pad = self.model.sketch
        if self.pointer.drag is not None:
            self.message = end_drag(self.model, self.whatif) or self.message
        self.pointer.release()
        if self.sketching and pad.drawing:
            pad.end(snap=RELEASE_SNAP_PX * self.pixel)
            self.message = pad.message

    # -- choosing -----------------------------------------------------------------------------
    @action
    def cycle(self, step: int = 1) -> None:
        """The next (``step=-1``: previous) valid workspace (the window's tab / shift-tab)."""
        m = self.model
        m.cycle(step)
        self._say_selected()

    @action
    def select(self, k: int) -> None:
        """Highlight valid workspace ``k`` (0-based, shown as #k+1)."""
        m = self.model
        if not 0 <= k < len(m.workspaces):
            raise CablebotError(f"no workspace #{k + 1}: there are {len(m.workspaces)}")
        m.selected = k
        self._say_selected()

    def _say_selected(self) -> None:
        m = self.model
        if not m.workspaces:
            self.message = "no valid workspace with this L"
            return
        own = " (the cables' own)" if m.selected == m.own else ""
        self.message = f"selected workspace #{m.selected + 1}/{len(m.workspaces)}{own}"

    @action
    def set_limit(self, limit: float) -> None:
        """The cables' length limit L (§III-F): fewer or more valid workspaces."""
        self.end_tour()
        self.model.set_limit(float(limit))
        self.message = f"L = {self.model.limit:g}"

    @action
    def bump_limit(self, up: bool) -> None:
        """L up or down by 5% (the window's ``]`` / ``[``)."""
        self.end_tour()
        m = self.model
        m.set_limit(round(m.limit * (1.05 if up else 0.95), 1))
        self.message = f"{'raised' if up else 'lowered'} the length limit by 5%"

    @action
    def set_layers(self, layers: Sequence[str]) -> None:
        unknown = set(layers) - set(LAYERS)
        if unknown:
            raise CablebotError(f"unknown layer {sorted(unknown)[0]!r}; layers are {', '.join(LAYERS)}")
        self.layers = set(layers)
        self.message = "layers: " + (", ".join(n for n in LAYERS if n in self.layers) or "none")

    @action
    def toggle_layer(self, i: int) -> None:
        """Layer ``i`` (0-based, the window's digit keys 1..9, 0) on or off."""
        name = LAYERS[i]
        self.layers ^= {name}
        self.message = f"layer {name} {'on' if name in self.layers else 'off'}"

    @action
    def toggle_wrench(self) -> None:
        """The wrench layer (the heat map of the capacity margin, issue 25) on or off: key ``f``."""
        self.layers ^= {"wrench"}
        self.message = f"layer wrench {'on' if 'wrench' in self.layers else 'off'}"  # the status says while it maps

    @action
    def set_load(self, limits: Limits, mu: float | Mapping[str, float] = 0.0, mode: str = MOVE) -> None:
        """Map this load in the wrench layer (winch limits and the force at the robot, friction on the
        wrapped corners, the winches' task) and show the layer."""
        unknown = sorted(set(mu) - set(self.model.env.ids)) if isinstance(mu, Mapping) else []
        if unknown:
            raise CablebotError(f"mu names no obstacle of the scene: {', '.join(unknown)}")
        if mode not in (MOVE, HOLD):
            raise CablebotError(f"mode must be {MOVE!r} or {HOLD!r}, got {mode!r}")
        self.wrench.configure(limits, mu, mode, load_text(limits, mu, mode))
        self.layers |= {"wrench"}
        self.message = f"wrench layer: {load_text(limits, mu, mode)}"

    # -- the scene --------------------------------------------------------------------------
    @action
    def move_obstacle(self, oid: str, dx: float, dy: float) -> bool:
        """Move obstacle ``oid`` by ``(dx, dy)`` as a drag would (cables pushed); True if it moved."""
        m = self.model
        if oid not in m.env.index:
            raise CablebotError(f"no obstacle {oid!r}; obstacles are {', '.join(m.env.ids)}")
        self.end_tour()
        rep = m.env.obstacle(oid).rep
        moved = m.move_obstacle(oid, dx, dy)
        now = m.env.obstacle(oid).rep
        if (now[0] - rep[0], now[1] - rep[1]) != (dx, dy):
            self.message = f"obstacle {oid} stopped at ({now[0]:g}, {now[1]:g}): it would hit something"
        else:
            self.message = f"moved obstacle {oid} (its point to ({now[0]:.1f}, {now[1]:.1f}))"
        return moved

    @action
    def add_anchor(self, p: Sequence[float]) -> int:
        """A winch at the boundary point nearest ``p``; returns its index (c{index+1})."""
        self.end_tour()
        i = self.model.add_anchor(p)
        a = self.model.anchors[i]
        self.message = f"added anchor c{i + 1} at ({a[0]:g}, {a[1]:g})"
        return i

    @action
    def remove_anchor(self, i: int) -> None:
        self.end_tour()
        self.model.remove_anchor(i)
        self.message = f"removed anchor c{i + 1}"

    @action
    def slide_anchor(self, i: int, p: Sequence[float]) -> bool:
        """Slide anchor ``i`` along the boundary to the point nearest ``p`` (not past its neighbours)."""
        self.end_tour()
        ok = self.model.slide_anchor(i, p)
        a = self.model.anchors[i]
        self.message = f"moved anchor c{i + 1} to ({a[0]:g}, {a[1]:g})" if ok else f"anchor c{i + 1} stays"
        return ok

    @action
    def add_task(self, p: Sequence[float]) -> None:
        self.end_tour()
        self.model.add_task(p)
        self.message = f"added task t{len(self.model.tasks)}"

    @action
    def remove_task(self, i: int = -1) -> None:
        m = self.model
        if not m.tasks:
            raise CablebotError("there are no tasks to remove")
        self.end_tour()
        n = i % len(m.tasks) + 1
        m.remove_task(i)
        self.message = f"removed task t{n}"

    @action
    def drop_shape(self, kind: str, center: Sequence[float] | None = None, size: float | None = None) -> str:
        """Drop a square, triangle or L (at ``center``, else the first free spot); returns its id."""
        self.end_tour()
        oid = self.model.drop_shape(kind, center, size)
        self.message = f"added obstacle {oid} ({kind})"
        return oid

    @action
    def add_obstacle(self, points: Sequence[Sequence[float]]) -> str:
        self.end_tour()
        oid = self.model.add_obstacle(points)
        self.message = f"added obstacle {oid}"
        return oid

    @action
    def finish_shape(self) -> str:
        """Close the obstacle whose corners were clicked with the edit tool; returns its id."""
        if not self.pointer.draft:
            raise CablebotError("click the corners of a new obstacle first (tool: edit shape)")
        self.end_tour()
        self.message = self.pointer.finish()
        return self.model.env.ids[-1]

    @action
    def remove_obstacle(self, oid: str) -> None:
        self.end_tour()
        self.model.remove_obstacle(oid)
        self.message = f"removed obstacle {oid}"

    @action
    def resize_obstacle(self, oid: str, factor: float) -> None:
        self.end_tour()
        self.model.resize_obstacle(oid, factor)
        self.message = f"{'grew' if factor > 1 else 'shrank'} obstacle {oid}"

    @action
    def move_vertex(self, oid: str, i: int, p: Sequence[float]) -> None:
        """Move corner ``i`` (0-based) of obstacle ``oid`` to ``p``; refused with the reason."""
        self.end_tour()
        self.model.move_vertex(oid, i, p)
        self.message = f"moved corner {i + 1} of obstacle {oid}"

    @action
    def resize_room(self, width: float, height: float) -> None:
        self.end_tour()
        self.model.resize_room(width, height)
        self.message = f"room {width:g} x {height:g}"

    @action
    def edit_key(self, name: str, *, ctrl: bool = False, shift: bool = False) -> bool:
        """A scene-editing key (undo, redo, shapes, the edit tool, ...); False if ``name`` is not one."""
        if ctrl or name.lower() in EDITING_KEYS:
            self.end_tour()
        msg = self.pointer.key(name, ctrl=ctrl, shift=shift)
        if msg is None:
            return False
        self.message = msg
        return True

    @action
    def undo(self) -> bool:
        self.end_tour()
        done = self.model.undo()
        self.message = "undone" if done else "nothing to undo"
        return done

    @action
    def redo(self) -> bool:
        self.end_tour()
        done = self.model.redo()
        self.message = "redone" if done else "nothing to redo"
        return done

    @action
    def save(self, path: str | Path | None = None) -> Path:
        """Save the scene as a level file, atomically; an existing file is overwritten only when
        asked twice (the message says so)."""
        if path is not None:
            self.save_path = Path(path)
        if self.save_path is None:
            raise CablebotError("save where? give a file name")
        target = self.save_path
        why = unwritable(target.parent, folder=True) if self.default_save else unwritable(target)
        if why is not None:  # before any work (docs/design.md §7.4)
            self.save_error = f"not saved: cannot write {str(target)!r}: {why}"
            raise CablebotError(self.save_error)
        self.model.settle(partial=True)  # the taut cables come with the first result
        if target.exists() and target not in self._may_overwrite:
            self._may_overwrite.add(target)
            self.save_error = f"{target} exists: not overwritten (save again to overwrite it)"
            self.message = self.save_error
            return target
        try:
            level, notes = fitting_level(self.model.to_level())
            if self.default_save:
                target.parent.mkdir(parents=True, exist_ok=True)
            save_level(level, target)
        except (CablebotError, OSError) as exc:
            self.save_error = f"not saved: {exc}"
            raise CablebotError(self.save_error) from None
        self._may_overwrite.add(target)
        self.save_error = None
        self.saved_edits = self.model.edits
        self.message = "; ".join([f"saved {target}", *notes])
        return target

    @property
    def unsaved(self) -> bool:
        """Are there edits since the level was opened or last saved (``q`` asks first)?"""
        return bool(self.model.edits != self.saved_edits)

    @action
    def show_path(self, points: Sequence[Sequence[float]], label: str = "",
                  color: tuple[int, int, int] = (20, 140, 60)) -> None:
        """Draw an extra path with a label (teaching: a path and its word)."""
        self.paths.append(([(float(x), float(y)) for x, y in points], label, color))

    @action
    def clear_paths(self) -> None:
        self.paths = []
