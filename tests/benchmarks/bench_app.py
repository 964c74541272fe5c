"""Frame rate of the headless app while an obstacle is dragged in paper-fig7 (DESIGN §5).

Obstacle ``a`` is dragged in a loop up over ``b``, right across the rays of ``b`` and ``g`` and
back, one mouse move per frame, through the app's own event handling.  Measured: frames per
second (uncapped, and capped at 60 like the window), workspace-list updates per second (a
recompute result arriving, §III-H), and the recompute time, for each place the recompute can
run: a worker process (the app's default), a worker thread (shares the interpreter lock with
the drawing), or synchronously inside the frame.

Run: ``python -m tests.benchmarks.bench_app``; ``--cluttered`` instead measures the level
``cluttered-20`` (issue 12) in fresh processes: time to the first frame, to the full workspace
list, and, while an obstacle is dragged, how often the cables' own workspace is updated.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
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


def cluttered_child(seconds: float = 4.0) -> None:
    """One fresh process: open cluttered-20, wait for the full list, then drag ``o19`` to and fro."""
    import math

    c0, w0 = time.process_time(), time.perf_counter()
    app = App(load_level("cluttered-20"), headless=True, recompute="process", physics=False)
    app.frame([])
    first = {"first_wall": time.perf_counter() - w0, "first_cpu": time.process_time() - c0}
    while app.model.pending:
        app.frame([])
        app.pace()
    first["complete_wall"] = time.perf_counter() - w0
    rep = app.model.env.obstacle("o19").rep
    app.frame([_mouse(app, "mouse_down", tuple(round(v) for v in app.view.to_screen(rep)))])
    shown, versions, frames = app.model.shown, 0, 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        x = rep[0] + 12 * math.sin(2 * math.pi * (time.perf_counter() - t0) / 2.0)
        app.frame([_mouse(app, "mouse_move", tuple(round(v) for v in app.view.to_screen((x, rep[1]))))])
        frames += 1
        if app.model.shown != shown:
            shown, versions = app.model.shown, versions + 1
        app.pace()
    wall = time.perf_counter() - t0
    app.close()
    print(json.dumps({**first, "fps": frames / wall, "own_updates": versions / wall}), flush=True)


def cluttered(runs: int = 3) -> None:
    results = []
    for _ in range(runs):
        out = subprocess.run([sys.executable, "-m", "tests.benchmarks.bench_app", "--cluttered-child"],
                             capture_output=True, text=True, timeout=300).stdout
        results.append(json.loads(out.strip().splitlines()[-1]))
        print(results[-1], flush=True)
    keys = [("first_wall", "first frame s (wall)"), ("first_cpu", "first frame s (CPU)"),
            ("complete_wall", "full list s (wall)"), ("fps", "FPS while dragging (cap 60)"),
            ("own_updates", "cables' workspace updates/s while dragging")]
    rows = [[label, round(statistics.median(r[k] for r in results), 3),
             f"{min(r[k] for r in results):.3g}-{max(r[k] for r in results):.3g}"] for k, label in keys]
    body = (
        "## cluttered-20 in the app (issue 12)\n\n"
        "Command: `python -m tests.benchmarks.bench_app --cluttered` (" + machine() + ", 2 shared cores). "
        f"Headless app, recompute in the streaming worker process, {runs} fresh processes (medians, "
        "min-max spread). First frame: from constructing the app (level loaded) to the first drawn frame, "
        "which holds the cables' own workspace; full list: until all valid workspaces have streamed in. "
        "Then obstacle o19 is dragged to and fro (one mouse move a frame, 60 FPS cap) for 4 s; an update "
        "is a new scene version's result shown. Goals: first frame <= 1 s, 60 FPS, >= 10 updates/s. "
        "Load average while measuring: " + _load() + "\n\n"
        + table(["measure", "median", "spread"], rows)
    )
    write_section("app-cluttered", body)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--cluttered", action="store_true", help="cluttered-20 in fresh processes")
    parser.add_argument("--cluttered-child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.cluttered_child:
        cluttered_child()
        return
    if args.cluttered:
        cluttered()
        return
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
