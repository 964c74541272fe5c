"""The wrench-feasible part of a valid workspace and its capacity-margin map (§III-B inside §V-B).

Inside a workspace every cable lies in its own class (§V-B): its shortest path is the shortest path
inside the workspace, and its direction at the robot points to its temporary control point, the last
bend.  ``CableTracker`` (``core.motion``) keeps one Dijkstra tree per anchor over the in-workspace
visibility graph; the control point of cable ``i`` at ``p`` is the vertex ``v`` minimising
``d_i(v) + |v p|`` among those ``p`` sees inside the workspace.  That choice is piecewise constant over
the workspace, so a whole batch of poses costs one vectorised visibility test (``shapely.covers`` on
all pose-vertex segments, the tracker's own test) and a few array operations: :meth:`FeasibleMap.margins`.
The friction exponent of cable ``i`` is ``mu`` times its turning angles: the ones beyond ``v`` are fixed
per vertex, the one at ``v`` depends on ``p``.

**Sampling, refined along the region's edge.**  Square cells of side ``step`` cover the workspace;
each carries its exact area inside the workspace (shapely) and one sample: its centre, or a point of
the cell's part of the workspace when the centre is outside.  A cell whose feasibility differs from a
neighbour's is split in four, ``levels`` times.  The feasible area is the sum of the feasible cells'
areas; ``error`` is the area of the cells still on the edge at the finest level, a bound on the
error for a region whose edge crosses only cells next to a differing neighbour (no feasible or
infeasible island smaller than a cell slips between samples); the tests compare it with a uniform
grid ``2^levels`` times finer.

>>> from cablebot.core import boundary_from_cables, load_level, WorkspaceMotion
>>> from cablebot.core.wrench import Limits
>>> lv = load_level("paper-fig7")
>>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
>>> m = wrench_feasible_map(ws, Limits(0.0, 100.0, (0.0, -98.1)), step=4.0)
>>> m.area, 0 < m.feasible_area < m.area, m.error < 0.05 * m.area
(16200.0, True, True)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import numpy.typing as npt
import shapely

from .motion import WorkspaceMotion
from .wraps import friction_of
from .wrench import MOVE, Limits, capacity_margin, is_feasible, robot_bounds

Array = npt.NDArray[np.float64]

__all__ = ["FeasibleMap", "Leaf", "MarginField", "wrench_feasible_map"]


class Leaf(NamedTuple):
    """One cell of the refined map: its lower-left ``corner`` and ``size``, the ``point`` sampled in it
    (inside the workspace), its area inside the workspace, feasibility and capacity margin."""

    corner: tuple[float, float]
    size: float
    point: tuple[float, float]
    area: float
    feasible: bool
    margin: float


class MarginField:
    """Capacity margins at many poses of one workspace at once (module docstring).

    Parameters
    ----------
    motion : WorkspaceMotion
        The workspace and its cable tracker (§V-B).
    limits : Limits
        Winch tension limits and the load on the robot.
    mu : float or mapping of str to float
        Capstan friction over wrapped corners: one coefficient, or one per obstacle id (the others 0).
    mode : str
        ``"move"`` (winches haul and pay out) or ``"hold"`` (holding still) tension bounds (``core.wrench``).

    Examples
    --------
    >>> from cablebot.core import Limits, MarginField, WorkspaceMotion, boundary_from_cables, load_force, load_level
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> margins, held = MarginField(ws, Limits(0.0, 100.0, load_force(mass=5.0))).margins([(100, 40), (60, 100)])
    >>> margins.round(3).tolist(), held.tolist()  # the same margins as hold() at each pose
    ([111.928, -10.43], [True, False])
    """

    def __init__(self, motion: WorkspaceMotion, limits: Limits, mu: float | Mapping[str, float] = 0.0,
                 mode: str = MOVE) -> None:
        self.motion, self.limits, self.mode = motion, limits, mode
        tr = motion.tracker
        self.vertices: Array = tr.points
        self.preds = [np.asarray(p, int) for _, p in tr.trees]
        self.dist = tr.dist
        self.mu_at = np.array([friction_of(mu, self._obstacle_at(v)) for v in map(tuple, self.vertices)])
        self.beyond = [self._beyond(pred) for pred in self.preds]
        self.t_min, self.t_max = limits.per_cable(len(self.preds))

    def _obstacle_at(self, p: tuple[float, float]) -> str | None:
        for o in self.motion.env.obstacles:
            if p in o.points:
                return o.id
        return None

    def _beyond(self, pred: npt.NDArray[np.int_]) -> Array:
        """Per vertex ``v``: ``sum mu theta`` over the bends of the tree path from ``v`` to the anchor, past ``v``."""
        out = np.full(len(pred), np.nan)

        def value(v: int) -> float:
            if not np.isnan(out[v]):
                return float(out[v])
            u = int(pred[v])
            if u < 0 or pred[u] < 0:
                out[v] = 0.0
            else:
                out[v] = value(u) + self.mu_at[u] * _turn(self.vertices[v], self.vertices[u], self.vertices[pred[u]])
            return float(out[v])

        for v in range(len(pred)):
            value(v)
        return out

    def controls(self, points: Array) -> tuple[npt.NDArray[np.int_], Array]:
        """``(N, n)`` control-vertex indices and ``(N, n)`` friction exponents at ``points`` ``(N, 2)``."""
        V, n = self.vertices, len(self.preds)
        gap = np.hypot(points[:, None, 0] - V[None, :, 0], points[:, None, 1] - V[None, :, 1])
        segs = shapely.linestrings(np.stack([np.repeat(points, len(V), axis=0), np.tile(V, (len(points), 1))], 1))
        seen = shapely.covers(self.motion.tracker.grown, segs).reshape(gap.shape) | (gap == 0)
        ctrl = np.empty((len(points), n), int)
        expo = np.empty((len(points), n))
        rows = np.arange(len(points))
        for i in range(n):
            v = np.argmin(np.where(seen, self.dist[i][None, :] + gap, np.inf), axis=1)
            at = gap[rows, v] == 0  # the pose is the vertex itself: the cable leaves towards its predecessor
            pred = self.preds[i]
            c = np.where(at & (pred[v] >= 0), pred[v], v)
            nxt = pred[c]
            turn = np.where(nxt >= 0, _turn_many(points, V[c], V[np.maximum(nxt, 0)]), 0.0)
            ctrl[:, i] = c
            expo[:, i] = self.beyond[i][c] + self.mu_at[c] * turn
        return ctrl, expo

    def margins(self, points: npt.ArrayLike) -> tuple[Array, Array]:
        """Capacity margins ``(N,)`` and feasibility ``(N,)`` at ``points`` (inside the workspace)."""
        p = np.asarray(points, float).reshape(-1, 2)
        if len(p) == 0:
            return np.zeros(0), np.zeros(0, bool)
        ctrl, expo = self.controls(p)
        d = self.vertices[ctrl] - p[:, None, :]
        norm = np.hypot(d[..., 0], d[..., 1])
        e = np.divide(d, norm[..., None], out=np.zeros_like(d), where=norm[..., None] > 0)
        lo, hi = robot_bounds(self.t_min[None, :], self.t_max[None, :], expo, self.mode)
        w = self.limits.wrench
        m = capacity_margin(e, lo, hi, w)
        ok = is_feasible(m, lo, w) & np.all(lo <= hi, axis=1)
        return m, ok


def _turn(a: Array, b: Array, c: Array) -> float:
    return float(_turn_many(a[None], b[None], c[None])[0])


def _turn_many(a: Array, b: Array, c: Array) -> Array:
    u, v = b - a, c - b
    out: Array = np.abs(np.arctan2(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0], (u * v).sum(axis=1)))
    return out


@dataclass(frozen=True)
class FeasibleMap:
    """The sampled map: coarse cells (``origin``, ``step``, ``margin`` and ``feasible`` per cell, ``nan``
    and ``False`` outside the workspace), the workspace's exact ``area``, the ``feasible_area`` estimate
    and its ``error`` bound (module docstring); ``samples`` poses were evaluated.

    Parameters
    ----------
    origin : (float, float)
        Lower-left corner of the coarse grid (that of the workspace's bounding box).
    step : float
        The coarse cells' side (level units).
    margin : numpy.ndarray
        ``(ny, nx)`` capacity margins at the coarse cells' samples, ``margin[j, i]`` for the cell with
        lower-left corner ``origin + (i, j) * step``; ``nan`` outside the workspace.
    feasible : numpy.ndarray of bool
        ``(ny, nx)`` wrench feasibility of the coarse cells, indexed like ``margin``; False outside.
    area : float
        The workspace's exact area.
    feasible_area : float
        The estimate: the areas inside the workspace of the feasible cells after refinement.
    error : float
        The error bound: the area of the finest cells still on the feasible part's edge.
    samples : int
        Poses evaluated, the refinement's included.
    levels : int
        How many times cells on the edge were to be split in four.
    leaves : list of Leaf
        The refined map's cells, each with its sample point, area, feasibility and margin.

    Examples
    --------
    >>> from cablebot.core import Limits, WorkspaceMotion, boundary_from_cables, load_force, load_level
    >>> from cablebot.core import wrench_feasible_map
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> m = wrench_feasible_map(ws, Limits(0.0, 100.0, load_force(mass=5.0)), step=20.0)
    >>> m.area, round(m.feasible_area, 1), round(m.fraction, 3), round(m.error, 1), m.samples, m.margin.shape
    (25600.0, 23366.7, 0.913, 2029.2, 320, (10, 10))
    """

    origin: tuple[float, float]
    step: float
    margin: Array
    feasible: npt.NDArray[np.bool_]
    area: float
    feasible_area: float
    error: float
    samples: int
    levels: int
    leaves: list[Leaf] = field(repr=False, default_factory=list)

    @property
    def fraction(self) -> float:
        return self.feasible_area / self.area if self.area > 0 else 0.0


def _cells(region: shapely.Geometry, x0: float, y0: float, size: float, ij: npt.NDArray[np.int_]
           ) -> tuple[Array, Array]:
    """Each cell's area inside ``region`` and a sample point in it (the centre when inside)."""
    lx, ly = x0 + ij[:, 0] * size, y0 + ij[:, 1] * size
    boxes = shapely.box(lx, ly, lx + size, ly + size)
    centre = np.column_stack([lx + size / 2, ly + size / 2])
    full = shapely.contains_xy(region, centre[:, 0], centre[:, 1])
    inside = shapely.intersection(boxes, region)
    area = shapely.area(inside)
    edge = ~full & (area > 0)
    if edge.any():
        centre[edge] = shapely.get_coordinates(shapely.point_on_surface(inside[edge]))
    return area, centre


def wrench_feasible_map(
    motion: WorkspaceMotion,
    limits: Limits,
    mu: float | Mapping[str, float] = 0.0,
    *,
    step: float = 2.0,
    levels: int = 2,
    mode: str = MOVE,
) -> FeasibleMap:
    """The wrench-feasible part of ``motion``'s workspace, sampled at ``step`` and refined ``levels``
    times along its edge (module docstring).

    Parameters
    ----------
    motion : WorkspaceMotion
        The workspace and its cable tracker (§V-B).
    limits : Limits
        Winch tension limits and the load.
    mu : float or mapping of obstacle id to float
        Friction coefficient over wrapped corners.
    step : float
        The coarse grid's spacing.
    levels : int
        How many times cells on the edge of the feasible part are split in four.
    mode : {"move", "hold"}
        Tension bounds for moving the robot or for holding it still.

    Returns
    -------
    FeasibleMap
        The feasible cells, their margins, the feasible area and its error bound.

    Examples
    --------
    >>> from cablebot.core import Limits, WorkspaceMotion, boundary_from_cables, load_force, load_level
    >>> from cablebot.core import wrench_feasible_map
    >>> lv = load_level("one-square")
    >>> ws = WorkspaceMotion.of(lv.environment, boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables))
    >>> lim = Limits(0.0, 100.0, load_force(mass=5.0))
    >>> [wrench_feasible_map(ws, lim, mu, step=10.0).feasible_area for mu in (0.0, 0.3)]  # friction costs area
    [23175.0, 23012.5]
    """
    field_ = MarginField(motion, limits, mu, mode)
    region = motion.polygon
    x0, y0, x1, y1 = region.bounds
    nx, ny = max(1, math.ceil((x1 - x0) / step)), max(1, math.ceil((y1 - y0) / step))
    ij = np.stack(np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy"), -1).reshape(-1, 2)
    area, pts = _cells(region, x0, y0, step, ij)
    keep = area > 0
    ij, area, pts = ij[keep], area[keep], pts[keep]
    margin, ok = field_.margins(pts)
    grid_m = np.full((ny, nx), np.nan)
    grid_ok = np.zeros((ny, nx), bool)
    grid_m[ij[:, 1], ij[:, 0]], grid_ok[ij[:, 1], ij[:, 0]] = margin, ok
    state = {(0, int(i), int(j)): bool(o) for (i, j), o in zip(ij, ok)}
    cells = {(0, int(i), int(j)): (float(a), (float(p[0]), float(p[1])), float(mg))
             for (i, j), a, p, mg in zip(ij, area, pts, margin)}
    samples = len(pts) + _refine(field_, region, (x0, y0), step, levels, cells, state)
    finest = max(k[0] for k in cells)
    error = sum(c[0] for k, c in cells.items() if k[0] == finest and finest == levels and _on_edge(state, k))
    if finest < levels:
        error = 0.0  # the refinement stopped: no cell differs from a neighbour
    feasible_area = sum(c[0] for k, c in cells.items() if state[k])
    leaves = [Leaf((x0 + i * step / 2**lv, y0 + j * step / 2**lv), step / 2**lv, p, a, state[(lv, i, j)], mg)
              for (lv, i, j), (a, p, mg) in cells.items()]
    return FeasibleMap(
        (x0, y0), step, grid_m, grid_ok, float(region.area), float(feasible_area), float(error), samples, levels,
        leaves,
    )


def _refine(field_: MarginField, region: shapely.Geometry, origin: tuple[float, float], step: float, levels: int,
            cells: dict[tuple[int, int, int], tuple[float, tuple[float, float], float]],
            state: dict[tuple[int, int, int], bool]) -> int:
    """Split the cells on the feasible part's edge in four, ``levels`` times (in place); the samples taken."""
    samples = 0
    for level in range(1, levels + 1):
        edge = [k for k in cells if k[0] == level - 1 and _on_edge(state, k)]
        if not edge:
            break
        kids = np.array([(2 * i + a, 2 * j + b) for _, i, j in edge for a in (0, 1) for b in (0, 1)])
        a_k, p_k = _cells(region, origin[0], origin[1], step / 2 ** level, kids)
        use = a_k > 0
        m_k, ok_k = field_.margins(p_k[use])
        samples += int(use.sum())
        for k in edge:
            del cells[k]
        for (i, j), a, p, mg, o in zip(kids[use], a_k[use], p_k[use], m_k, ok_k):
            key = (level, int(i), int(j))
            cells[key], state[key] = (float(a), (float(p[0]), float(p[1])), float(mg)), bool(o)
    return samples


def _on_edge(state: dict[tuple[int, int, int], bool], key: tuple[int, int, int]) -> bool:
    """Does the cell differ from one of its four neighbours (looked up at its level or coarser)?"""
    level, i, j = key
    mine = state[key]
    for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        lv, a, b = level, i + di, j + dj
        while lv >= 0 and (lv, a, b) not in state:
            lv, a, b = lv - 1, a >> 1, b >> 1
        if lv >= 0 and state[(lv, a, b)] != mine:
            return True
    return False
