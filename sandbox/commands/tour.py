"""``cablebot tour``: the shortest multi-task tour inside a workspace, with cable samples (§V, §VI)."""

from __future__ import annotations

import argparse
from typing import Any

from cablebot.core import DEFAULT_DT, DEFAULT_SPEED, TourPlan, plan_tour

from ..progress import count, wrote
from ._common import UsageError, add_level_arg, bounded_number, open_level, output_file, point_arg, print_json, rounded


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "tour",
        help="shortest tour through the level's tasks inside a workspace, with cable lengths",
        description="The robot starts at the level's robot position, visits every task point and "
        "returns (or goes to --goal), staying inside one workspace (task-indicator augmented "
        "graph, §VI).  Along the tour each cable's shortest path, length and velocity are "
        "sampled in time (§V-B).",
    )
    add_level_arg(p)
    p.add_argument("--workspace", type=int, metavar="K",
                   help="workspace #K of `cablebot workspaces LEVEL` (counts from 1; default: "
                   "the largest holding the robot and all tasks)")
    p.add_argument("--goal", type=point_arg, metavar="X,Y", help="end here instead of returning")
    p.add_argument("--speed", type=float, default=DEFAULT_SPEED, metavar="V",
                   help=f"robot speed in level units per second (default {DEFAULT_SPEED:g})")
    p.add_argument("--dt", type=float, default=DEFAULT_DT, metavar="S",
                   help=f"time between cable samples in seconds (default {DEFAULT_DT:g})")
    p.add_argument("--limit", type=bounded_number(1e-9, 1e12), metavar="L",
                   help="workspace length limit (default: the level's)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.add_argument("--gif", metavar="FILE", type=output_file, help="also write the tour as an animated GIF")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if not args.speed > 0:
        raise UsageError(f"--speed must be positive, got {args.speed:g}")
    if not args.dt > 0:
        raise UsageError(f"--dt must be positive, got {args.dt:g}")
    level = open_level(args)
    from cablebot.core import level_workspaces

    boundaries = level_workspaces(level, args.limit)
    index = workspace_index(args.workspace, len(boundaries))
    plan = plan_tour(level, workspace=index, goal=args.goal, speed=args.speed,
                     dt=args.dt, boundaries=boundaries)
    if args.gif:
        _write_gif(level, plan, args.gif)
    if args.json:
        print_json(plan_json(plan))
    else:
        _print_table(plan)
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


def plan_json(plan: TourPlan) -> dict[str, Any]:
    """The ``--json`` document (issue 5's schema); indices in JSON count from 0 (README)."""
    return {
        "workspace": plan.workspace,
        "order": list(plan.order),
        "length": float(plan.length),
        "expanded": plan.expanded,
        "path": rounded(plan.path),
        "samples": [
            {
                "t": float(s.t),
                "robot": rounded([s.robot])[0],
                "cables": [
                    {"length": float(c.length), "velocity": float(c.velocity),
                     "word": str(c.word), "points": rounded(c.points)}
                    for c in s.cables
                ],
            }
            for s in plan.samples
        ],
    }


def _print_table(plan: TourPlan) -> None:
    b = plan.boundary
    area = getattr(b, "area", None)
    print(f"workspace #{plan.workspace + 1}" + (f" (area {area:g})" if area is not None else ""))
    print(f"order     {' '.join(f't{i + 1}' for i in plan.order) or '(no tasks)'}")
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
