"""The app's streaming recompute: the cables' workspace first, the full list later, stale work cancelled."""

from __future__ import annotations

import dataclasses
import signal
import time

import pytest

from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import load_level
from cablebot.core.workspace import boundary_from_cables, valid_boundaries
from cablebot.sandbox.model.model import Model, Snapshot
from cablebot.sandbox.model.recompute import StreamingRecomputer, stream_snapshot


def _wait(pred, seconds: float = 60.0) -> None:  # type: ignore[no-untyped-def]
    end = time.monotonic() + seconds
    while not pred():
        assert time.monotonic() < end, "the worker did not answer"
        time.sleep(0.005)


def test_first_result_is_the_cables_workspace_then_the_full_list_streams_in() -> None:
    level = load_level("cluttered-20")
    m = Model(level, mode="process")
    try:
        own = boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)
        # at once, before any worker answered: the cables' own workspace, selected, and pending
        assert [b.words for b in m.workspaces] == [own.words]
        assert m.own == 0 and m.selected == 0 and m.pending and m.progress
        m.settle()
        assert not m.pending and m.progress is None
        ref = valid_boundaries(level.environment, level.anchors, level.limit)
        assert [b.words for b in m.workspaces] == [b.words for b in ref]
        assert m.workspaces[m.own].words == own.words and m.selected == m.own
    finally:
        m.close()


def _heavy(level_name: str = "cluttered-20") -> Snapshot:
    """A snapshot whose full enumeration would run for minutes (a very long limit)."""
    level = load_level(level_name)
    words = tuple(homotopy_word(c, level.environment) for c in level.cables)
    return Snapshot(1, level.environment, level.anchors, 1.6 * 4 * level.environment.width, level.robot, words)


def test_stream_stops_when_cancelled_after_the_first_chunk() -> None:
    chunks = list(stream_snapshot(_heavy(), cancelled=lambda: True))
    assert len(chunks) == 1 and not chunks[0].complete and chunks[0].cables


def test_a_newer_snapshot_cancels_the_stale_recompute() -> None:
    seen: list[tuple[int, bool]] = []
    r = StreamingRecomputer(lambda acc, chunk: seen.append((chunk.version, chunk.complete)) or chunk)
    try:
        heavy = _heavy()
        r.submit(heavy)
        _wait(lambda: r.poll() is not None)  # the worker is on the heavy search now
        light = dataclasses.replace(heavy, version=2, limit=850.0)  # below every loop: no workspace
        r.submit(light)
        _wait(lambda: (r.poll(), r.finished == 2)[1])
        assert (2, True) in seen and (1, True) not in seen
        assert not r.busy
    finally:
        r.close()


def test_close_ends_a_busy_worker_and_terminate_works_despite_a_parent_sigterm_handler() -> None:
    old = signal.signal(signal.SIGTERM, signal.SIG_IGN)  # as SDL does in the app's process
    try:
        r = StreamingRecomputer(lambda acc, chunk: chunk)
        r.submit(_heavy())
    finally:
        signal.signal(signal.SIGTERM, old)
    proc = r.proc
    assert proc is not None
    _wait(lambda: r.poll() is not None)
    proc.terminate()  # the worker restored the default action: this ends it
    proc.join(10)
    assert not proc.is_alive()
    r.close()
    busy = StreamingRecomputer(lambda acc, chunk: chunk)
    busy.submit(_heavy())
    _wait(lambda: busy.poll() is not None)
    worker = busy.proc
    busy.close(timeout=10)
    assert worker is not None and not worker.is_alive()


@pytest.mark.parametrize("name", ["paper-fig7", "two-obstacles"])
def test_streaming_and_sync_models_agree(name: str) -> None:
    level = load_level(name)
    a, b = Model(level, mode="process"), Model(level, mode="sync")
    try:
        a.move_obstacle(level.environment.obstacles[0].id, 3, 2)
        b.move_obstacle(level.environment.obstacles[0].id, 3, 2)
        a.settle()
        assert [w.words for w in a.workspaces] == [w.words for w in b.workspaces]
        assert a.own == b.own and a.cables == b.cables
    finally:
        a.close()
        b.close()


def test_app_opens_cluttered_20_at_once_and_plays_its_tour() -> None:
    pytest.importorskip("pygame")
    from cablebot.sandbox.app.window import App

    level = load_level("cluttered-20")
    app = App(level, headless=True, recompute="process", physics=False, size=(600, 600))
    try:
        app.frame([])
        assert len(app.model.workspaces) == 1 and app.model.own == 0  # the cables' own, first
        assert "listing every workspace" in app.status()
        pb = app.play()  # plans in the cables' workspace without waiting for the full list
        assert sorted(pb.plan.order) == list(range(len(level.tasks)))
        for _ in range(200):
            if pb.finished:
                break
            app.update(0.25)
        assert pb.finished
        _, _, done = pb.state()
        assert done == frozenset(range(len(level.tasks)))
        app.model.settle()
        assert len(app.model.workspaces) == level.expect["workspaces"]
    finally:
        app.close()


def test_a_search_the_memory_budget_stops_ends_with_a_message(monkeypatch: pytest.MonkeyPatch) -> None:
    import itertools

    import cablebot.core.enumeration as en

    growth = itertools.count(0, 1000)  # each look at the peak memory finds 1000 MB more
    monkeypatch.setattr(en, "_peak_megabytes", lambda: float(next(growth)))
    chunks = list(stream_snapshot(_heavy()))
    last = chunks[-1]
    assert last.complete and last.error is not None and "stopped at budget" in last.error


