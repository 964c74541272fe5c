"""The capacity-margin heat map of the wrench-feasible workspace (issue 25; ``core.feasible``).

:func:`heat_of` turns a :class:`cablebot.core.FeasibleMap` into what a canvas fills: each refined cell
clipped to the workspace, grouped by colour (the margin in a few bands, low blue to high red, the
design strip's scale; grey where the load is not held).  It is made once per map (the worker's
result, cached with it) so that a frame only fills a few dozen polygon lists.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from cablebot.core import FeasibleMap, Point

from .canvas import Canvas, Color
from .design import heat_color

__all__ = ["HeatMap", "heat_of", "draw_wrench_heat", "NOT_HELD", "BANDS"]

NOT_HELD: Color = (150, 150, 155)
BANDS = 12
"""Colour bands of the margin between 0 and the map's largest finite margin."""


@dataclass(frozen=True)
class HeatMap:
    """Filled polygons per colour, and the legend's words (area, feasible area, margin range)."""

    fills: tuple[tuple[Color, tuple[tuple[Point, ...], ...]], ...]
    top: float
    label: str


def heat_of(fmap: FeasibleMap, region: shapely.Geometry, label: str = "") -> HeatMap:
    """The heat map of ``fmap`` over the workspace ``region`` (its ``WorkspaceMotion.polygon``)."""
    leaves = fmap.leaves
    if not leaves:
        return HeatMap((), 0.0, label)
    corner = np.array([leaf.corner for leaf in leaves], float)
    size = np.array([leaf.size for leaf in leaves], float)
    boxes = shapely.box(corner[:, 0], corner[:, 1], corner[:, 0] + size, corner[:, 1] + size)
    inside = shapely.contains_properly(region, boxes)
    clipped = np.where(inside, boxes, shapely.intersection(boxes, region))
    margins = np.array([leaf.margin for leaf in leaves], float)
    ok = np.array([leaf.feasible for leaf in leaves])
    finite = margins[ok & np.isfinite(margins)]
    top = float(finite.max()) if len(finite) else 1.0
    band = np.where(~ok, -1, np.minimum(BANDS - 1, (np.where(np.isfinite(margins), margins, top) / (top or 1.0)
                                                     * BANDS).astype(int).clip(0)))
    fills = []
    for b in sorted(set(band.tolist())):
        mine = band == b
        rings = _runs(corner[mine & inside], size[mine & inside])
        rings += [tuple(map(tuple, ring)) for g in clipped[mine & ~inside] for ring in _rings(g)]
        color = NOT_HELD if b < 0 else heat_color((b + 0.5) / BANDS)
        fills.append((color, tuple(rings)))
    return HeatMap(tuple(fills), top, label)


def _runs(corner: np.ndarray, size: np.ndarray) -> list[tuple[Point, ...]]:
    """Whole cells of one colour merged into rectangles: cells of one size side by side in a row
    make one run, and runs of one span in consecutive rows one rectangle (a frame then fills a few
    hundred polygons, not thousands; the same area)."""
    runs: list[list[float]] = []  # [x0, y0, x1, y1, cell size]
    order = np.lexsort((corner[:, 0], corner[:, 1], size))
    for k in order:
        x, y, h = float(corner[k, 0]), float(corner[k, 1]), float(size[k])
        last = runs[-1] if runs else None
        if last is not None and last[4] == h and last[1] == y and abs(last[2] - x) <= 1e-9 * h:
            last[2] = x + h
        else:
            runs.append([x, y, x + h, y + h, h])
    rects: list[list[float]] = []
    open_: dict[tuple[float, float, float], list[float]] = {}  # (x0, x1, size) -> the rectangle growing up
    for r in sorted(runs, key=lambda r: (r[4], r[1], r[0])):
        key = (r[0], r[2], r[4])
        top = open_.get(key)
        if top is not None and abs(top[3] - r[1]) <= 1e-9 * r[4]:
            top[3] = r[3]
        else:
            rects.append(r)
            open_[key] = r
    return [((x0, y0), (x1, y0), (x1, y1), (x0, y1)) for x0, y0, x1, y1, _ in rects]


def _rings(g: shapely.Geometry) -> list[np.ndarray]:
    """The exterior rings of a (multi)polygon's parts (cells clipped to the workspace)."""
    parts = shapely.get_parts(g)
    return [shapely.get_coordinates(p.exterior)[:-1] for p in parts if p.geom_type == "Polygon" and not p.is_empty]


def draw_wrench_heat(c: Canvas, heat: HeatMap) -> None:
    """Fill the cells, colour by colour (one polygon list per band)."""
    for color, rings in heat.fills:
        if rings:
            c.polygons(list(rings), fill=color)


def legend_items(heat: HeatMap) -> Sequence[tuple[str, Color, str]]:
    """The legend rows: high and low margin, and not held."""
    out: list[tuple[str, Color, str]] = [("fill", heat_color(1.0), f"capacity margin up to {heat.top:.3g}"),
                                         ("fill", heat_color(0.0), "margin near 0: at the limits")]
    if any(color == NOT_HELD for color, _ in heat.fills):
        out.append(("fill", NOT_HELD, "load not held"))
    return out
