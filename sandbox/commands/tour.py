"""``cablebot tour``: the shortest multi-task tour inside a workspace, with cable samples (§V, §VI)."""

from __future__ import annotations

import argparse
from typing import Any

from cablebot.core import DEFAULT_DT, DEFAULT_SPEED, TourPlan, describe_rerig, limit_hint, plan_tour, require_limit

from ..progress import count, wrote
from ._budget import add_budget_args, enumerate_level
from ._common import UsageError, add_level_arg, bounded_number, open_level, output_with, point_arg, print_json, rounded


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "tour",
        help="shortest tour through the level's tasks inside a workspace, with cable lengths",
        description="The robot starts at the level's robot position, visits every task point and "
        "returns (or goes to --goal), staying inside one workspace (task-indicator augmented "
        "graph, §VI).  Along the tour each cable's shortest path, length and velocity are "
        "sampled in time (§V-B).  The tour keeps the cables' classes: it runs in the workspace "
        "the level's cables define (a level without cables: the largest holding the robot and "
        "every task); --workspace K tours elsewhere and lists the cables that must be re-rigged.",
    )
    add_level_arg(p)
    p.add_argument("--workspace", type=int, metavar="K",
                   help="tour in workspace #K of `cablebot workspaces LEVEL` (counts from 1) and "
                   "list the cables that change class (default: the cables' own workspace)")
    p.add_argument("--goal", type=point_arg, metavar="X,Y", help="end here instead of returning")
    p.add_argument("--speed", type=float, default=DEFAULT_SPEED, metavar="V",
                   help=f"robot speed in level units per second (default {DEFAULT_SPEED:g})")
    p.add_argument("--dt", type=float, default=DEFAULT_DT, metavar="S",
                   help=f"time between cable samples in seconds (default {DEFAULT_DT:g})")
    p.add_argument("--limit", type=bounded_number(1e-9, 1e12), metavar="L",
                   help="workspace length limit (default: the level's)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--gif", metavar="FILE", type=output_with(".gif"), help="also write the tour as an animated GIF")
    add_budget_args(p)
    p.add_argument("--csv", metavar="FILE", type=output_with(".csv"),
                   help="write one row per sample: time, robot point, each cable's length, speed and tension")
    from ._loads import add_load_args

    add_load_args(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if not args.speed > 0:
        raise UsageError(f"--speed must be positive, got {args.speed:g}")
    if not args.dt > 0:
        raise UsageError(f"--dt must be positive, got {args.dt:g}")
    level = open_level(args)
    # the workspaces on the budget (a partial list when it stops, said on stderr); the tour
    # search itself is bounded by cablebot.core.tour.MAX_TASKS
    run = enumerate_level(level, args.limit, args, "tour")
    boundaries = run.workspaces
    if not boundaries and (args.workspace is not None or not level.cables):
        if not run.complete:
            raise UsageError("no valid workspace found before the budget ran out (--budget / --memory to change)")
        lim = require_limit(level, args.limit)
        raise UsageError(f"no valid workspace within L = {lim:g}: {limit_hint(level.environment, level.anchors)}")
    index = workspace_index(args.workspace, len(boundaries))
    plan = plan_tour(level, workspace=index, goal=args.goal, speed=args.speed,
                     dt=args.dt, boundaries=boundaries)
    if args.gif:
        _write_gif(level, plan, args.gif)
    from . import _loads

    holds = _loads.tour_holds(level, plan.samples, args)
    if args.csv:
        wrote(_loads.write_tour_csv(plan.samples, holds, args.csv))
    found = _loads.stretches(plan.samples, holds, _loads.task_visits(plan.samples, plan.order, level.tasks))
    if args.json:
        print_json({**plan_json(plan, holds), "not_held": found})
    else:
        _print_table(plan, bool(level.cables))
        print("\n".join(map(_loads.stretch_line, found)) or "statics   held along the whole tour, no cables cross")
    return 0


def workspace_index(k: int | None, n: int) -> int | None:
    """The 0-based index of ``--workspace K`` (which counts from 1, like the tables)."""
    if k is None:
        return None
    if k < 1:
        raise UsageError(f"--workspace {k}: workspaces are numbered #1 .. #{n} (counts from 1)")
    if k > n:
        raise UsageError(f"--workspace {k}: the level has {n} valid workspaces (#1 .. #{n})")
    return k - 1


def _write_gif(level: Any, plan: TourPlan, path: str) -> None:
    try:
        from cablebot.sandbox.render.gif import write_tour_gif
    except ImportError as exc:
        raise UsageError(f"GIF export is unavailable ({exc})") from None
    wrote(write_tour_gif(level, plan, path))


def plan_json(plan: TourPlan, holds: list[Any] | None = None) -> dict[str, Any]:
    """The ``--json`` document (issue 5's schema; with ``holds``, each sample's statics and each
    cable's tension and wraps, issue 25); indices in JSON count from 0 (README).

    ``workspace`` is null when the cables' own workspace is not in the list within the limit;
    ``rerig`` lists ``{"cable": i, "from": word, "to": word}`` with ``i`` indexing ``cables``.
    """
    return {
        "workspace": plan.workspace,
        "rerig": [r.to_json() for r in plan.rerig],
        "order": list(plan.order),
        "length": float(plan.length),
        "expanded": plan.expanded,
        "path": rounded(plan.path),
        "samples": [_sample_json(s, None if holds is None else holds[k]) for k, s in enumerate(plan.samples)],
    }


def _sample_json(s: Any, h: Any) -> dict[str, Any]:
    out: dict[str, Any] = {
        "t": round(float(s.t), 9),  # k * dt, written without its rounding noise (0.30000000000000004)
        "robot": rounded([s.robot])[0],
        "cables": [{"length": float(c.length), "velocity": float(c.velocity), "word": str(c.word),
                    "points": rounded(c.points)} for c in s.cables],
    }
    if h is not None:
        doc = h.as_json()
        out.update(held=doc["feasible"], capacity_margin=doc["capacity_margin"], crossings=doc["crossings"],
                   reason=doc["reason"])
        for c, hc, tension in zip(out["cables"], doc["cables"], h.tensions or [None] * len(h.cables)):
            c.update(tension=tension, wraps=hc["wraps"], wrap_angle=hc["wrap_angle"])
    return out


def _print_table(plan: TourPlan, cables: bool) -> None:
    b = plan.boundary
    area = getattr(b, "area", None)
    name = "the cables' own (not listed within L)" if plan.workspace is None else f"#{plan.workspace + 1}"
    print(f"workspace {name}" + (f" (area {area:g})" if area is not None else ""))
    print(f"order     {' '.join(f't{i + 1}' for i in plan.order) or '(no tasks)'}")
    if cables:
        print(f"re-rig    {describe_rerig(plan.rerig)}")
    print(f"length    {plan.length:.2f}   ({plan.expanded} search states)")
    duration = plan.samples[-1].t if plan.samples else 0.0
    print(f"duration  {duration:.2f} s, {count(len(plan.samples), 'sample')}")
    print("path      " + " ".join(f"({x:g},{y:g})" for x, y in plan.path))
    if plan.samples:
        widths = [max(len(str(c.anchor)), 8) for c in plan.samples[0].cables]
        head = "  ".join(f"{'b' + str(c.anchor + 1):>{w}}" for c, w in zip(plan.samples[0].cables, widths, strict=True))
        print(f"\n{'t':>7}  {'robot':>16}  {head}")
        step = max(1, len(plan.samples) // 10)
        for s in [*plan.samples[:-1:step][:10], plan.samples[-1]]:
            cells = "  ".join(f"{c.length:>{w}.2f}" for c, w in zip(s.cables, widths, strict=True))
            print(f"{s.t:>7.2f}  {f'({s.robot[0]:.1f},{s.robot[1]:.1f})':>16}  {cells}")
