"""The load, winch-limit and friction options of ``statics``, ``tour`` and ``design`` (issue 25), and the
tour's statics: per-sample holds, the ``--csv`` rows, the stretches where the load is not held."""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping
from typing import Any

from cablebot.core import HOLD, MAX_MU, MOVE, Level, Limits, load_force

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
    p.add_argument("--mu", type=mu_arg, default=None, metavar="MU",
                   help="capstan friction on the wrapped corners: one coefficient, or per obstacle as "
                   "a=0.3,b=0.1 (default: the level's \"mu\", else 0)")
    p.add_argument("--hold", action="store_true",
                   help="the winches only hold still (friction helps); default: they must haul in and "
                   "pay out (friction works against them)")


def mu_arg(text: str) -> float | dict[str, float]:
    """argparse type for ``--mu``: ``0.3`` or ``a=0.3,b=0.1``."""
    try:
        if "=" not in text:
            value = float(text)
            if not (0 <= value <= MAX_MU):
                raise ValueError
            return value
        pairs = [item.split("=") for item in text.split(",")]
        out = {k.strip(): float(v) for k, v in pairs}
        if any(not (0 <= v <= MAX_MU) for v in out.values()):
            raise ValueError
        return out
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a coefficient in [0, {MAX_MU:g}] or obstacle=coefficient pairs (a=0.3,b=0.1), "
            f"got {text!r}") from None


def limits_of(args: argparse.Namespace) -> Limits:
    if args.tension_max < args.tension_min:
        raise UsageError(f"--tension-max {args.tension_max:g} is below --tension-min {args.tension_min:g}")
    force = load_force(args.mass, args.gravity, args.force)
    return Limits(args.tension_min, args.tension_max, force)


def loaded(args: argparse.Namespace) -> bool:
    """Did the command line name a load, winch limits or friction (then there is a map to make)?"""
    return bool(args.mass or any(args.force) or args.tension_min or args.tension_max != math.inf or args.mu)


def load_of(args: argparse.Namespace) -> tuple[Limits, Any, str] | None:
    """The command line's load as ``(Limits, mu, mode)`` for the statics arrows of a picture (the
    tensions that hold it, as ``cablebot statics`` finds them), or None when it names none."""
    return (limits_of(args), args.mu, HOLD if args.hold else MOVE) if loaded(args) else None


def map_limits(args: argparse.Namespace) -> Limits:
    """The limits a heat map of the capacity margin uses: the command line's when it names a load,
    limits or friction, else the window's (:data:`~cablebot.sandbox.controller.wrench.DEFAULT_LIMITS`:
    no load, winch tensions in [0, 1]).  With no upper limit every margin is infinite and the map
    one flat colour, so ``statics --map``, ``render`` and the window all map the same thing."""
    from cablebot.sandbox.controller.wrench import DEFAULT_LIMITS

    return limits_of(args) if loaded(args) else DEFAULT_LIMITS


def limits_text(limits: Limits, mu: Any, mode: str) -> str:
    """The load, the winch limits, the friction and the winches' task, in words (the window's too)."""
    from cablebot.sandbox.controller.wrench import load_text

    return load_text(limits, mu, mode)


def area_line(name: str, fmap: Any) -> str:
    """``workspace #1: area 23,833; wrench-feasible 17,210 (72 %) +- 120`` (issue 25)."""
    return (f"{name}: area {fmap.area:,.0f}; wrench-feasible {fmap.feasible_area:,.0f} ({100 * fmap.fraction:.0f} %)"
            f" +- {fmap.error:,.0f}")


def sampling_text(fmap: Any, *, samples: bool = True) -> str:
    """How the map was made and what its error bound means (``core.feasible``); ``samples``: with the
    number of poses evaluated."""
    from ..progress import count

    taken = f", {count(fmap.samples, 'sample')}" if samples else ""
    return (f"{fmap.step:g}-unit cells refined {fmap.levels} times along the edge of the feasible part{taken}; "
            "the error bound is the area of the finest cells on that edge")


def map_json(fmap: Any) -> dict[str, Any]:
    """The map's figures in JSON: areas, error bound, fraction, cell size, refinements, samples."""
    return {"area": fmap.area, "feasible_area": fmap.feasible_area, "error": fmap.error, "fraction": fmap.fraction,
            "step": fmap.step, "levels": fmap.levels, "samples": fmap.samples}


