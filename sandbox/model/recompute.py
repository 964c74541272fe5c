"""The app's background recompute: the cables' own workspace first, then every valid one streamed in.

docs/design.md §5 asks that nothing a person does blocks the window.  A recompute of one snapshot of the
scene has two stages, and a corner rig one more between them:

1. **The cables' own workspace** (§IV-A): the taut cables and, for each neighbouring anchor
   pair, one shortest path in the class ``h(b_i)^-1 h(b_i+1)``.  One search per pair: cheap, so
   it is shown at once and keeps up with a drag.
   With the four winches at the room's corners, the best *simple* workspace comes next
   (:mod:`cablebot.core.bays`: its bays are convex hulls), so "best so far" has a strong value
   from the start on a cluttered scene.
2. **Every valid workspace** (Alg. 1 + 2), streamed by
   :func:`cablebot.core.enumeration.stream_workspaces`: the list grows while the search works,
   shortest workspaces first, with its progress for the status line.

:class:`StreamingRecomputer` runs both in one long-lived worker process that reads snapshots
from a pipe.  A newer snapshot waiting in the pipe *is* the cancellation: the stream polls the
pipe and stops, and the worker goes on with the newest snapshot.  No signal is involved (SDL
turns SIGTERM into a quit event, so a forked worker would ignore ``terminate()``); closing sends
a sentinel and, if the worker does not answer in time, kills it.

Where the worker runs is :data:`STREAMING`'s choice.  The app forks it (its process has no other
threads).  A Jupyter kernel has threads (ZMQ, heartbeat, control): forking it copies locks other
threads may hold, so the notebook starts its worker from a *forkserver*, a clean single-threaded
process that has imported this module once, and forks each widget's worker from it.
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import dataclass, field
from multiprocessing.connection import Connection
from typing import Any

from cablebot.core import (
    Boundary,
    Budget,
    CablebotError,
    Environment,
    Point,
    VisibilityGraph,
    Word,
    corner_rig,
    free_area,
    graph_distances,
    loop_crosses,
    make_boundary,
    self_tangles,
    shortest_in_class,
    simple_boundaries,
    stream_workspaces,
    valid_boundaries,
)

__all__ = ["Chunk", "own_stage", "stream_snapshot", "StreamingRecomputer", "Snapshot", "Result", "recompute",
           "Recomputer", "MODES", "STREAMING"]

MODES = ("sync", "thread", "process")
"""Where the workspaces are recomputed: in the caller, a worker thread, a worker process."""

STREAMING = {"process": None, "forkserver": "forkserver", "spawn": "spawn", "stream-thread": "thread"}
"""The streaming modes (:class:`StreamingRecomputer`) and where each starts its worker: a
multiprocessing start method (None: fork where there is one), or ``"thread"``."""


INTERVAL = 0.15
"""Seconds between partial results of the full list (a status line needs no more)."""
MEMORY_MB = 1500.0
"""Growth of the worker's peak memory at which a search stops with what it has found."""
SECONDS = 120.0
"""Wall-clock time after which a search of one snapshot stops with what it has found."""


@dataclass(frozen=True)
class Chunk:
    """What a worker sends: workspaces ``new`` for ``version`` since its previous chunk."""

    version: int
    new: tuple[Boundary, ...]
    cables: tuple[tuple[Point, ...], ...] | None
    complete: bool
    progress: str
    seconds: float
    error: str | None = None


def _cables_boundary(snap: Any, g: VisibilityGraph) -> Boundary | None:
    """The cables' own workspace (§IV-A) when it is a valid one within the limit, else None."""
    n = len(snap.anchors)
    words = snap.words
    if len(words) != n or n < 2:
        return None
    ids = [g.n_corners + i for i in range(n)]  # the anchors are the graph's fixed points, in order
    paths = [shortest_in_class(g, ids[i], ids[(i + 1) % n], words[i].inverse() * words[(i + 1) % n],
                               bound=graph_distances(g, ids[(i + 1) % n])) for i in range(n)]
    b = make_boundary(paths)
    if b.length > snap.limit + 1e-9 or any(self_tangles(p.points) for p in paths) or loop_crosses(b.ring):
        return None
    return b


def own_stage(snap: Any) -> tuple[VisibilityGraph, Chunk]:
    """Stage 1: the taut cables and the cables' own workspace, as the first chunk."""
    t0 = time.perf_counter()
    g = VisibilityGraph(snap.env, snap.anchors)
    cables: tuple[tuple[Point, ...], ...] = ()
    own = None
    if snap.robot is not None:
        with g.temporary_points([snap.robot]) as (robot,):
            cables = tuple(tuple(shortest_in_class(g, robot, g.n_corners + i, w,
                                                   bound=graph_distances(g, g.n_corners + i)).points)
                           for i, w in enumerate(snap.words[: len(snap.anchors)]))
        own = _cables_boundary(snap, g)
    text = "the cables' own workspace; listing every workspace..."
    return g, Chunk(snap.version, (own,) if own else (), cables, False, text, time.perf_counter() - t0)


