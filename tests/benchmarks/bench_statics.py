"""The wrench-feasible map of paper-fig7's cables' workspace (issue 25: <= 1 s CPU at a 2-unit resolution).

Run: ``python -m tests.benchmarks.bench_statics`` (``cablebot bench statics``).  Each row is a fresh
process (median and spread of 3 CPU and wall times); the map's own work only (the workspace and its
cable tracker are built before the clock starts, as the window's worker keeps them).  Rows: the
refinement levels at 2 units, with friction, and a uniform 0.5-unit grid as the reference for the
area's error; then the same poses one by one through ``cables_at`` + ``statics.hold`` (the pointwise
path the command uses at ``--at``), per pose, against the vectorised field.  Writes the ``statics``
section of RESULTS.md.
"""

from __future__ import annotations

import json
import sys

from tests.benchmarks._fresh_process import run_fresh, summary
from tests.benchmarks._results import load_average, machine, table, write_section

LOAD = dict(t_min=1.0, t_max=100.0, mass=10.0)
CASES = {
    "2 units, no refinement": dict(step=2.0, levels=0, mu=0.0),
    "2 units, refined 1x": dict(step=2.0, levels=1, mu=0.0),
    "2 units, refined 2x (default)": dict(step=2.0, levels=2, mu=0.0),
    "2 units, refined 2x, mu 0.3": dict(step=2.0, levels=2, mu=0.3),
    "0.5 units uniform (reference)": dict(step=0.5, levels=0, mu=0.0),
}
POSES = 400


def _workspace():  # type: ignore[no-untyped-def]
    from cablebot.core import WorkspaceMotion, boundary_from_cables, load_level
    from cablebot.core.wrench import Limits, load_force

    lv = load_level("paper-fig7")
    ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    ws.tracker  # noqa: B018  (built before the clock, as the worker keeps it)
    limits = Limits(LOAD["t_min"], LOAD["t_max"], load_force(LOAD["mass"], (0.0, -9.81)))
    return lv, ws, limits


def window_child() -> dict[str, object]:
    """Milliseconds of CPU per window frame (800 x 800, paper-fig7): the wrench layer off and on with
    the backdrop kept, and with the backdrop drawn again every frame (a new map or workspace)."""
    import os
    import time

    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from cablebot.core import load_level
    from cablebot.sandbox.app.window import App
    from cablebot.sandbox.render.backdrop import Backdrop

    app = App(load_level("paper-fig7"), headless=True, size=(800, 800), recompute="sync", physics=False)
    app.frame([])

    def per_frame(fresh: bool, n: int = 40) -> float:
        c0 = time.process_time()
        for _ in range(n):
            if fresh:
                app.backdrop = Backdrop()
            app.draw()
        return (time.process_time() - c0) / n * 1000

    out = {"off kept": per_frame(False), "off redrawn": per_frame(True)}
    app.controller.toggle_wrench()
    app.frame([])
    c0 = time.process_time()
    app.controller.wrench.wait()
    out["map (worker thread) s"] = time.process_time() - c0
    app.frame([])
    heat = app.controller.scene().heat
    out["polygons"] = sum(len(rings) for _, rings in heat.fills) if heat is not None else 0
    out.update({"on kept": per_frame(False), "on redrawn": per_frame(True)})
    from cablebot.core.wrench import Limits, load_force

    app.controller.set_load(Limits(LOAD["t_min"], LOAD["t_max"], load_force(LOAD["mass"], (0.0, -9.81))), 0.3)
    heat = app.controller.wrench.settle(app.controller.model, True)
    out["load polygons"] = sum(len(rings) for _, rings in heat.fills) if heat is not None else 0
    app.frame([])
    out.update({"load kept": per_frame(False), "load redrawn": per_frame(True)})
    app.close()
    return out


