"""Frame rate of the headless app while an obstacle is dragged in paper-fig7 (DESIGN §5).

Obstacle ``a`` is dragged in a loop up over ``b``, right across the rays of ``b`` and ``g`` and
back, one mouse move per frame, through the app's own event handling.  Measured: frames per
second (uncapped, and capped at 60 like the window), workspace-list updates per second (a
recompute result arriving, §III-H), and the recompute time, for each place the recompute can
run: a worker process (the app's default), a worker thread (shares the interpreter lock with
the drawing), or synchronously inside the frame.

Run: ``python -m tests.benchmarks.bench_app``
"""

from __future__ import annotations

import os
import statistics
import time

os.environ["SDL_VIDEODRIVER"] = "dummy"

from cablebot.core.level import load_level  # noqa: E402
from cablebot.sandbox.app import App  # noqa: E402
from cablebot.sandbox.app_script import _mouse  # noqa: E402

from ._results import machine, note, table, write_section  # noqa: E402

PATH = [(35.0, 125.0), (35.0, 170.0), (150.0, 170.0), (35.0, 170.0)]
SPEED = 90.0  # world units a second: a brisk drag


def _positions(frames: int, fps: float) -> list[tuple[float, float]]:
    """The rep's target at each frame, walking the loop at ``SPEED``."""
    import math

    legs = list(zip(PATH[1:], PATH[2:] + PATH[1:2]))
    pts = [PATH[0], PATH[1]]
    while len(pts) < frames:
        for a, b in legs:
            n = max(1, round(math.dist(a, b) / (SPEED / fps)))
            pts += [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n) for k in range(1, n + 1)]
    return pts[:frames]


def run(mode: str, cap: bool, seconds: float = 4.0) -> dict[str, float]:
    app = App(load_level("paper-fig7"), headless=True, recompute=mode, physics=False)
    if mode == "process":  # let the worker start and import before timing
        app.model.move_obstacle("a", 0, 0.5)
        app.model.settle()
    pts = _positions(int(seconds * 60), 60.0)
    app.frame([_mouse(app, "mouse_down", tuple(round(v) for v in app.view.to_screen(pts[0])))])
    updates0, frame_times, recompute = app.model.updates, [], []
    t0 = time.perf_counter()
    for p in pts[1:]:
        t = time.perf_counter()
        before = app.model.updates
        app.frame([_mouse(app, "mouse_move", tuple(round(v) for v in app.view.to_screen(p)))])
        if app.model.updates != before and app.model.seconds is not None:
            recompute.append(app.model.seconds)
        frame_times.append(time.perf_counter() - t)
        if cap:
            app.pace()
        if time.perf_counter() - t0 > seconds:
            break
    wall = time.perf_counter() - t0
    frames = len(frame_times)
    updates = app.model.updates - updates0
    words = [str(w) for w in app.model.words()]
    app.close()
    return {"fps": frames / wall, "updates": updates / wall, "frame_ms": 1000 * statistics.median(frame_times),
            "p95_ms": 1000 * sorted(frame_times)[int(0.95 * (frames - 1))],
            "recompute_ms": 1000 * statistics.median(recompute) if recompute else float("nan"),
            "frames": frames, "words": " | ".join(words)}


def _load() -> str:
    try:
        return ", ".join(f"{v:.1f}" for v in os.getloadavg())
    except OSError:
        return "n/a"


def main() -> None:
    rows = []
    for mode in ("process", "thread", "sync"):
        for cap in (True, False):
            r = run(mode, cap)
            rows.append([mode, "60" if cap else "none", r["fps"], r["updates"],
                         r["frame_ms"], r["p95_ms"], r["recompute_ms"], r["frames"]])
            note([*rows[-1], r["words"]])
    body = (
        "Command: `python -m tests.benchmarks.bench_app` (" + machine() + ", 2 shared cores)\n\n"
        "Headless app, paper-fig7, obstacle `a` dragged in a loop across the rays of `b` and `g` "
        "(one mouse move a frame, 90 units/s). Goal: 60 FPS with the workspace list updating "
        ">= 20 times a second. Load average while measuring: " + _load() + "\n\n"
        + table(["recompute", "fps cap", "FPS", "workspace updates/s", "median frame ms", "p95 frame ms",
                 "median recompute ms", "frames"], rows)
    )
    write_section("app", body)


if __name__ == "__main__":
    main()