class _Cancelled(Exception):
    """A newer snapshot is waiting, or the stage's seconds ran out."""


def simple_stage(snap: Any, g: VisibilityGraph, cancelled: Callable[[], bool] | None = None) -> tuple[Boundary, ...]:
    """Between the stages, for a corner rig: its best simple workspace (:mod:`cablebot.core.bays`, a tenth of a
    second where the full list takes minutes), before the full list; () for another rig, or when
    ``cancelled`` or :data:`SECONDS` stop it."""
    if not corner_rig(snap.env, snap.anchors):
        return ()
    start = time.monotonic()

    def tick() -> None:
        if (cancelled is not None and cancelled()) or time.monotonic() - start > SECONDS:
            raise _Cancelled

    try:
        return tuple(simple_boundaries(g, snap.anchors, snap.limit, 1, tick=tick))
    except _Cancelled:
        return ()


def best_so_far(best: float, bound: float) -> str:
    """``best so far 6664, within 12 % of the bound 7600``: the largest area listed yet against an
    admissible bound on every valid workspace (:func:`cablebot.core.bounds.free_area`: a valid loop
    encloses no obstacle)."""
    gap = 100 * (bound - best) / bound if bound > 0 else 0.0
    return f"best so far {best:.0f}, within {gap:.0f} % of the bound {bound:.0f}"


def stream_snapshot(snap: Any, cancelled: Callable[[], bool] | None = None,
                    interval: float = INTERVAL) -> Iterator[Chunk]:
    """Both stages of one snapshot as chunks; the last is ``complete`` unless ``cancelled``."""
    t0 = time.perf_counter()
    try:
        g, first = own_stage(snap)
        yield first
        if cancelled is not None and cancelled():
            return  # a newer snapshot is waiting: do not start the full search
        if len(snap.anchors) < 2:
            yield Chunk(snap.version, (), None, True, "", time.perf_counter() - t0)
            return
        best, bound = max((b.area for b in first.new), default=0.0), free_area(snap.env)
        simple = simple_stage(snap, g, cancelled)
        if simple:
            best = max(best, simple[0].area)
            yield Chunk(snap.version, simple, None, False, f"{best_so_far(best, bound)}: the best simple "
                        "workspace (its bays convex); listing every workspace...", time.perf_counter() - t0)
        if cancelled is not None and cancelled():
            return
        for p in stream_workspaces(snap.env, snap.anchors, snap.limit, graph=g, cancelled=cancelled,
                                   interval=interval, budget=Budget(SECONDS, MEMORY_MB)):
            if p.stopped == "cancelled":
                return  # a newer snapshot is waiting
            best = max([best, *(b.area for b in p.new)])
            # best so far first: a status line cut at the window's width keeps it, not the class counts
            text = p.brief() if p.complete else f"{best_so_far(best, bound)}; {p.brief()}"
            # a run the memory budget stopped is over: say so where errors are shown
            yield Chunk(snap.version, p.new, None, p.complete or p.stopped is not None, text,
                        time.perf_counter() - t0, text if p.stopped else None)
    except CablebotError as exc:
        yield Chunk(snap.version, (), (), True, "", time.perf_counter() - t0, str(exc))


def _worker(conn: Connection, process: bool = True) -> None:
    """The worker (a process, or a thread with ``process=False``): recompute the newest
    snapshot, stream its chunks back, repeat until the sentinel None."""
    if process:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a forked child inherits SDL's handler
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the app's to handle
    try:
        snap = conn.recv()
        while snap is not None:
            for chunk in stream_snapshot(snap, cancelled=conn.poll):
                conn.send(chunk)
            snap = conn.recv()
            while snap is not None and conn.poll():
                snap = conn.recv()
    except (EOFError, OSError):
        pass  # the app is gone (its end of the pipe closed): so is the worker's work
    finally:
        conn.close()


@dataclass
class _Accumulated:
    """The full list of one version, grown chunk by chunk (each workspace once, by its words)."""

    version: int
    words: tuple[Word, ...] = ()
    """The cables' words of the snapshot (to find the cables' own workspace in the list)."""
    workspaces: list[Boundary] = field(default_factory=list)
    listed: set[tuple[Word, ...]] = field(default_factory=set)
    cables: tuple[tuple[Point, ...], ...] = ()

    def add(self, chunk: Chunk) -> None:
        for b in chunk.new:
            if b.words not in self.listed:
                self.listed.add(b.words)
                self.workspaces.append(b)
        self.workspaces.sort(key=Boundary.sort_key)
        if chunk.cables is not None:
            self.cables = chunk.cables