def child(case: str) -> dict[str, object]:
    import time

    import numpy as np

    if case == "window":
        return window_child()

    from cablebot.core.feasible import MarginField, wrench_feasible_map
    from cablebot.core.statics import hold

    lv, ws, limits = _workspace()
    if case.startswith("pointwise") or case.startswith("vectorised"):
        m = wrench_feasible_map(ws, limits, step=2.0, levels=0)
        pts = np.array([leaf.point for leaf in m.leaves])[:: max(1, len(m.leaves) // POSES)][:POSES]
        c0, w0 = time.process_time(), time.perf_counter()
        if case.startswith("pointwise"):
            ok = [hold(lv.environment, tuple(p), ws.cables_at(tuple(p), fast=True), limits).feasible for p in pts]
        else:
            ok = MarginField(ws, limits).margins(pts)[1].tolist()
        return {"cpu": time.process_time() - c0, "wall": time.perf_counter() - w0, "poses": len(pts),
                "feasible": int(sum(ok))}
    spec = CASES[case]
    c0, w0 = time.process_time(), time.perf_counter()
    m = wrench_feasible_map(ws, limits, spec["mu"], step=spec["step"], levels=int(spec["levels"]))
    return {"cpu": time.process_time() - c0, "wall": time.perf_counter() - w0, "samples": m.samples,
            "area": m.area, "feasible_area": m.feasible_area, "error": m.error}


def _fmt(runs: list[dict[str, object]], key: str, scale: float = 1.0, digits: int = 3) -> str:
    med, lo, hi = summary(runs, key)
    return f"{med * scale:.{digits}f} ({lo * scale:.{digits}f}-{hi * scale:.{digits}f})"


def main() -> None:
    rows, ref = [], None
    results = {case: run_fresh("tests.benchmarks.bench_statics", ["--child", case], 3) for case in CASES}
    ref = results["0.5 units uniform (reference)"][0]["feasible_area"]
    for case, runs in results.items():
        r = runs[0]
        off = "-" if CASES[case]["mu"] else f"{abs(r['feasible_area'] - ref):,.1f}"  # the reference has mu 0
        rows.append([case, r["samples"], _fmt(runs, "cpu"), _fmt(runs, "wall"), f"{r['feasible_area']:,.1f}",
                     f"{r['error']:,.1f}", off])
    per = {k: run_fresh("tests.benchmarks.bench_statics", ["--child", k], 3) for k in ("pointwise", "vectorised")}
    n = per["pointwise"][0]["poses"]
    pw, vec = summary(per["pointwise"], "cpu")[0], summary(per["vectorised"], "cpu")[0]
    prow = [[k, n, _fmt(v, "cpu", 1e6 / n, 1), _fmt(v, "wall", 1e6 / n, 1), v[0]["feasible"]] for k, v in per.items()]
    body = ("## Statics: the wrench-feasible map (`python -m tests.benchmarks.bench_statics`)\n\n"
            f"{machine()}; load average {load_average()}. paper-fig7's cables' workspace (area 16,200), "
            f"mass {LOAD['mass']:g} under gravity 9.81, winch tensions in [{LOAD['t_min']:g}, {LOAD['t_max']:g}]. "
            "Fresh process per run, median (min-max) of 3, seconds; the workspace and its cable tracker are "
            "built before the clock. `error` is the bound the map reports (area of the finest cells on the "
            "feasible part's edge); `off` is the distance to the 0.5-unit uniform grid's area.\n\n"
            + table(["map", "samples", "CPU s", "wall s", "feasible area", "error bound", "off"], rows)
            + f"\n\nPer pose, the same {n} poses (cell samples of the 2-unit map): microseconds, median (min-max) "
            f"of 3 fresh processes; pointwise / vectorised CPU = {pw / vec:.0f}.\n\n"
            + table(["path", "poses", "CPU us/pose", "wall us/pose", "feasible"], prow))
    win = run_fresh("tests.benchmarks.bench_statics", ["--child", "window"], 3)
    keys = ["off kept", "on kept", "off redrawn", "on redrawn", "load kept", "load redrawn"]
    body += ("\n\nThe window (800 x 800, paper-fig7), CPU milliseconds per frame, median (min-max) of 3 fresh "
             "processes; `kept`: the backdrop (workspaces and heat map) copied from the last frame, `redrawn`: "
             "drawn again, as on the frame after a new map or another workspace. The map itself is made on "
             f"the worker thread ({_fmt(win, 'map (worker thread) s', 1.0, 2)} s CPU) and drawn as "
             f"{win[0]['polygons']} polygons (whole cells of one colour merged into rectangles, "
             "`sandbox/render/heat.py`); `load`: the map of the table's load with mu 0.3 "
             f"(`Controller.set_load`, {win[0]['load polygons']} polygons). Frame budget at 60 FPS: 16.7 ms.\n\n"
             + table(["wrench layer", *keys], [["ms per frame", *[_fmt(win, k, 1.0, 1) for k in keys]]]))
    write_section("statics", body)


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--child":
        print(json.dumps(child(sys.argv[2])))
    else:
        main()
