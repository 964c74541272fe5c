"""Pictures of moving obstacles (paper §IV-C, Figs. 10 and 11): playback overlay, small multiples, GIF.

* :func:`playback_scene` turns a :class:`~cablebot.sandbox.model.scenarios.ScenarioFrame` into a
  renderer :class:`~cablebot.sandbox.render.scene.Scene` (obstacles where they are now, the boundary and
  cables in their revised classes); :func:`cablebot.sandbox.render.overlays.draw_overlays` adds what a
  plain scene lacks: ghosts of the obstacles where they started, their motion arrows, a numbered marker where each stage
  happened, and the panel of stages and words (or the expectation panel at the end).  The
  same overlay draws the what-if panel of a drag.
* :func:`scenario_sheet` draws a level's scenario set as small multiples, like the paper's
  Figs. 10 and 11: the current configuration and each potential one side by side (deformed
  boundary, area, probability, cable length sum), with the expectation underneath.
* :func:`write_scenario_gif` records a playback as an animated GIF.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cablebot.core import CablebotError, Environment, Level, level_expectations
from cablebot.sandbox.model.scenarios import (
    LiveBoundary,
    ScenarioFrame,
    ScenarioPlayer,
    cable_length_sums,
    expectation_lines,
)

from .canvas import PygameCanvas
from .overlays import HEAD, draw_motion
from .palette import INK, MUTED, over_white
from .scene import DEFAULT_LAYERS, Scene, make_view, render_surface

__all__ = ["playback_scene", "scenario_sheet", "sheet_player", "write_scenario_gif", "scenario_frames"]

SHEET_LAYERS = DEFAULT_LAYERS - {"statics"}
STAGE_LINGER_MS = 1500
LEGEND = ("dashed outline: where an obstacle starts; arrow: its motion; numbered circle: a stage, "
          "where a point crosses a ray")


def playback_scene(base: Scene, frame: ScenarioFrame) -> Scene:
    """``base`` (the app's or a level's scene) as the playback shows it at ``frame``."""
    b = frame.boundary
    # physical chains are drawn with the words read off them; planned cables with the revision's
    cables = frame.physical or frame.cables
    words = None if frame.physical or not cables else [str(w) for w in frame.cable_words]
    return dataclasses.replace(
        base, environment=frame.environment, workspaces=[b] if b is not None else [],
        highlight=0 if b is not None else None, own=None, pending=False,
        cables=list(cables), forces=(), statics="", cable_words=words,
        tour=(), ghost=None, graph=None, scenario=frame)


# ------------------------------------------------------------------------------ small multiples

def sheet_player(level: Level) -> ScenarioPlayer:
    """The player of a level's pictures: its cables' boundary, or (without cables) the valid
    workspace with the largest expected area (§IV-C-3), as in Figs. 10 and 11."""
    if level.robot is not None and level.cables:
        return ScenarioPlayer.from_level(level)
    ranked, _ = level_expectations(level, cables=False)
    if not ranked:
        raise CablebotError(f"level {level.name!r} has no valid workspace to deform")
    return ScenarioPlayer.from_level(level, words=ranked[0].current.words)


def _current_scene(level: Level, player: ScenarioPlayer, sums: Any) -> Scene:
    cur = player.expectation.current
    cable = f", cable length sum {dict(sums.per_configuration)['current']:.2f}" if sums else ""
    moves = "; ".join(f"{s.name} (p = {s.probability:g})" for s in level.scenarios)
    still = dataclasses.replace(player.frame_at(0.0), scenario=None, events=(), lines=())
    return Scene(level.environment, level.anchors, title=f"current: area {cur.area:.2f}{cable}",
                 robot=level.robot, cables=[tuple(c) for c in level.cables],
                 workspaces=[LiveBoundary.of(cur.boundary.ring, cur.words)], highlight=0,
                 status=f"arrows: the potential motions {moves}", scenario=still)


def _potential_scene(level: Level, player: ScenarioPlayer, k: int, sums: Any) -> Scene:
    seg = next(g for g in player.segments if g.phase == "result" and g.index == k)
    player.scrub(seg.t0)
    f = player.frame()
    conf = player.configuration(k)
    cable = f", cable length sum {dict(sums.per_configuration)[conf.name]:.2f}" if sums else ""
    stages = "; ".join(f"{e.number}. {e.short}" for e in f.events) or "no stage: the words stay"
    base = Scene(level.environment, level.anchors, robot=level.robot,
                 title=f"{conf.name}, p = {conf.probability:g}: area {conf.area:.2f}{cable}",
                 status=f"stages {stages}")
    return playback_scene(base, dataclasses.replace(f, lines=()))


def scenario_sheet(level: Level, *, panel: tuple[int, int] = (600, 600), columns: int = 2) -> Any:
    """The level's scenario set as small multiples on one pygame surface (Figs. 10, 11)."""
    import pygame

    player = sheet_player(level)
    source = ("the cables' workspace (§IV-A)" if level.cables else
              "the valid workspace with the largest expected area (§IV-C-3)")
    e = player.expectation
    sums = cable_length_sums(e) if e.max_cable_lengths else None
    scenes = [_current_scene(level, player, sums)]
    scenes += [_potential_scene(level, player, k, sums) for k in player.chosen]
    rows = -(-len(scenes) // columns)
    lines = [f"{level.title or level.name}", *expectation_lines(e), f"boundary: {source}",
             LEGEND]
    strip = 20 + 24 * len(lines)
    out = pygame.Surface((panel[0] * columns, panel[1] * rows + strip))
    out.fill((255, 255, 255))
    for i, sc in enumerate(scenes):
        surf = render_surface(sc, SHEET_LAYERS, panel)
        if i == 0:
            _draw_all_motions(surf, level, panel)
        out.blit(surf, ((i % columns) * panel[0], (i // columns) * panel[1]))
        pygame.draw.rect(out, MUTED, ((i % columns) * panel[0], (i // columns) * panel[1], *panel), 1)
    _expectation_strip(out, lines, panel[1] * rows)
    return out


def _draw_all_motions(surface: Any, level: Level, size: tuple[int, int]) -> None:
    c = PygameCanvas(surface, make_view(level.environment, size))
    for sc in level.scenarios:
        draw_motion(c, level.environment, sc, label=True)


def _expectation_strip(surface: Any, lines: Sequence[str], top: int) -> None:
    c = PygameCanvas(surface, make_view(Environment(1, 1), surface.get_size()))
    c.panel((0, top, surface.get_width(), surface.get_height() - top), over_white((255, 240, 200)))
    for k, line in enumerate(lines):
        c.text((16, top + 22 + 24 * k), line, color=HEAD if k < 2 else INK, size=22 if k < 2 else 20,
               anchor="midleft", screen=True)


# ------------------------------------------------------------------------------ GIF

def scenario_frames(player: ScenarioPlayer, base: Scene, *, fps: float = 6.0,
                    size: tuple[int, int] = (640, 640)) -> list[Any]:
    """Surfaces of the playback at ``fps`` frames a second, every stage and result included."""
    if fps <= 0:
        raise CablebotError(f"frames per second must be positive, got {fps:g}")
    n = max(2, round(player.duration * fps))
    times = sorted({round(player.duration * k / (n - 1), 6) for k in range(n)}
                   | {round(t, 6) for t in player.stops()})
    out = []
    for t in times:
        player.scrub(t)
        f = player.frame()
        where = f"{f.scenario.name} s = {f.s:.2f}  " if f.scenario is not None else ""
        scene = dataclasses.replace(playback_scene(base, f), status=(
            f"{where}{f.phase}   clock {t:.1f} / {player.duration:.1f} s.  {base.status}"))
        out.append((t, render_surface(scene, SHEET_LAYERS, size)))
    return out


def write_scenario_gif(level: Level, path: str | Path, *, words: Sequence[Any] | None = None,
                       fps: float = 6.0, size: tuple[int, int] = (640, 640)) -> Path:
    """Write the playback of the level's scenarios as a looping GIF: the boundary of ``words``,
    else the cables' one or the best-expected one (:func:`sheet_player`).  Each stage's frame
    is held a little longer, so its announcement can be read."""
    try:
        from PIL import Image
    except ImportError:
        raise CablebotError("writing a GIF needs pillow: python3 -m pip install pillow") from None
    import pygame

    player = sheet_player(level) if words is None else ScenarioPlayer.from_level(level, words=words)
    base = Scene(level.environment, level.anchors, title=level.title or level.name,
                 robot=level.robot, status="scenario playback (paper §IV-C)")
    frames = scenario_frames(player, base, fps=fps, size=size)
    stops = {round(t, 6) for t in player.stops()}
    images, durations = [], []
    for k, (t, surf) in enumerate(frames):
        nxt = frames[k + 1][0] if k + 1 < len(frames) else t + 2.0
        linger = STAGE_LINGER_MS if t in stops else 0  # time to read each announcement
        durations.append(max(40, round(1000 * (nxt - t))) + linger)
        images.append(Image.frombytes("RGB", surf.get_size(), pygame.image.tobytes(surf, "RGB"))
                      .quantize(colors=128, method=Image.Quantize.MEDIANCUT))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    images[0].save(path, save_all=True, append_images=images[1:], duration=durations, loop=0,
                   optimize=False, format="GIF")
    return path
