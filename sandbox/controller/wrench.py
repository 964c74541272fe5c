"""The ``wrench`` layer of a live scene: the capacity-margin heat map of the chosen workspace (issue 25).

The same in every front end.  The map (``core.feasible``, about half a second at 2-unit cells) and its
polygons (:func:`cablebot.sandbox.render.heat.heat_of`) are made on a worker thread, never in a frame;
the frame asks :meth:`WrenchLayer.heat` for what is ready and gets ``None`` until it is.  Results are
kept per workspace (by identity: a new result's boundaries are new objects, like the backdrop's key),
so cycling through the workspaces and back costs nothing the second time.

Without a load the window shows the margin of an unloaded robot with unit winch limits
(:data:`DEFAULT_LIMITS`): the force the cables can resist in every direction, per unit of winch
tension -- zero where the cables stop spanning the plane (§III-B).  :meth:`WrenchLayer.configure`
maps another load (``cablebot play LEVEL --mass M ...``, the widget's ``set_load``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

from cablebot.core import HOLD, MOVE, CablebotError, Limits, WorkspaceMotion, wrench_feasible_map
from cablebot.sandbox.render.heat import HeatMap, heat_of

__all__ = ["DEFAULT_LIMITS", "LIMITS_TEXT", "MEANING", "WrenchLayer", "load_text", "mu_text"]

DEFAULT_LIMITS = Limits(0.0, 1.0)
"""No load, winch tensions in [0, 1]: the margin is the force resisted in every direction."""
LIMITS_TEXT = "no load, winch tensions 0..1"
"""What the status line says the window's map shows."""
MEANING = ("the capacity margin here: the force the cables resist in every direction, per unit of winch "
           "tension (0 where they stop spanning the plane)")
"""What the side panel says the margin means with :data:`DEFAULT_LIMITS`."""
KEEP = 16
"""Heat maps kept (the most recent workspaces shown)."""


def mu_text(mu: float | Mapping[str, float]) -> str:
    """A friction in words: ``0.3``, or ``a=0.3,b=0.1`` per obstacle."""
    return ",".join(f"{k}={v:g}" for k, v in mu.items()) if isinstance(mu, Mapping) else f"{float(mu):g}"


def load_text(limits: Limits, mu: float | Mapping[str, float], mode: str) -> str:
    """The load, the winch limits, the friction and the winches' task, in words."""
    fx, fy = limits.force
    mu_ = mu_text(mu)
    hi = "inf" if math.isinf(float(limits.t_max)) else f"{limits.t_max:g}"  # type: ignore[arg-type]
    return (f"load ({fx:g}, {fy:g}); winch tensions in [{limits.t_min:g}, {hi}]; mu {mu_}; "
            f"winches {'hold still' if mode == HOLD else 'haul and pay out'}")


class WrenchLayer:
    """Heat maps made off the frame and kept per workspace."""

    def __init__(self, limits: Limits = DEFAULT_LIMITS, mu: float | Mapping[str, float] = 0.0, step: float = 2.0
                 ) -> None:
        self.limits, self.mu, self.step, self.mode = limits, mu, step, MOVE
        self.text, self.meaning = LIMITS_TEXT, MEANING
        self.load: tuple[Limits, float | Mapping[str, float], str] | None = None
        """The load :meth:`configure` set (limits, friction, mode); None: the unloaded map."""
        self._pool: ThreadPoolExecutor | None = None
        self._kept: dict[int, tuple[Any, HeatMap]] = {}
        self._running: tuple[Any, Future[HeatMap]] | None = None

    def configure(self, limits: Limits, mu: float | Mapping[str, float], mode: str, text: str) -> None:
        """Map another load (limits, friction, the winches' task; ``text`` says it in words): the kept
        maps are dropped, and so is a map being made (its worker finishes it, nobody collects it)."""
        self.limits, self.mu, self.mode, self.text = limits, mu, mode, text
        self.load = (limits, mu, mode)
        self.meaning = ("the capacity margin: how far the load lies inside what the cables can pull within "
                        "their limits, in force units (grey: not held)")
        self._kept.clear()
        self._running = None

    def heat(self, model: Any, on: bool) -> HeatMap | None:
        """The heat map of ``model``'s chosen workspace when the layer is ``on`` and it is ready."""
        if not on or not model.workspaces or model.selected is None or not 0 <= model.selected < len(model.workspaces):
            return None
        if model.pending:  # the workspaces are about to change: map the next ones
            return None
        b = model.workspaces[model.selected]
        kept = self._kept.get(id(b))
        if kept is not None and kept[0] is b:
            return kept[1]
        self._collect()
        kept = self._kept.get(id(b))
        if kept is not None and kept[0] is b:
            return kept[1]
        if self._running is None:
            if self._pool is None:
                self._pool = ThreadPoolExecutor(1, thread_name_prefix="cablebot-wrench")
            self._running = (b, self._pool.submit(self._make, model.env, b))
        return None

    def _make(self, env: Any, b: Any) -> HeatMap:
        try:
            motion = WorkspaceMotion.of(env, b)
            fmap = wrench_feasible_map(motion, self.limits, self.mu, step=self.step, mode=self.mode)
        except CablebotError as exc:  # the room changed under a stale workspace: nothing to show
            return HeatMap((), 0.0, f"no heat map: {exc}")
        return heat_of(fmap, motion.polygon, f"wrench layer, {self.text}: wrench-feasible "
                       f"{fmap.feasible_area:,.0f} of {fmap.area:,.0f} ({100 * fmap.fraction:.0f} %)")

    @property
    def busy(self) -> bool:
        """A map is being made (the notebook keeps polling while it is)."""
        return self._running is not None

    def poll(self) -> bool:
        """Collect a finished map; True when one arrived (the front end redraws)."""
        before = len(self._kept), self._running
        self._collect()
        return (len(self._kept), self._running) != before

    def _collect(self) -> None:
        if self._running is None or not self._running[1].done():
            return
        b, future = self._running
        self._running = None
        if len(self._kept) >= KEEP:
            self._kept.pop(next(iter(self._kept)))
        self._kept[id(b)] = (b, future.result())

    def settle(self, model: Any, on: bool) -> HeatMap | None:
        """The map of ``model``'s chosen workspace, made now if it is not ready (a script's screenshot)."""
        if self.heat(model, on) is None:
            self.wait()
        return self.heat(model, on)

    def wait(self) -> None:
        """Block until the running map is done (scripts and tests)."""
        if self._running is not None:
            self._running[1].result()
            self._collect()

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
