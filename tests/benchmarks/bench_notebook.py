"""Canvas updates per second while an obstacle is dragged in the notebook, in a real browser.

Voila serves the widget on paper-fig7 (or ``--level cluttered-20``); headless Chromium drags
obstacle ``a`` with real mouse events (one move every 16 ms, 90 units/s) in a loop up over ``b``,
right across the rays of ``b`` and ``g`` and back, for about 5 s (on cluttered-20: ``o5`` round
a 10-unit square).  Browser-side timestamps (``tests/browser.py``) give:

- **updates/s**: redraws the page received during the drag, per second (the kernel applies the
  latest mouse position when it is busy, so updates can be fewer than moves);
- **results/s**: recompute results the widget applied (the cables' own workspace or a list);
- **latency**: from a mouse move to the next redraw, median and 95th percentile;
- **isolated latency**: single moves half a second apart, median;
- **server CPU**: CPU seconds of Voila and its kernel per second of drag (1.0 = one core).

Each row is the median of ``RUNS`` fresh runs (new server, kernel and browser), with the spread
(min .. max) of the updates/s, the modes of :data:`MODES` alternated run by run (the load
changes on a shared machine).  Goal: >= 20 updates a second on paper-fig7.

Run: ``python -m tests.benchmarks.bench_notebook [MODE ...] [--level cluttered-20]``
"""

from __future__ import annotations

import math
import statistics
import time

from cablebot.core.level import load_level
from cablebot.sandbox.render.scene import make_view
from tests import browser

from ._results import load_average, machine, table, write_section

RUNS = 3
DRAGS = {
    "paper-fig7": [(35.0, 125.0), (35.0, 170.0), (150.0, 170.0), (35.0, 170.0)],
    "cluttered-20": [(131.0, 53.0), (131.0, 63.0), (141.0, 63.0), (131.0, 63.0)],
}
"""Each level's drag: the obstacle picked up at the first point, then a loop over the others."""
ISOLATED = {"paper-fig7": (35.0, 170.0)}
"""Where the single moves grab the obstacle after the drag (elsewhere: where the drag let go)."""
SPEED = 90.0
MOVE_MS = 16


def _drag_points(level: str, seconds: float) -> list[tuple[float, float]]:
    """The drag's points in world units, one a move."""
    loop = DRAGS[level]
    step = SPEED * MOVE_MS / 1000
    pts = [loop[0]]
    legs = [(loop[0], loop[1])] + list(zip(loop[1:], loop[2:] + loop[1:2])) * 200
    for a, b in legs:
        n = max(1, round(math.dist(a, b) / step))
        pts += [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(1, n + 1)]
        if len(pts) * MOVE_MS / 1000 > seconds:
            break
    return pts


def _results(page: browser.LivePage) -> int:
    """How many recompute results (partial or complete) the widget has shown so far."""
    text = page.driver.execute_script("return document.querySelector('.cablebot-words .draws').textContent")
    return int(text.split("results")[1])


def _latencies(moves: list[float], draws: list[float]) -> list[float]:
    """For each move, the time to the first redraw after it (moves with no later redraw are left out)."""
    out, j = [], 0
    for m in moves:
        while j < len(draws) and draws[j] < m:
            j += 1
        if j < len(draws):
            out.append(draws[j] - m)
    return out


def run(recompute: str, level: str = "paper-fig7", seconds: float = 5.0) -> dict[str, float]:
    with browser.LivePage(level, recompute=recompute) as page:
        page.wait(lambda d: page.settled(), timeout=120)
        view = make_view(load_level(level).environment, (browser.SIZE, browser.SIZE))
        points = _drag_points(level, seconds)
        pixels = [view.to_screen(p) for p in points]
        cpu0, t0, res0 = page.server_cpu(), time.perf_counter(), _results(page)
        page.drag(pixels, pause_ms=MOVE_MS)
        wall = time.perf_counter() - t0
        cpu, results = page.server_cpu() - cpu0, _results(page) - res0
        page.wait(lambda d: page.settled(), timeout=120)
        moves, draws = page.timestamps()
        during = [d for d in draws if moves[0] <= d <= moves[-1]]
        lat = _latencies(moves, draws)
        isolated = _isolated(page, level, ISOLATED.get(level, points[-1]))
        return {"updates": len(during) / ((moves[-1] - moves[0]) / 1000), "moves": len(moves) / wall,
                "results": results / wall, "lat": statistics.median(lat),
                "p95": sorted(lat)[int(0.95 * (len(lat) - 1))], "isolated": statistics.median(isolated),
                "cpu": cpu / wall, "words": page.words_text()}


def _isolated(page: browser.LivePage, level: str, at: tuple[float, float], n: int = 8) -> list[float]:
    """Single mouse moves (a small drag of the obstacle grabbed at ``at``, one motion at a
    time), each waited for."""
    from selenium.webdriver.common.action_chains import ActionChains

    view = make_view(load_level(level).environment, (browser.SIZE, browser.SIZE))
    x, y = view.to_screen(at)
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
    import argparse

    p = argparse.ArgumentParser(description="the notebook widget dragged in headless Chromium")
    p.add_argument("modes", nargs="*", default=list(MODES), help="recompute modes, alternated run by run")
    p.add_argument("--level", default="paper-fig7", choices=sorted(DRAGS))
    args = p.parse_args(argv)
    runs: dict[str, list[dict[str, float]]] = {m: [] for m in args.modes}
    loads = []
    for _ in range(RUNS):  # alternated: one run of each mode back to back, then again
        for recompute in args.modes:
            runs[recompute].append(run(recompute, args.level))
            print(recompute, {k: v for k, v in runs[recompute][-1].items() if k != "words"},
                  "load", load_average(), flush=True)
        loads.append(load_average())
    rows = [_row(recompute, runs[recompute]) for recompute in args.modes]
    base = rows[0][1]
    for r in rows:
        r.insert(2, r[1] / base)
    moved = "obstacle `a` across the rays of `b` and `g`" if args.level == "paper-fig7" else "obstacle `o5`"
    body = (
        f"Command: `python -m tests.benchmarks.bench_notebook {' '.join(args.modes)} --level {args.level}` ("
        + machine() + ", 2 shared cores; Voila, headless Chromium)\n\n"
        f"The notebook widget on {args.level} in a real browser: {moved} dragged with real mouse "
        f"events in a loop (a move every {MOVE_MS} ms, 90 units/s, ~5 s). "
        f"Medians of {RUNS} fresh runs (server, kernel, browser), the modes alternated run by run. "
        "Goal: >= 20 canvas updates a second. Load average after each round: " + "; ".join(loads) +
        ". Results/s: recompute results the widget applied per second of drag (the cables' own "
        "workspace or a complete list). chromedriver delivers the moves more slowly than "
        "asked (the mouse moves/s column), so the updates are bounded by it as much as by the kernel.\n\n"
        + table(["recompute", "updates/s", "ratio", "spread updates/s", "mouse moves/s", "results/s",
                 "median latency ms", "p95 latency ms", "isolated move latency ms", "server CPU (cores)"], rows)
    )
    write_section("notebook" if args.level == "paper-fig7" else f"notebook-{args.level}", body)


def _row(recompute: str, runs: list[dict[str, float]]) -> list[object]:
    ups = [r["updates"] for r in runs]

    def med(key: str) -> float:
        return statistics.median(r[key] for r in runs)

    return [recompute, med("updates"), f"{min(ups):.1f} .. {max(ups):.1f}", med("moves"), med("results"),
            med("lat"), med("p95"), med("isolated"), med("cpu")]


if __name__ == "__main__":
    main()