def limits_json(limits: Limits, mu: float | Mapping[str, float]) -> dict[str, Any]:
    """The winch limits and the friction a map was made with (``null`` for no upper limit)."""
    def finite(v: Any) -> Any:
        return [finite(x) for x in v] if isinstance(v, tuple) else (None if math.isinf(v) else float(v))

    return {"tension_min": finite(limits.t_min), "tension_max": finite(limits.t_max),
            "mu": dict(mu) if isinstance(mu, Mapping) else float(mu)}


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
            # times are k * dt: 3 * 0.1 prints 0.30000000000000004, so the clock is written to 1e-9 s
            cells: list[Any] = [repr(round(s.t, 9)), repr(s.robot[0]), repr(s.robot[1])]
            for c, hc in zip(s.cables, h.cables):
                cells += [repr(c.length), repr(c.length_rate), "" if hc.tension is None else repr(hc.tension)]
            cells += [int(h.feasible), repr(h.capacity_margin),
                      " ".join(f"b{i + 1}-b{j + 1}" for i, j in h.crossings)]
            out.writerow(cells)
    return path


def task_visits(samples: Any, order: Any, tasks: Any) -> list[tuple[float, int]]:
    """``(time, task index)`` of each task's first visit, in the tour's order: the sample nearest the task
    after the previous visit (the tour passes through every task point)."""
    out: list[tuple[float, int]] = []
    start = 0
    for k in order:
        if not 0 <= k < len(tasks) or start >= len(samples):
            continue
        best = min(range(start, len(samples)), key=lambda j: math.dist(samples[j].robot, tasks[k]))
        out.append((float(samples[best].t), int(k)))
        start = best
    return out


def _leg(t: float, visits: list[tuple[float, int]]) -> str:
    """The leg of the tour at time ``t``: ``start -> t1``, ``t1 -> t2``, ..., ``t3 -> end``."""
    before = [k for tv, k in visits if tv <= t + 1e-9]
    after = [k for tv, k in visits if tv > t + 1e-9]
    a = f"t{before[-1] + 1}" if before else "start"
    b = f"t{after[0] + 1}" if after else "end"
    return f"{a} -> {b}"


def stretches(samples: Any, holds: list[Any], visits: list[tuple[float, int]]) -> list[dict[str, Any]]:
    """The stretches of the tour where the load is not held or cables cross: when, on which legs (between
    which tasks), from where to where, why, and the worst point (the least capacity margin)."""
    out: list[dict[str, Any]] = []
    k = 0
    while k < len(holds):
        bad, cross = not holds[k].feasible, holds[k].crossings
        if not bad and not cross:
            k += 1
            continue
        j = k
        while j + 1 < len(holds) and (not holds[j + 1].feasible) == bad and holds[j + 1].crossings == cross:
            j += 1
        worst = min(holds[k:j + 1], key=lambda h: h.capacity_margin)
        legs = list(dict.fromkeys(_leg(float(s.t), visits) for s in samples[k:j + 1]))
        out.append({"held": not bad, "t": [float(samples[k].t), float(samples[j].t)], "legs": legs,
                    "from": list(samples[k].robot), "to": list(samples[j].robot),
                    "reason": worst.reason if bad else None, "worst": list(worst.point) if bad else None,
                    "crossings": [list(p) for p in cross]})
        k = j + 1
    return out


def stretch_line(d: dict[str, Any]) -> str:
    """One stretch in words: ``not held t 2.90-4.10 s on leg t1 -> t2, (x,y) -> (x,y): why (worst, at ...)``."""
    (a, b), (p, q) = d["t"], (d["from"], d["to"])
    legs = d["legs"]
    on = f"on leg {legs[0]}" if len(legs) == 1 else f"on legs {', '.join(legs)}"
    where = f"t {a:.2f}-{b:.2f} s {on}, ({p[0]:.1f},{p[1]:.1f}) -> ({q[0]:.1f},{q[1]:.1f})"
    why = [] if d["held"] else [f"{d['reason']} (worst, at ({d['worst'][0]:.1f},{d['worst'][1]:.1f}))"]
    if d["crossings"]:
        why.append(f"cables {' '.join(f'b{i + 1}-b{j + 1}' for i, j in d['crossings'])} cross")
    return f"{'held' if d['held'] else 'not held'} {where}: {'; '.join(why)}"
