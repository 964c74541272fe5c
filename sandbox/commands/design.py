"""``cablebot design``: where to put the winches (the paper's future work, §VII), swept in parallel.

Candidates are independent, so they go through a :class:`concurrent.futures.Executor`: a local
process pool by default, a Dask cluster's executor with ``--scheduler`` (the same results).
"""

from __future__ import annotations

import argparse
import os
import sys
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import ExitStack
from pathlib import Path
from typing import Any

from cablebot.core import (
    OBJECTIVES,
    WALLS,
    DesignProblem,
    DesignResult,
    Evaluation,
    Level,
    Point,
    SearchBudget,
    design_search,
    evaluate,
    require_limit,
    wall_parameter,
)

from ..progress import bars_shown
from ._budget import DEFAULT_SECONDS, MAX_BUDGET, _count, add_budget_args
from ._common import UsageError, add_level_arg, open_level, positive_number, print_json, rounded

CHUNK = 4
"""Candidates per executor task."""


def _seconds(text: str) -> float | None:
    """A duration: seconds, or with a unit (``30s``, ``2m``), at most :data:`MAX_BUDGET`; ``0``: no limit (None)."""
    if text.strip() in ("0", "0s", "0m"):
        return None
    scale = 60 if text.endswith("m") else 1
    try:
        value = positive_number()(text[:-1] if text.endswith(("m", "s")) else text) * scale
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(f"expected a positive duration (30, 30s, 2m), got {text!r}") from None
    if value > MAX_BUDGET:
        raise argparse.ArgumentTypeError(f"a budget of {value:g} s is more than {MAX_BUDGET:g} s: "
                                         "--budget 0 means no time limit")
    return value


_length = positive_number("a length")


def _walls(text: str) -> tuple[str, ...]:
    names = tuple(w.strip() for w in text.split(",") if w.strip())
    bad = [w for w in names if w not in WALLS]
    if bad or not names:
        named = ", ".join(bad) if bad else repr(text)
        raise argparse.ArgumentTypeError(f"unknown wall(s) {named}: use {','.join(WALLS)}")
    return names


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "design",
        help="where to put the winches: the best anchor placements along the walls",
        description="Search anchor placements along the walls (ordered along the boundary; some may "
        "be fixed), each evaluated exactly by the planner: the largest valid workspace up to L "
        "(area, paper section III), the largest covering the tasks (cover-tasks, IV-B), the best "
        "expected area under the level's scenarios (expected-area, IV-C) or the shortest cables of "
        "the largest workspace (cable-length, IV-C-4). A coarse grid first, then local refinement "
        "down to --step; the best K designs. Candidates run in a local process pool, or on a Dask "
        "cluster with --scheduler. A progress bar on stderr (on a terminal).",
    )
    add_level_arg(p)
    p.add_argument("--anchors", type=_count, metavar="N", help="number of winches (default: the level's)")
    p.add_argument("--fixed", nargs="+", default=[], metavar="P",
                   help="winches every design keeps: X,Y on a wall, or cK for the level's anchor K (from 1)")
    p.add_argument("--objective", choices=list(OBJECTIVES), default="area", help="what is optimised [area]")
    p.add_argument("--walls", type=_walls, default=WALLS, metavar="W,W",
                   help=f"walls the free winches may use [{','.join(WALLS)}]")
    p.add_argument("--step", type=_length, metavar="S", help="finest grid step along a wall (default: room/20)")
    p.add_argument("--coarse", type=_length, metavar="C",
                   help="first grid step (default: the finest step*2^k with at most 400 placements)")
    p.add_argument("--limit", type=_length, metavar="L", help="boundary length limit (default: the level's)")
    p.add_argument("--min-area", type=float, default=0.0, metavar="A",
                   help="cable-length: ignore designs whose largest workspace is smaller than A")
    p.add_argument("--budget", type=_seconds, default=DEFAULT_SECONDS, metavar="SECONDS",
                   help="stop after this long (e.g. 30, 30s, 2m) and report the best so far "
                   f"(default {DEFAULT_SECONDS:g}; 0: no limit)")
    add_budget_args(p, seconds=False)  # --memory: each placement's search stops at that resident size
    p.add_argument("--top", type=_count, default=3, metavar="K", help="how many designs to report [3]")
    p.add_argument("--workers", type=_count, metavar="N",
                   help="local worker processes (default: one per core; 1 evaluates in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask scheduler (e.g. tcp://host:8786); needs pip install 'dask[distributed]'")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    from ._loads import add_load_args

    add_load_args(p)  # feasible-area: the load, the winch limits and the friction the cables must hold
    p.set_defaults(run=run)


