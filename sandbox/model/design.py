"""What-if for the rig's design, front-end neutral: a heat strip and a design panel (paper §VII).

While a person drags winch ``c_i`` along a wall, :class:`WhatIf` scores every position that winch
could take between its neighbours (the other winches held where they are, each candidate
evaluated exactly by :func:`cablebot.core.design.evaluate`) in the background and streams the
values into a :class:`HeatStrip`; :func:`cablebot.sandbox.render.design.draw_heat_strip` paints it
along the walls, the best position marked.  :meth:`WhatIf.start_design`
runs the full sweep (:func:`cablebot.core.design_search.design_search`) on a worker thread feeding a
process pool; :func:`cablebot.sandbox.render.design.draw_design_panel` lists its best designs
and :meth:`WhatIf.apply` puts the chosen one into the :class:`~cablebot.sandbox.model.model.Model`.

The app and the notebook drive the same object: ``strip_for(i)`` when a winch drag starts,
``clear_strip()`` when it ends, ``poll()`` every frame, ``start_design()``, ``choose(k)``,
``apply()``, ``close_panel()``, ``cycle_objective()``, ``close()``.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

from cablebot.core import (
    CablebotError,
    DesignProblem,
    DesignResult,
    Evaluation,
    Point,
    design_search,
    evaluate,
    evaluate_many,
    wall_parameter,
    winch_positions,
)

__all__ = ["HeatStrip", "WhatIf"]

CHUNK = 3
"""Positions per background task: small, so the strip fills in visibly while dragging."""
@dataclass
class HeatStrip:
    """The objective for winch ``anchor``'s positions (perimeter parameters ``positions``, ``step``
    apart), filled in as results stream in; ``sense`` +1 means larger is better."""

    anchor: int
    positions: list[float]
    step: float
    width: float
    height: float
    objective: str = "area"
    sense: int = 1
    values: dict[float, Evaluation] = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return len(self.values) == len(self.positions)

    def best(self) -> Evaluation | None:
        """The best position so far (ties: the first along the wall)."""
        feasible = [e for e in self.values.values() if e.value is not None]
        return min(feasible, key=lambda e: e.rank_key(self.sense), default=None)

    def value_at(self, p: Sequence[float]) -> float | None:
        """The value at the strip position nearest the boundary point ``p`` (None: not there yet)."""
        if not self.positions:
            return None
        t = wall_parameter(p, self.width, self.height)
        per = 2 * (self.width + self.height)
        near = min(self.positions, key=lambda u: min(abs(u - t), per - abs(u - t)))
        e = self.values.get(near)
        return None if e is None else e.value

    def span(self) -> tuple[float, float]:
        """The lowest and highest value so far (the colour scale's ends)."""
        vals = [e.value for e in self.values.values() if e.value is not None]
        return (min(vals), max(vals)) if vals else (0.0, 0.0)

@dataclass
class _Design:
    """A full sweep running on a worker thread: its progress, result or error."""

    future: Future[DesignResult]
    key: tuple[Any, ...]
    current: Future[Evaluation] | None = None
    evaluated: int = 0
    best: float | None = None
    cancel: threading.Event = field(default_factory=threading.Event)


class _Cancelled(CablebotError):
    """The scene changed or the panel closed: the sweep stops."""


class WhatIf:
    """Heat strips and design sweeps for one :class:`~cablebot.sandbox.model.model.Model`.

    ``mode`` is the Model's: ``"sync"`` evaluates at once (tests), ``"thread"`` on one worker
    thread, ``"process"`` in a pool of worker processes.  Results belong to the scene they were
    computed for: when the obstacles, L, the tasks or the other winches change, they are dropped.
    """

    def __init__(self, model: Any, *, objective: str = "area", step: float | None = None,
                 mode: str = "process", top: int = 5, budget: float = 60.0, workers: int | None = None) -> None:
        env = model.env
        self.model, self.objective, self.mode, self.top, self.budget = model, objective, mode, top, budget
        self.step = step if step is not None else max(env.width, env.height) / 40
        self.workers = workers
        self.strip: HeatStrip | None = None
        self.design: _Design | None = None
        self.result: DesignResult | None = None
        self.current: Evaluation | None = None
        self.chosen = 0
        self.panel_open = False
        self.message = ""
        self._pool: Executor | None = None
        self._thread: ThreadPoolExecutor | None = None
        self._tasks: dict[Future[list[Evaluation]], tuple[float, ...]] = {}
        self._strip_key: tuple[Any, ...] | None = None

    # -- where the work runs ------------------------------------------------------------
    def _executor(self) -> Executor | None:
        if self.mode == "sync":
            return None
        if self._pool is None:
            if self.mode == "thread":
                self._pool = ThreadPoolExecutor(1, thread_name_prefix="cablebot-whatif")
            else:
                import multiprocessing
                import os
                from concurrent.futures import ProcessPoolExecutor

                # fork where there is one (see app_model.Recomputer): spawn would re-run the caller's script
                methods = multiprocessing.get_all_start_methods()
                ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
                self._pool = ProcessPoolExecutor(self.workers or os.cpu_count() or 1, mp_context=ctx)
        return self._pool

    def problem(self, **kwargs: Any) -> DesignProblem:
        """The model's scene as a design problem (its room, L, tasks, the level's scenarios)."""
        m = self.model
        base = dict(n_anchors=len(m.anchors), tasks=tuple(m.tasks), objective=self.objective, limit=m.limit)
        base.update(kwargs)
        from dataclasses import replace

        return DesignProblem.from_level(replace(m.level, environment=m.env, anchors=tuple(m.anchors)), **base)

    def _scene_key(self, skip: int | None = None) -> tuple[Any, ...]:
        m = self.model
        others = tuple(a for k, a in enumerate(m.anchors) if k != skip)
        return (m.env, m.limit, tuple(m.tasks), others, len(m.anchors), self.objective)

    # -- the heat strip -----------------------------------------------------------------
    def strip_for(self, i: int) -> HeatStrip:
        """Start scoring winch ``i``'s positions (the others held); the strip fills in on :meth:`poll`."""
        self.clear_strip()
        m = self.model
        sub, ts = winch_positions(self.problem(), m.anchors, i, self.step)
        self.strip = HeatStrip(i, ts, self.step, m.env.width, m.env.height, self.objective, sub.sense)
        self._strip_key = self._scene_key(skip=i)
        ex = self._executor()
        here, per = wall_parameter(m.anchors[i], m.env.width, m.env.height), 2 * (m.env.width + m.env.height)
        near = sorted(ts, key=lambda t: min((t - here) % per, (here - t) % per))  # fill in from the winch outwards
        chunks = [tuple(near[k:k + CHUNK]) for k in range(0, len(near), CHUNK)]
        for chunk in chunks:
            cands = [(t,) for t in chunk]
            if ex is None:
                self._store(evaluate_many(sub, cands))
            else:
                self._tasks[ex.submit(evaluate_many, sub, cands)] = chunk
        return self.strip

    def _store(self, evs: list[Evaluation]) -> None:
        if self.strip is not None:
            for e in evs:
                self.strip.values[e.free[0]] = e

    def clear_strip(self) -> None:
        """Drop the strip and cancel what has not started."""
        for f in self._tasks:
            f.cancel()
        self._tasks.clear()
        self.strip = None

    # -- the design panel ---------------------------------------------------------------
    def start_design(self) -> None:
        """Run the full sweep for the current scene in the background and open the panel."""
        self.cancel_design()
        self.panel_open, self.result, self.chosen, self.message = True, None, 0, ""
        self.current = None
        problem = self.problem()
        if self._thread is None:
            self._thread = ThreadPoolExecutor(1, thread_name_prefix="cablebot-design")
        d = _Design(Future(), self._scene_key())

        def progress(e: Evaluation, done: int, total: int) -> None:
            if d.cancel.is_set():
                raise _Cancelled("design sweep cancelled")
            d.evaluated += 1
            if e.value is not None and (d.best is None or problem.sense * (e.value - d.best) > 0):
                d.best = e.value

        d.future = self._thread.submit(design_search, problem, step=self.step * 2, top=self.top,
                                       executor=self._executor(), budget=self.budget, progress=progress,
                                       in_flight=4, chunk=CHUNK)
        m = self.model  # the winches as they are, scored the same way: what the designs improve on
        free = [wall_parameter(a, m.env.width, m.env.height) for a in m.anchors]
        d.current = self._thread.submit(evaluate, problem, free)
        self.design = d

    def cancel_design(self) -> None:
        if self.design is not None:
            self.design.cancel.set()
            self.design = None

    def objectives(self) -> list[str]:
        """The objectives this scene can score: cover-tasks needs tasks, expected-area scenarios."""
        out = ["area"] + (["cover-tasks"] if self.model.tasks else [])
        return out + (["expected-area"] if self.model.level.scenarios else []) + ["cable-length"]

    def cycle_objective(self) -> str:
        """Score by the next objective; strips and results of the old one are dropped."""
        names = self.objectives()
        self.objective = names[(names.index(self.objective) + 1) % len(names)] if self.objective in names else "area"
        self.clear_strip()
        self.close_panel()
        self.result = self.current = None
        return self.objective

    def choose(self, k: int) -> None:
        if self.result is not None and 0 <= k < len(self.result.best):
            self.chosen = k

    def apply(self) -> bool:
        """Put the chosen design's winches into the model; True if it changed anything."""
        if self.result is None or not self.result.best:
            return False
        anchors = _matching_rotation(self.result.best[self.chosen].anchors, self.model.anchors)
        changed = tuple(anchors) != tuple(self.model.anchors)
        self.model.set_anchors(anchors)
        self.message = f"applied design {self.chosen + 1}"
        self.panel_open = False
        return changed

    def close_panel(self) -> None:
        self.cancel_design()
        self.panel_open = False

    # -- every frame --------------------------------------------------------------------
    @property
    def busy(self) -> bool:
        return bool(self._tasks) or self.design is not None

    def poll(self) -> bool:
        """Take finished work; drop what belongs to a changed scene.  True when something arrived."""
        news = False
        if self.strip is not None and self._strip_key != self._scene_key(skip=self.strip.anchor):
            self.clear_strip()
        for f in [f for f in self._tasks if f.done()]:
            del self._tasks[f]
            if not f.cancelled():
                self._store(f.result())
                news = True
        d = self.design
        if d is not None and d.future.done():
            self.design = None
            if d.key != self._scene_key():
                self.message = "the scene changed during the sweep: press d again"
            else:
                try:
                    self.result = d.future.result()
                    self.current = d.current.result() if d.current is not None else None
                except CablebotError as exc:  # a request the planner refuses: say so in the panel
                    self.message = str(exc)
                news = True
        return news

    def settle(self) -> None:
        """Wait for the strip and the sweep (scripts and tests)."""
        import time

        while self.busy:
            if not self.poll():
                time.sleep(0.005)

    def close(self) -> None:
        self.clear_strip()
        self.cancel_design()
        for ex in (self._thread, self._pool):
            if ex is not None:
                ex.shutdown(wait=True, cancel_futures=True)
        self._thread = self._pool = None

    def panel_lines(self) -> list[str]:
        """What the design panel says (a person reads it; the notebook can show it as text)."""
        if self.design is not None:
            best = "-" if self.design.best is None else f"{self.design.best:.6g}"
            return [f"design sweep ({self.objective}): {self.design.evaluated} evaluated, best {best} ...",
                    "esc: cancel"]
        if self.result is None:
            return [self.message or "press d to search for the best winch positions"]
        r = self.result
        lines = [f"best {len(r.best)} designs ({self.objective}, {len(r.landscape)} evaluated in {r.seconds:.1f} s"
                 + ("" if r.complete else ", budget reached") + ")"]
        for k, e in enumerate(r.best):
            mark = ">" if k == self.chosen else " "
            value = "infeasible" if e.value is None else f"{e.value:.6g}"
            where = " ".join(f"({x:g},{y:g})" for x, y in e.anchors)
            lines.append(f"{mark} {k + 1}  {value:>10}  {where}")
        if self.current is not None:
            value = "infeasible" if self.current.value is None else f"{self.current.value:.6g}"
            lines.append(f"  now {value:>10}  " + " ".join(f"({x:g},{y:g})" for x, y in self.current.anchors))
        lines.append("1..9 choose, return: apply, esc: close")
        return lines


def _matching_rotation(new: Sequence[Point], old: Sequence[Point]) -> list[Point]:
    """``new`` listed from the winch that keeps the numbering closest to ``old`` (c1 stays c1
    where it can): the cyclic rotation that moves the winches least in all."""
    import math

    n = len(new)
    if n != len(old):
        return list(new)
    shift = min(range(n), key=lambda r: sum(math.dist(new[(k + r) % n], old[k]) for k in range(n)))
    return [new[(k + shift) % n] for k in range(n)]
