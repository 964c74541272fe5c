"""The notebook widget recomputes as the app does (issue 12, deliverable 3): inside a kernel the
cables' own workspace shows first, the full list streams in with its progress on the status
line, a newer scene cancels the stale search, and cells that read results get complete lists."""

from __future__ import annotations

import asyncio
import dataclasses
import re
import time
from collections.abc import Callable
from typing import Any

import pytest

from cablebot.core.level import load_level
from cablebot.core.workspace import boundary_from_cables, valid_boundaries

pytest.importorskip("ipywidgets")
pytest.importorskip("ipycanvas")
pytest.importorskip("pygame")

PROGRESS = re.compile(r"listing\.\.\. \d+ found.* \(pairs \d/4, classes \d+/\d+/\d+/\d+\)")
"""The status line while the list streams in: workspaces found, pairs done, classes per pair."""


async def _until(cond: Callable[[], bool], what: str, seconds: float = 120.0) -> None:
    """Let the kernel's loop run (its poll timer) until ``cond()``; fail if it never comes."""
    end = time.monotonic() + seconds
    while not cond():
        assert time.monotonic() < end, f"never happened: {what}"
        await asyncio.sleep(0.01)


def _statuses(w: Any) -> list[str]:
    seen: list[str] = []
    w.status.observe(lambda ch: seen.append(ch["new"]), names="value")
    return seen


def test_in_a_kernel_the_cables_workspace_comes_first_then_the_list_streams_in(make_widget: Any) -> None:
    # L 1060, not the level's 1030: 389 workspaces in about 1.2 s, so the kernel's timer polls the
    # stream several times (at 1030 the 35 came in 0.4 s, and on a loaded CI machine no poll fell
    # between the first chunk and the last)
    level = dataclasses.replace(load_level("cluttered-20"), limit=1060)
    own = boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)
    ref = valid_boundaries(level.environment, level.anchors, level.limit)
    assert len(ref) > 300

    async def main() -> None:
        w = make_widget(level)
        seen = _statuses(w)
        m = w.model
        assert m.mode == "forkserver" and m.pending
        # at once: the cables' own workspace only, highlighted, the listing announced
        assert [b.words for b in m.workspaces] == [own.words] and m.own == m.selected == 0
        assert "1 workspace" in w.status.value and "listing every workspace" in w.status.value
        assert "(cables' own)" in w.workspace.options[0][0]
        draws = w.draws
        await _until(lambda: not m.pending, "the complete list")
        partial = [s for s in seen if PROGRESS.search(s)]
        assert partial, seen  # the progress showed while the search ran
        assert all("list complete" not in s for s in partial)
        assert f"{len(ref)} workspaces" in w.status.value and "list complete" in w.status.value
        assert w.draws > draws + len(partial) // 2  # the canvas followed the stream
        assert [b.words for b in m.workspaces] == [b.words for b in ref]
        assert m.workspaces[m.own].words == own.words and m.selected == m.own

    asyncio.run(main())


def test_a_drag_during_a_long_search_cancels_it_and_shows_the_new_scene(make_widget: Any) -> None:
    level = load_level("cluttered-20")

    async def main() -> None:
        w = make_widget("cluttered-20")
        m = w.model
        await _until(lambda: not m.pending, "the first complete list")
        w.set_limit(1280)  # a search that would run for minutes
        stale = m.version
        await _until(lambda: m.shown == stale and PROGRESS.search(w.status.value) is not None,
                     "the long search under way")
        w.drag((131.0, 53.0), (131.0, 56.0), steps=3)  # obstacle o5, up a little
        new = m.version
        assert new > stale and m.env.obstacle("o5").rep == pytest.approx((131.0, 56.0))
        await _until(lambda: m.shown == new and PROGRESS.search(w.status.value) is not None,
                     "the new scene's search under way (the stale one was not given up)")
        assert m._runner.finished < stale  # the stale search never ran to its end
        own = boundary_from_cables(m.env, m.anchors, m.robot, m.cables)
        assert m.workspaces[m.own].words == own.words  # the new scene's cables' own workspace
        w.set_limit(level.limit)
        # a cell reading the results waits for the complete list of the scene as it is now
        got = [b.words for b in w.workspaces]
        assert "list complete" in w.status.value and not m.pending
        assert got == [b.words for b in valid_boundaries(m.env, m.anchors, level.limit)]

    asyncio.run(main())


def test_outside_a_kernel_the_widget_computes_at_once(make_widget: Any) -> None:
    """A script has no loop to poll a worker with (and a forkserver would re-run an unguarded
    script's main module): the widget computes in the caller, complete at once."""
    w = make_widget("paper-fig7")
    assert w.model.mode == "sync" and not w.model.pending and w.model._runner.mode == "sync"
    assert "5 workspaces" in w.status.value and "list complete" not in w.status.value


def test_displaying_a_widget_does_not_wait_for_a_listing_that_takes_minutes(
        make_widget: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    """A cell ending in ``w`` shows the live canvas and a stored picture; on a scene whose full
    list takes minutes the picture holds the cables' own workspace and says the list is coming
    (before, the picture waited for the whole list: the cell did not end)."""
    import dataclasses

    import cablebot.sandbox.notebook.widget as nb

    monkeypatch.setattr(nb, "PICTURE_WAIT", 0.2)
    level = dataclasses.replace(load_level("cluttered-20"), limit=1280.0)

    async def main() -> None:
        w = make_widget(level)
        bundle = w._repr_mimebundle_()
        assert "image/png" in bundle and "application/vnd.jupyter.widget-view+json" in bundle
        status = w.status_text()
        assert w.model.pending and (PROGRESS.search(status) or "listing every workspace" in status)
        assert w.model.own is not None  # the cables' own workspace is in the picture

    asyncio.run(main())