def _fixed(level: Level, tokens: list[str]) -> tuple[Point, ...]:
    out = []
    for tok in tokens:
        if tok.lower().startswith("c") and tok[1:].isdigit():
            k = int(tok[1:])
            if not 1 <= k <= len(level.anchors):
                raise UsageError(f"--fixed {tok}: the level has anchors c1..c{len(level.anchors)}")
            out.append(level.anchors[k - 1])
            continue
        try:
            x, y = (float(v) for v in tok.split(","))
        except ValueError:
            raise UsageError(f"--fixed {tok}: expected X,Y or cK") from None
        out.append((x, y))
    return tuple(out)


def problem_of(level: Level, args: argparse.Namespace) -> DesignProblem:
    """The :class:`DesignProblem` the options ask for."""
    kwargs: dict[str, Any] = {"objective": args.objective, "walls": args.walls, "fixed": _fixed(level, args.fixed),
                              "min_area": args.min_area}
    if args.objective == "feasible-area":
        from ._loads import check_mu, limits_of

        check_mu(level, args.mu)
        kwargs.update(wrench=limits_of(args), mu=args.mu, mode="hold" if args.hold else "move")
    if args.budget is not None or args.memory:  # one placement never runs past the whole search's budget
        kwargs["placement_budget"] = SearchBudget(args.budget, args.memory or None)
    if args.anchors is not None:
        kwargs["n_anchors"] = args.anchors
    if args.limit is not None:
        kwargs["limit"] = args.limit
    else:
        kwargs["limit"] = require_limit(level)
    return DesignProblem.from_level(level, **kwargs)


def executor_for(args: argparse.Namespace, stack: ExitStack) -> tuple[Executor | None, int, str]:
    """Where candidates run (a Dask client's executor, a local process pool, or here), how many
    workers, and a description."""
    if args.scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise UsageError("--scheduler needs dask.distributed: pip install 'dask[distributed]'") from None
        try:
            client = stack.enter_context(Client(args.scheduler, timeout="10s"))  # type: ignore[no-untyped-call]
        except (OSError, TimeoutError) as exc:
            raise UsageError(f"cannot reach the Dask scheduler {args.scheduler}: {exc}") from None
        workers = len(client.scheduler_info().get("workers", {}))
        return client.get_executor(), max(workers, 1), f"Dask scheduler {args.scheduler} ({workers} workers)"
    n = args.workers or os.cpu_count() or 1
    if n == 1:
        return None, 1, "this process"
    return stack.enter_context(ProcessPoolExecutor(n)), n, f"{n} local processes"