def _context(start: str | None) -> Any:
    """The multiprocessing context a worker process starts from."""
    if start is None:
        # fork where there is one: spawn would re-run the caller's main module (a script);
        # the forked worker only runs numpy/shapely code
        start = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    ctx = multiprocessing.get_context(start)
    if start == "forkserver":
        ctx.set_forkserver_preload([__name__])  # each worker forks with the planner imported
    return ctx


class StreamingRecomputer:
    """The streaming recompute modes (:data:`STREAMING`): one worker (a process, forked or from a
    forkserver, or a thread) that a newer snapshot cancels, latest snapshot wins, results stream in.

    ``make_result(acc, chunk)`` turns the accumulated list into whatever the caller shows (the
    :class:`~cablebot.sandbox.model.model.Model` builds its ``Result``).
    """

    def __init__(self, make_result: Callable[[_Accumulated, Chunk], Any], start: str | None = None) -> None:
        if start not in STREAMING.values():
            raise CablebotError(f"worker start {start!r}: use one of "
                                f"{', '.join(str(v) for v in STREAMING.values())}")
        self.make_result = make_result
        self.start = start
        """Where the worker runs: a multiprocessing start method (None: fork where there is
        one), or ``"thread"``."""
        self.conn: Connection | None = None
        self.proc: multiprocessing.process.BaseProcess | threading.Thread | None = None
        self.latest = -1
        self.finished = -1
        self.acc: _Accumulated | None = None
        self.words: dict[int, tuple[Word, ...]] = {}
        self.sent = -1
        """Version of the last snapshot sent to the worker."""
        self.started = -1
        """Newest version the worker has answered (it has begun that snapshot)."""
        self.waiting: Any | None = None
        """The newest snapshot not sent yet."""

    def _start(self) -> Connection:
        if self.conn is None:
            if self.start == "thread":
                ours, theirs = multiprocessing.Pipe()
                self.proc = threading.Thread(target=_worker, args=(theirs, False), daemon=True,
                                             name="cablebot-recompute")
                self.proc.start()
            else:
                ctx = _context(self.start)
                ours, theirs = ctx.Pipe()
                self.proc = ctx.Process(target=_worker, args=(theirs,), daemon=True, name="cablebot-recompute")
                self.proc.start()
                theirs.close()
            self.conn = ours
        return self.conn

    def submit(self, snap: Any) -> None:
        """Recompute ``snap`` next (a newer submit replaces it if it has not been sent yet).

        At most one snapshot waits in the pipe: the next is sent once the worker has begun the
        previous one (its first chunk arrived).  So a send never blocks on a full pipe while
        the worker blocks sending its chunks back.
        """
        self.latest = snap.version
        self.words[snap.version] = tuple(snap.words)
        self.waiting = snap
        self._send()

    def _send(self) -> None:
        if self.waiting is not None and self.sent <= self.started:
            self._start().send(self.waiting)
            self.sent, self.waiting = self.waiting.version, None

    def poll(self) -> Any | None:
        """The newest result (partial or complete) that arrived since the last poll, if any."""
        conn = self.conn
        if conn is None:
            self._send()
            return None
        last: Chunk | None = None
        try:
            while conn.poll():
                last = conn.recv()
                self._take(last)
        except (EOFError, OSError):
            last = self._lost()
        self._send()
        if last is None or self.acc is None:
            return None
        return self.make_result(self.acc, last)

    def _take(self, chunk: Chunk) -> None:
        if self.acc is None or self.acc.version != chunk.version:
            self.acc = _Accumulated(chunk.version, words=self.words.pop(chunk.version, ()))
            self.words = {v: w for v, w in self.words.items() if v > chunk.version}
        self.acc.add(chunk)
        self.started = max(self.started, chunk.version)
        if chunk.complete:
            self.finished = max(self.finished, chunk.version)

    def _lost(self) -> Chunk:
        """The worker died (killed for its memory, say): a last chunk that says so, where
        errors are shown; the next snapshot starts a new worker."""
        proc = self.proc
        self.close(timeout=0.5)
        code = getattr(proc, "exitcode", None)
        self.sent = self.started = self.latest
        self.waiting = None
        chunk = Chunk(self.latest, (), (), True, "", 0.0,
                      f"the recompute worker stopped (exit code {code}); the next edit starts a new one")
        self._take(chunk)
        return chunk

    @property
    def busy(self) -> bool:
        return self.conn is not None and self.finished < self.latest

    def close(self, timeout: float = 2.0) -> None:
        if self.conn is None:
            return
        try:
            self.conn.send(None)
        except (BrokenPipeError, OSError):
            pass
        proc = self.proc
        if proc is not None:
            proc.join(timeout)  # a thread ends at its stream's next look at the pipe
            if proc.is_alive() and not isinstance(proc, threading.Thread):
                proc.kill()  # SIGKILL: no handler can turn it into a quit event
                proc.join(timeout)
        self.conn.close()
        self.conn, self.proc = None, None


