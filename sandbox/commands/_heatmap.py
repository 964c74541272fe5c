"""``cablebot statics --map -o FILE.png``: the level drawn by the renderer with the heat map of the
capacity margin over the chosen workspace (the ``wrench`` layer, ``sandbox/render/heat.py``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ._common import UsageError


def write_heat_map(level: Any, motion: Any, fmap: Any, index: int | None, out: str, limits_text: str) -> Path:
    from cablebot.sandbox.controller.scene import level_scene
    from cablebot.sandbox.render.heat import heat_of
    from cablebot.sandbox.render.scene import DEFAULT_LAYERS, render_surface, save_png

    if not str(out).lower().endswith(".png"):
        raise UsageError(f"-o {out}: the output must be a .png file")
    scene = level_scene(level, workspace=index, layers=DEFAULT_LAYERS)
    scene.heat = heat_of(fmap, motion.polygon)
    scene.status = (f"area {fmap.area:,.0f}; wrench-feasible {fmap.feasible_area:,.0f} ({100 * fmap.fraction:.0f} %)"
                    f" +- {fmap.error:,.0f}.  {limits_text}")
    return save_png(render_surface(scene, (DEFAULT_LAYERS | {"wrench"}) - {"statics"}, (800, 800)), out)
