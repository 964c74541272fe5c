"""Animated GIF of a planned tour (paper §VI, §V-B): ``cablebot tour LEVEL --gif FILE``.

Each frame is the renderer's scene (the tour's workspace highlighted, the planned path, the
robot and its cables at one sample, visited tasks greyed) drawn on a pygame surface and handed
to pillow, which writes the GIF.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from cablebot.core import CablebotError, Level
from cablebot.sandbox.model.playback import Playback
from cablebot.sandbox.physics.polyline import robot_first
from cablebot.sandbox.progress import progress

from .scene import DEFAULT_LAYERS, Scene, render_surface

__all__ = ["write_tour_gif", "tour_frames"]


def tour_frames(level: Level, plan: Any, *, frames: int = 100,
                size: tuple[int, int] = (560, 560)) -> list[Any]:
    """``frames`` pygame surfaces evenly spaced in time along the plan's samples."""
    samples = plan.samples
    if not samples:
        raise CablebotError("the tour has no samples to animate")
    n = max(2, min(frames, len(samples)))
    picks = [samples[round(k * (len(samples) - 1) / (n - 1))] for k in range(n)]
    visits = _visit_times(plan, level)
    out = []
    for s in progress(picks, desc="GIF frames", unit="frame"):
        done = frozenset(k for t, k in visits if t <= s.t + 1e-9)
        scene = Scene(
            level.environment, level.anchors, title=f"{level.title or level.name}: tour",
            tasks=level.tasks, tasks_done=done, robot=s.robot,
            cables=[robot_first(c.points, s.robot) for c in s.cables],
            workspaces=[plan.boundary], highlight=0, tour=plan.path,
            status=f"t = {s.t:5.1f} s   tour length {plan.length:.1f}   "
                   f"{len(done)}/{len(plan.order)} tasks",
        )
        out.append(render_surface(scene, DEFAULT_LAYERS - {"statics"}, size))
    return out


def _visit_times(plan: Any, level: Level) -> list[tuple[float, int]]:
    return Playback(level, plan).visits


def write_tour_gif(level: Level, plan: Any, path: str | Path, *, frames: int = 100,
                   size: tuple[int, int] = (560, 560), seconds: float | None = None) -> Path:
    """Write the tour as a looping GIF; ``seconds`` is its play time (default: real time, 4..20 s)."""
    try:
        from PIL import Image
    except ImportError:
        raise CablebotError("writing a GIF needs pillow: python3 -m pip install pillow") from None
    import pygame

    surfaces = tour_frames(level, plan, frames=frames, size=size)
    duration = plan.samples[-1].t if seconds is None else seconds
    duration = min(20.0, max(4.0, duration)) if seconds is None else seconds
    ms = max(20, round(1000 * duration / len(surfaces)))
    images = [Image.frombytes("RGB", s.get_size(), pygame.image.tobytes(s, "RGB")).quantize(
        colors=128, method=Image.Quantize.MEDIANCUT) for s in surfaces]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    images[0].save(path, save_all=True, append_images=images[1:], duration=ms, loop=0,
                   optimize=False, format="GIF")
    return path