def test_a_burst_of_edits_never_blocks_and_ends_with_the_newest_scene() -> None:
    level = load_level("cluttered-20")
    m = Model(level, mode="process")
    try:
        for k in range(200):  # far more snapshots than a pipe holds, without polling in between
            m._runner.submit(dataclasses.replace(m.snapshot(), version=1000 + k))
        _wait(lambda: (m._runner.poll(), m._runner.started == 1199)[1])
        assert m._runner.sent == 1199 and m._runner.waiting is None
    finally:
        m.close()


@pytest.mark.parametrize("start", ["forkserver", "thread"])
def test_a_newer_snapshot_cancels_the_stale_recompute_wherever_the_worker_runs(start: str) -> None:
    """The notebook's workers (a process forked from a clean server, or a thread) stream and
    cancel through the same pipe as the app's forked one."""
    seen: list[tuple[int, bool]] = []
    r = StreamingRecomputer(lambda acc, chunk: seen.append((chunk.version, chunk.complete)) or acc, start)
    try:
        heavy = _heavy()
        r.submit(heavy)
        _wait(lambda: r.poll() is not None)
        r.submit(dataclasses.replace(heavy, version=2, limit=850.0))
        _wait(lambda: (r.poll(), r.finished == 2)[1])
        assert (2, True) in seen and (1, True) not in seen and not r.busy
        assert r.acc is not None and r.acc.version == 2 and r.acc.workspaces == []
    finally:
        r.close(timeout=10)
    assert r.proc is None


def test_a_worker_that_dies_is_reported_and_the_next_snapshot_starts_another() -> None:
    results: list[tuple[int, bool, str | None]] = []
    r = StreamingRecomputer(lambda acc, chunk: results.append((chunk.version, chunk.complete, chunk.error)))
    try:
        heavy = _heavy()
        r.submit(heavy)
        _wait(lambda: (r.poll(), bool(results))[1])
        assert r.proc is not None and not isinstance(r.proc, __import__("threading").Thread)
        r.proc.kill()  # as the kernel's out-of-memory killer would
        _wait(lambda: (r.poll(), results[-1][1])[1])
        version, _, error = results[-1]
        assert version == 1 and error is not None and "recompute worker stopped" in error and not r.busy
        r.submit(dataclasses.replace(heavy, version=2, limit=850.0))
        _wait(lambda: (r.poll(), r.finished == 2)[1])
        assert results[-1] == (2, True, None)
    finally:
        r.close()


def test_an_unknown_worker_start_is_refused_by_name() -> None:
    from cablebot.core.errors import CablebotError

    with pytest.raises(CablebotError, match="worker start 'fork-bomb'"):
        StreamingRecomputer(lambda acc, chunk: chunk, "fork-bomb")


def test_a_cluttered_search_says_best_so_far_and_the_gap_from_the_first_chunks() -> None:
    """Issue 24, deliver 3: the worker both front ends share shows the cables' own workspace at
    once, then, while the list grows, the best area so far against the free-area bound."""
    import re

    from cablebot.core.bounds import free_area

    snap = _heavy()
    stream = stream_snapshot(snap, interval=0.0)
    try:
        first = next(stream)
        assert first.new and not first.complete  # the cables' own workspace, before any search
        own = first.new[0].area
        later = [next(stream) for _ in range(3)]
    finally:
        stream.close()
    bound = free_area(snap.env)
    for chunk in later:
        assert not chunk.complete
        own = max([own, *(b.area for b in chunk.new)])
        got = re.search(r"best so far (\d+), within (\d+) % of the bound (\d+)", chunk.progress)
        assert got is not None, chunk.progress
        best, gap, shown = (int(x) for x in got.groups())
        assert best == int(f"{own:.0f}") and shown == int(f"{bound:.0f}")
        assert gap == int(f"{100 * (bound - own) / bound:.0f}")


def test_a_corner_rig_shows_its_best_simple_workspace_before_the_full_list() -> None:
    """cluttered-20 has its winches at the corners: the chunk after the cables' own workspace holds
    the best simple workspace (by shapely, the largest of the full list whose loop is simple), and
    the list the front ends grow from the chunks holds it once, as the full list does."""
    import shapely

    from cablebot.sandbox.model.recompute import _Accumulated

    level = load_level("cluttered-20")
    words = tuple(homotopy_word(c, level.environment) for c in level.cables)
    snap = Snapshot(1, level.environment, level.anchors, level.limit, level.robot, words)
    chunks = list(stream_snapshot(snap, interval=0.0))
    full = valid_boundaries(level.environment, level.anchors, level.limit)
    simple = [b for b in full if shapely.LinearRing(b.ring).is_simple]
    assert [b.words for b in chunks[1].new] == [simple[0].words]
    assert "the best simple workspace" in chunks[1].progress and not chunks[1].complete
    assert chunks[1].progress.startswith(f"best so far {simple[0].area:.0f}, within")
    acc = _Accumulated(1)
    for chunk in chunks:
        acc.add(chunk)
    assert [b.words for b in acc.workspaces] == [b.words for b in full] and chunks[-1].complete