# The one-shot recompute (sync, thread or pool process) the Model uses when it does not stream.

@dataclass(frozen=True)
class Snapshot:
    """What a recompute needs, frozen at one version of the scene."""

    version: int
    env: Environment
    anchors: tuple[Point, ...]
    limit: float
    robot: Point | None
    words: tuple[Word, ...]


@dataclass(frozen=True)
class Result:
    version: int
    workspaces: list[Any]
    cables: tuple[tuple[Point, ...], ...]
    cable_workspace: int | None
    seconds: float
    error: str | None = None
    complete: bool = True
    """False while the full list is still streaming in (``workspaces`` is then a part of it)."""
    progress: str | None = None


def recompute(snap: Snapshot) -> Result:
    """Valid workspaces (Alg. 1 + 2) and taut cables of a snapshot; errors become a message."""

    t0 = time.perf_counter()
    try:
        g = VisibilityGraph(snap.env, snap.anchors)
        ws = valid_boundaries(snap.env, snap.anchors, snap.limit, graph=g) if len(snap.anchors) >= 2 else []
        cables: tuple[tuple[Point, ...], ...] = ()
        if snap.robot is not None:
            cables = tuple(tuple(shortest_in_class(g, snap.robot, a, w).points)
                           for a, w in zip(snap.anchors, snap.words))
        own = cable_workspace(ws, snap.words)
        return Result(snap.version, ws, cables, own, time.perf_counter() - t0)
    except CablebotError as exc:
        return Result(snap.version, [], (), None, time.perf_counter() - t0, str(exc))


def cable_workspace(workspaces: Sequence[Any], words: Sequence[Word]) -> int | None:
    """Index of the workspace the cables define (§IV-A): words h(b_i)^-1 h(b_i+1)."""
    n = len(words)
    if n < 2:
        return None
    want = tuple(words[i].inverse() * words[(i + 1) % n] for i in range(n))
    for k, b in enumerate(workspaces):
        if tuple(b.words) == want:
            return k
    return None


def streamed_result(acc: Any, chunk: Any) -> Result:
    """A :class:`Result` from a streaming worker's accumulated list (see :class:`StreamingRecomputer`)."""
    ws = list(acc.workspaces)
    return Result(acc.version, ws, acc.cables, cable_workspace(ws, acc.words), chunk.seconds,
                  chunk.error, chunk.complete, chunk.progress)


class Recomputer:
    """Runs :func:`recompute` now (``mode="sync"``), on a worker thread or in a worker process.

    Latest wins: while one job runs, newer snapshots replace the queued one.  The process mode
    is what keeps the app's frame rate: the search runs on another core instead of sharing the
    interpreter lock with the drawing.
    """

    def __init__(self, mode: str) -> None:
        if mode not in MODES:
            known = dict.fromkeys([*MODES, *STREAMING])
            raise CablebotError(f"recompute mode {mode!r}: use one of {', '.join(known)}")
        self.mode = mode
        self.pool: Executor | None = None
        self.future: Future[Result] | None = None
        self.queued: Snapshot | None = None
        self.done: Result | None = None

    def _executor(self) -> Executor:
        if self.pool is None:
            if self.mode == "thread":
                self.pool = ThreadPoolExecutor(1, thread_name_prefix="cablebot-recompute")
            else:
                import multiprocessing

                # fork where there is one: spawn would re-run the caller's main module (a
                # script or a notebook); the forked worker only runs numpy/shapely code
                methods = multiprocessing.get_all_start_methods()
                ctx = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
                self.pool = ProcessPoolExecutor(1, mp_context=ctx)
        return self.pool

    def submit(self, snap: Snapshot) -> None:
        if self.mode == "sync":
            self.done = recompute(snap)
        elif self.future is None:
            self.future = self._executor().submit(recompute, snap)
        else:
            self.queued = snap

    def poll(self) -> Result | None:
        if self.future is not None and self.future.done():
            self.done, self.future = self.future.result(), None
            if self.queued is not None:
                snap, self.queued = self.queued, None
                self.submit(snap)
        out, self.done = self.done, None
        return out

    @property
    def busy(self) -> bool:
        return self.future is not None or self.queued is not None

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None
