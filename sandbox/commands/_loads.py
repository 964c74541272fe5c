"""The load, winch-limit and friction options of ``statics``, ``tour`` and ``design`` (issue 25), and the
tour's statics: per-sample holds, the ``--csv`` rows, the stretches where the load is not held."""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping
from typing import Any

from cablebot.core import HOLD, MOVE, Level, Limits, load_force

from ._common import UsageError, bounded_number, point_arg


def add_load_args(p: argparse.ArgumentParser) -> None:
    """The load, limit and friction options (shared with ``cablebot tour``)."""
    p.add_argument("--mass", type=bounded_number(0, 1e12), default=0.0, metavar="M",
                   help="mass of the robot (its weight is M times --gravity; default 0)")
    p.add_argument("--gravity", type=point_arg, default=(0.0, -9.81), metavar="GX,GY",
                   help="gravity vector in the level's plane (default 0,-9.81: the room stands upright)")
    p.add_argument("--force", type=point_arg, default=(0.0, 0.0), metavar="FX,FY",
                   help="a constant task force on the robot, added to the weight (default 0,0)")
    p.add_argument("--tension-min", type=bounded_number(0, 1e12), default=0.0, metavar="A",
                   help="least winch tension (default 0)")
    p.add_argument("--tension-max", type=bounded_number(0, math.inf), default=math.inf, metavar="B",
                   help="greatest winch tension (default: no limit)")
    p.add_argument("--mu", type=mu_arg, default=0.0, metavar="MU",
                   help="capstan friction on the wrapped corners: one coefficient, or per obstacle as "
                   "a=0.3,b=0.1 (default 0)")
    p.add_argument("--hold", action="store_true",
                   help="the winches only hold still (friction helps); default: they must haul in and "
                   "pay out (friction works against them)")


def mu_arg(text: str) -> float | dict[str, float]:
    """argparse type for ``--mu``: ``0.3`` or ``a=0.3,b=0.1``."""
    try:
        if "=" not in text:
            value = float(text)
            if not (0 <= value < math.inf):
                raise ValueError
            return value
        pairs = [item.split("=") for item in text.split(",")]
        out = {k.strip(): float(v) for k, v in pairs}
        if any(not (0 <= v < math.inf) for v in out.values()):
            raise ValueError
        return out
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a coefficient >= 0 or obstacle=coefficient pairs (a=0.3,b=0.1), got {text!r}") from None


def limits_of(args: argparse.Namespace) -> Limits:
    if args.tension_max < args.tension_min:
        raise UsageError(f"--tension-max {args.tension_max:g} is below --tension-min {args.tension_min:g}")
    force = load_force(args.mass, args.gravity, args.force)
    return Limits(args.tension_min, args.tension_max, force)


def check_mu(level: Level, mu: float | Mapping[str, float]) -> None:
    if isinstance(mu, Mapping):
        unknown = sorted(set(mu) - set(level.environment.ids))
        if unknown:
            raise UsageError(f"--mu names no obstacle of the level: {', '.join(unknown)} "
                             f"(obstacles: {', '.join(level.environment.ids)})")


# ---------------------------------------------------------------- the tour's statics (cablebot tour)
def tour_holds(level: Level, samples: Any, args: argparse.Namespace) -> list[Any]:
    """``statics.hold`` at every tour sample with the load options of ``args``."""
    from cablebot.core import hold

    limits = limits_of(args)
    check_mu(level, args.mu)
    mode = HOLD if args.hold else MOVE
    return [hold(level.environment, s.robot, s.cables, limits, args.mu, mode) for s in samples]


def write_tour_csv(samples: Any, holds: list[Any], path: str) -> str:
    """One row per sample: time, robot point, each cable's length, speed (d length / dt) and tension."""
    import csv

    n = len(samples[0].cables) if samples else 0
    head = ["t", "x", "y"] + [f"b{i + 1}_{q}" for i in range(n) for q in ("length", "speed", "tension")]
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow([*head, "held", "capacity_margin", "crossings"])
        for s, h in zip(samples, holds):
            cells: list[Any] = [repr(s.t), repr(s.robot[0]), repr(s.robot[1])]
            for c, hc in zip(s.cables, h.cables):
                cells += [repr(c.length), repr(c.length_rate), "" if hc.tension is None else repr(hc.tension)]
            cells += [int(h.feasible), repr(h.capacity_margin),
                      " ".join(f"b{i + 1}-b{j + 1}" for i, j in h.crossings)]
            out.writerow(cells)
    return path


def not_held(samples: Any, holds: list[Any]) -> list[str]:
    """The stretches of the tour where the load is not held (or cables cross): where and why."""
    lines: list[str] = []
    k = 0
    while k < len(holds):
        bad = not holds[k].feasible
        cross = holds[k].crossings
        if not bad and not cross:
            k += 1
            continue
        j = k
        while j + 1 < len(holds) and (not holds[j + 1].feasible) == bad and holds[j + 1].crossings == cross:
            j += 1
        a, b = samples[k], samples[j]
        where = f"t {a.t:.2f}-{b.t:.2f} s, ({a.robot[0]:.1f},{a.robot[1]:.1f}) -> ({b.robot[0]:.1f},{b.robot[1]:.1f})"
        worst = min(holds[k:j + 1], key=lambda h: h.capacity_margin)
        why = [f"{worst.reason} (worst, at ({worst.point[0]:.1f},{worst.point[1]:.1f}))"] if bad else []
        why += [f"cables {' '.join(f'b{i + 1}-b{j_ + 1}' for i, j_ in cross)} cross"] if cross else []
        lines.append(f"{'not held' if bad else 'held'} {where}: {'; '.join(why)}")
        k = j + 1
    return lines