class _Progress:
    """A tqdm bar per stage on stderr with the best value so far (the house rule of
    :mod:`cablebot.sandbox.progress`: only on a terminal, never with ``--quiet``)."""

    def __init__(self, sense: int) -> None:
        self.sense, self.bar, self.total = sense, None, -1  # type: int, Any, int
        self.best: Evaluation | None = None

    def __call__(self, e: Evaluation, done: int, total: int) -> None:
        if self.best is None or e.rank_key(self.sense) < self.best.rank_key(self.sense):
            self.best = e
        if not bars_shown():
            return
        if self.bar is None or done == 1 or total != self.total:
            self.close()
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc="design", unit="candidate", file=sys.stderr, leave=False,
                            dynamic_ncols=True)
            self.total = total
        best = "-" if self.best.value is None else f"{self.best.value:.6g}"
        self.bar.set_postfix_str(f"best {best}", refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def _design_json(e: Evaluation) -> dict[str, Any]:
    b = e.boundary
    return {
        "anchors": rounded(e.anchors),
        "value": None if e.value is None else float(e.value),
        "note": e.note,
        "workspace": None if b is None else {
            "words": [str(w) for w in b.words], "area": float(b.area), "length": float(b.length),
            "boundary": rounded(b.ring),
        },
    }


def as_json(result: DesignResult, current: Evaluation | None, where: str) -> dict[str, Any]:
    p = result.problem
    return {
        "objective": p.objective,
        "sense": "max" if p.sense > 0 else "min",
        "anchors": p.n_anchors,
        "fixed": rounded(p.fixed),
        "walls": list(p.walls),
        "limit": p.limit,
        "complete": result.complete,
        "stopped_placements": sum(e.stopped for e in result.landscape),
        "seconds": round(result.seconds, 3),
        "evaluated": len(result.landscape),
        "executor": where,
        "stages": list(result.stages),
        "best": [_design_json(e) for e in result.best],
        "current": None if current is None else _design_json(current),
        "landscape": [{"anchors": rounded(e.anchors), "value": e.value} for e in result.landscape],
    }


def _current(level: Level, problem: DesignProblem) -> Evaluation | None:
    """The level's own winches scored the same way, when they are a design of this problem."""
    w, h = level.environment.width, level.environment.height
    if len(level.anchors) != problem.n_anchors or not set(problem.fixed) <= set(level.anchors):
        return None
    free = [wall_parameter(a, w, h) for a in level.anchors if a not in problem.fixed]
    return evaluate(problem, free)


def _print_table(result: DesignResult, current: Evaluation | None, where: str) -> None:
    p = result.problem
    what = {"area": "largest workspace", "cover-tasks": "largest workspace covering the tasks",
            "expected-area": "best expected area", "cable-length": "cable length (sum of maxima)",
            "feasible-area": "largest wrench-feasible area"}[p.objective]
    print(f"{p.n_anchors} winches ({len(p.fixed)} fixed) on {', '.join(p.walls)}; objective: {what}, L = {p.limit:g}")
    print(f"{'; '.join(result.stages)}; {len(result.landscape)} evaluated in {result.seconds:.1f} s on {where}"
          + ("" if result.complete else "; budget reached, best so far"))
    stopped = [e for e in result.landscape if e.stopped]
    if stopped:
        print(f"{len(stopped)} placement(s) not scored: their search {stopped[0].note} (--budget / --memory)")
    print(f"{'#':>3}  {'value':>10}  anchors (c1 .. cn)  |  words (path i: anchor i -> i+1)")
    for i, e in enumerate(result.best, 1):
        print(f"{i:>3}  {_value(e):>10}  {_anchors(e)}  |  {_words(e)}")
    if current is not None:
        print(f"the level's own winches: {_value(current)}  {_anchors(current)}")


def _value(e: Evaluation) -> str:
    return "infeasible" if e.value is None else f"{e.value:.1f}"


def _anchors(e: Evaluation) -> str:
    return " ".join(f"({x:g}, {y:g})" for x, y in e.anchors)


def _words(e: Evaluation) -> str:
    if e.boundary is None:
        return e.note
    return " | ".join(str(w) or "(empty)" for w in e.boundary.words)


MAX_POSITIONS = 4000
"""Winch positions along the walls a grid step may give (the finest and the coarse grid)."""


def _check_bounded(args: argparse.Namespace, step: float, perimeter: float) -> None:
    """Refuse grids and pools that would run without bound, naming the limit (issue 11)."""
    for flag, value in (("--step", step), ("--coarse", args.coarse)):
        if value is not None and perimeter / value > MAX_POSITIONS:
            raise UsageError(f"{flag} {value:g} gives {perimeter / value:.3g} winch positions along the walls, "
                             f"more than {MAX_POSITIONS}: use at least {perimeter / MAX_POSITIONS:.3g}")
    most = 4 * (os.cpu_count() or 1)
    if args.workers is not None and args.workers > most:
        raise UsageError(f"--workers {args.workers} is more than {most} (4 per CPU on this machine)")


def run(args: argparse.Namespace) -> int:
    level = open_level(args)
    problem = problem_of(level, args)
    w, h = level.environment.width, level.environment.height
    step = args.step if args.step is not None else max(w, h) / 20
    _check_bounded(args, step, 2 * (w + h))
    progress = _Progress(problem.sense)
    with ExitStack() as stack:
        executor, workers, where = executor_for(args, stack)
        try:
            # a few candidates a task (Dask's per-task overhead is about a millisecond), two tasks a worker
            result = design_search(problem, step=step, coarse=args.coarse, top=args.top, executor=executor,
                                   budget=args.budget, progress=progress, in_flight=2 * workers, chunk=CHUNK)
        finally:
            progress.close()
    current = _current(level, problem)
    if args.json:
        print_json(as_json(result, current, where))
    else:
        _print_table(result, current, where)
    return 0


def strip_shot(path: Path) -> Path:
    """The app while winch c2 of three-winches is dragged up the left wall: its heat strip, complete."""
    import os

    os.environ["SDL_VIDEODRIVER"] = "dummy"
    from cablebot.core import load_level
    from cablebot.sandbox.app.script import run_script
    from cablebot.sandbox.app.window import App

    app = App(load_level("three-winches"), headless=True, recompute="sync")
    try:
        run_script(app, [{"do": "mouse_down", "world": [0, 150]}, {"do": "mouse_move", "world": [0, 170]},
                         {"do": "mouse_move", "world": [0, 185]}, {"do": "wait", "until": "idle"},
                         {"do": "screenshot", "path": str(path)}])
    finally:
        app.close()
    return path
