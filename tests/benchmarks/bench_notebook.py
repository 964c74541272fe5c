"""Canvas updates per second while an obstacle is dragged in the notebook, in a real browser.

Voila serves the widget on paper-fig7; headless Chromium drags obstacle ``a`` with real mouse
events (one move every 16 ms, 90 units/s) in a loop up over ``b``, right across the rays of
``b`` and ``g`` and back, for about 5 s.  Browser-side timestamps (``tests/browser.py``) give:

- **updates/s**: redraws the page received during the drag, per second (the kernel applies the
  latest mouse position when it is busy, so updates can be fewer than moves);
- **latency**: from a mouse move to the next redraw, median and 95th percentile;
- **isolated latency**: single moves half a second apart, median;
- **server CPU**: CPU seconds of Voila and its kernel per second of drag (1.0 = one core).

Each row is the median of ``RUNS`` fresh runs (new server, kernel and browser), with the spread
(min .. max) of the updates/s, the modes of :data:`MODES` alternated run by run (the load
changes on a shared machine).  Goal: >= 20 updates a second on paper-fig7.

Run: ``python -m tests.benchmarks.bench_notebook [MODE ...]``
"""

from __future__ import annotations

import math
import statistics
import time

from cablebot.core.level import load_level
from cablebot.sandbox.render import make_view
from tests import browser

from ._results import load_average, machine, table, write_section

RUNS = 3
LOOP = [(35.0, 125.0), (35.0, 170.0), (150.0, 170.0), (35.0, 170.0)]
SPEED = 90.0
MOVE_MS = 16


def _drag_pixels(seconds: float) -> list[tuple[float, float]]:
    view = make_view(load_level("paper-fig7").environment, (browser.SIZE, browser.SIZE))
    step = SPEED * MOVE_MS / 1000
    pts = [LOOP[0]]
    legs = [(LOOP[0], LOOP[1])] + list(zip(LOOP[1:], LOOP[2:] + LOOP[1:2])) * 20
    for a, b in legs:
        n = max(1, round(math.dist(a, b) / step))
        pts += [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(1, n + 1)]
        if len(pts) * MOVE_MS / 1000 > seconds:
            break
    return [view.to_screen(p) for p in pts]


def _latencies(moves: list[float], draws: list[float]) -> list[float]:
    """For each move, the time to the first redraw after it (moves with no later redraw are left out)."""
    out, j = [], 0
    for m in moves:
        while j < len(draws) and draws[j] < m:
            j += 1
        if j < len(draws):
            out.append(draws[j] - m)
    return out


def run(recompute: str, seconds: float = 5.0) -> dict[str, float]:
    with browser.LivePage("paper-fig7", recompute=recompute) as page:
        pixels = _drag_pixels(seconds)
        cpu0, t0 = page.server_cpu(), time.perf_counter()
        page.drag(pixels, pause_ms=MOVE_MS)
        wall = time.perf_counter() - t0
        cpu = page.server_cpu() - cpu0
        page.wait(lambda d: page.settled(), timeout=60)
        moves, draws = page.timestamps()
        during = [d for d in draws if moves[0] <= d <= moves[-1]]
        lat = _latencies(moves, draws)
        isolated = _isolated(page)
        return {"updates": len(during) / ((moves[-1] - moves[0]) / 1000), "moves": len(moves) / wall,
                "lat": statistics.median(lat), "p95": sorted(lat)[int(0.95 * (len(lat) - 1))],
                "isolated": statistics.median(isolated), "cpu": cpu / wall, "words": page.words_text()}


def _isolated(page: browser.LivePage, n: int = 8) -> list[float]:
    """Single mouse moves (a small drag of obstacle a, one motion at a time), each waited for."""
    from selenium.webdriver.common.action_chains import ActionChains

    view = make_view(load_level("paper-fig7").environment, (browser.SIZE, browser.SIZE))
    x, y = view.to_screen((35.0, 170.0))
    chain = ActionChains(page.driver, duration=0)
    chain.move_to_element_with_offset(page.canvas, round(x - browser.SIZE / 2), round(y - browser.SIZE / 2))
    chain.click_and_hold().perform()
    out = []
    for k in range(n):
        _, before = page.timestamps()
        ActionChains(page.driver, duration=0).move_by_offset(3 if k % 2 == 0 else -3, 0).perform()
        page.wait(lambda d: len(page.timestamps()[1]) > len(before), timeout=30)
        moves, draws = page.timestamps()
        out.append(draws[len(before)] - moves[-1])
        time.sleep(0.5)
    ActionChains(page.driver, duration=0).release().perform()
    return out


MODES = ("thread", "forkserver", "stream-thread", "sync")
"""The widget's recompute modes measured: the one-shot worker thread (the notebook's default
before streaming), the streaming worker process from a forkserver (the default now), the same
stream on a worker thread, and everything inside each mouse event (the peer)."""


def main(argv: list[str] | None = None) -> None:
    import sys

    modes = (argv if argv is not None else sys.argv[1:]) or list(MODES)
    runs: dict[str, list[dict[str, float]]] = {m: [] for m in modes}
    loads = []
    for _ in range(RUNS):  # alternated: one run of each mode back to back, then again
        for recompute in modes:
            runs[recompute].append(run(recompute))
            print(recompute, {k: v for k, v in runs[recompute][-1].items() if k != "words"},
                  "load", load_average(), flush=True)
        loads.append(load_average())
    rows = []
    for recompute in modes:
        ups = [r["updates"] for r in runs[recompute]]

        def med(key: str) -> float:
            return statistics.median(r[key] for r in runs[recompute])

        rows.append([recompute, med("updates"), f"{min(ups):.1f} .. {max(ups):.1f}", med("moves"), med("lat"),
                     med("p95"), med("isolated"), med("cpu")])
    base = rows[0][1]
    for r in rows:
        r.insert(2, r[1] / base)
    body = (
        "Command: `python -m tests.benchmarks.bench_notebook` (" + machine() + ", 2 shared cores; "
        "Voila, headless Chromium)\n\n"
        "The notebook widget on paper-fig7 in a real browser: obstacle `a` dragged with real mouse "
        f"events in a loop across the rays of `b` and `g` (a move every {MOVE_MS} ms, 90 units/s, ~5 s). "
        f"Medians of {RUNS} fresh runs (server, kernel, browser), the modes alternated run by run. "
        "Goal: >= 20 canvas updates a second. Load average after each round: " + "; ".join(loads) +
        ". chromedriver delivers the moves more slowly than "
        "asked (the mouse moves/s column), so the updates are bounded by it as much as by the kernel.\n\n"
        + table(["recompute", "updates/s", "ratio", "spread updates/s", "mouse moves/s", "median latency ms",
                 "p95 latency ms", "isolated move latency ms", "server CPU (cores)"], rows)
    )
    write_section("notebook", body)


if __name__ == "__main__":
    main()
