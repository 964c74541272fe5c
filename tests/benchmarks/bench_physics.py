"""Physics speed: simulated seconds per wall second for 4 cables of 50, 100 and 200 links.

Scene: ``paper-fig10`` (three obstacles, one concave), four corner winches; the robot is driven
by its winches around a loop of four legs (the planner's lengths in each cable's class) after
one second of settling.  The link length is chosen so that the average cable has N links;
substeps follow the stability rule.  No rendering.  Run: ``python -m tests.benchmarks.bench_physics``.
"""

from __future__ import annotations

import os
import statistics
import time

from cablebot.core.level import load_level
from cablebot.sandbox.physics.scene import PhysicsConfig, Player, Scene
from cablebot.sandbox.physics.winch import straight_drive

from ._results import machine, note, table, write_section

LOOP = [(80.0, 60.0), (80.0, 80.0), (40.0, 80.0), (60.0, 60.0)]


def measure(links: int) -> list[object]:
    level = load_level("paper-fig10")
    mean = statistics.mean(
        sum(((b[0] - a[0]) ** 2 + (b[1] - a[1]) ** 2) ** 0.5 for a, b in zip(c, c[1:], strict=False))
        for c in level.cables
    )
    config = PhysicsConfig(link=mean / links)
    drive = straight_drive(level, LOOP, speed=20.0, radius=config.radius)
    t0, c0 = time.perf_counter(), time.process_time()
    scene = Scene.from_level(level, config, pinned=False)
    player = Player(scene, drive, settle_seconds=1.0)
    while not player.finished:
        player.advance()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    sim = scene.time
    total = sum(len(w.links) for w in scene.winches)
    return [
        links, f"{config.link:.3f}", total, scene.substeps, round(sim, 2), round(wall, 2),
        round(sim / wall, 2), round(sim / cpu, 2), round(max(player.errors), 3), round(scene.max_penetration, 3),
    ]


def main() -> None:
    rows = [measure(n) for n in (50, 100, 200)]
    for r in rows:
        note(r)
    cfg = PhysicsConfig()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    body = "\n".join([
        "## physics (`python -m tests.benchmarks.bench_physics`)",
        "",
        f"{machine()}; 1-minute load average {load:.1f} when run (the machine is shared).",
        f"Scene paper-fig10, 4 cables, 1 s settling then a 4-leg drive; fps {cfg.fps}, "
        f"{cfg.iterations} iterations, winch force {cfg.winch_force:g}, substeps from `dt*sqrt(T/mu)/link <= 0.2`. "
        "Tracking error: robot to plan "
        "at each leg end. Goal: >= 5x real time at 100 links. CPU time is this process's own "
        "(the wall figure suffers from the other processes sharing the cores).",
        "",
        table(
            ["links/cable", "link", "links total", "substeps", "sim s", "wall s", "sim s per wall s",
             "sim s per CPU s",
             "max leg-end error", "max penetration"],
            rows,
        ),
    ])
    write_section("physics", body)


if __name__ == "__main__":
    main()
