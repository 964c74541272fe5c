"""Label placement: every label where it overlaps no other label and no marker (docs/design.md §5).

A picture a student can follow names things without hiding them.  The renderer registers the
markers first (anchors, tasks, the robot, crossing badges, path ends), then places each label at
the first of its candidate positions that is free: clear of every marker and every label placed
before it, inside the drawing, and if possible off the obstacles.  Text sizes are estimated from
the font size (an upper bound of the shipped DejaVu Sans Condensed's, checked in the tests), so a trace
recorded without a display can be checked for overlaps just as the pixels would be.

>>> p = LabelPlacer((0, 0, 200, 100))
>>> p.block_circle((50, 50), 8)
>>> pos, anchor = p.place(around((50, 50), 10), "t1", 18)
>>> overlap(text_rect(pos, "t1", 18, anchor), circle_rect((50, 50), 8))
0.0
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence
from typing import Any

import numpy as np

__all__ = ["Rect", "Candidate", "text_size", "text_units", "units_width", "text_rect", "circle_rect", "overlap",
           "LabelPlacer", "around", "along", "arrow_marks", "scene_placer"]

Rect = tuple[float, float, float, float]
"""``(x0, y0, x1, y1)`` in screen pixels, y down."""
Candidate = tuple[tuple[float, float], str]
"""A screen position and the label's point placed there (pygame ``Rect`` names)."""

_WIDTHS = {  # DejaVu Sans Condensed (render/fonts) at em_px(size): the widest advance per character, sizes 14..30
    0.2: "'", 0.25: "ilI,-.:;| ", 0.3: "fjtJ!()/[\\]", 0.35: 'r"', 0.4: "cszFL*?`",
    0.45: "abdeghknopquvxyBEPSZ0123456789$_{}", 0.5: "ACDGHKNRTUVXY", 0.55: "wOQ&", 0.6: "M#+<=>^~",
    0.65: "mW%@",
}
_UNITS = {ch: round(20 * w) for w, chars in _WIDTHS.items() for ch in chars}
"""The advances in twentieths of the font size: integers, so widths add up exactly (a line
wrapped word by word measures what the whole line measures)."""
WIDE = 14
"""Twentieths for a character not listed."""
PAD = (4.0, 2.0)
"""Half the padding of a label drawn on a background (the canvas inflates by 8 x 4)."""


def text_units(text: str) -> int:
    """The text's advance in twentieths of the font size (see :func:`text_size`)."""
    return sum(_UNITS.get(ch, WIDE) for ch in text)


def units_width(units: int, size: int) -> float:
    """Pixels of ``units`` twentieths at font ``size``, as :func:`text_size` measures."""
    return units / 20 * size + 2


def text_size(text: str, size: int) -> tuple[float, float]:
    """An upper bound of the rendered text's width and height at font ``size``."""
    return (units_width(text_units(text), size), 0.8 * size)


def text_rect(pos: Sequence[float], text: str, size: int, anchor: str = "center",
              padded: bool = False) -> Rect:
    """The box of a label whose ``anchor`` point sits at ``pos``."""
    w, h = text_size(text, size)
    if padded:
        w, h = w + 2 * PAD[0], h + 2 * PAD[1]
    x, y = float(pos[0]), float(pos[1])
    fx, fy = _factors(anchor)
    x0, y0 = x - fx * w, y - fy * h
    return (x0, y0, x0 + w, y0 + h)


def circle_rect(center: Sequence[float], r: float) -> Rect:
    return (center[0] - r, center[1] - r, center[0] + r, center[1] + r)


def overlap(a: Rect, b: Rect) -> float:
    """Area shared by two boxes (0 when they only touch)."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > 0 and h > 0 else 0.0


_MEMO: dict[tuple[Any, ...], tuple[int, Rect]] = {}
"""Placements already worked out: the app draws the same labels frame after frame."""
_RECTS: dict[tuple[Any, ...], tuple[np.ndarray, Rect]] = {}
"""Each label's candidate boxes and their hull, by text, size and candidates."""


def _factors(anchor: str) -> tuple[float, float]:
    """Where the anchor point sits in the box, as fractions of its width and height."""
    fx = 0.0 if "left" in anchor else 1.0 if "right" in anchor else 0.5
    fy = 0.0 if "top" in anchor else 1.0 if "bottom" in anchor else 0.5
    return fx, fy


class LabelPlacer:
    """Greedy placement over candidate positions; see the module docstring.

    Each label weighs all its candidates at once against the boxes that reach them (numpy
    arrays kept as the boxes come), and a memo keyed by those boxes alone keeps the placements
    a drag does not touch, so placing a frame's labels costs little next to drawing it.
    """

    def __init__(self, bounds: Rect | None = None) -> None:
        self.bounds = bounds
        self._boxes = {"taken": np.empty((64, 4)), "soft": np.empty((16, 4))}
        self._count = {"taken": 0, "soft": 0}

    def _add(self, kind: str, rect: Rect) -> None:
        arr, n = self._boxes[kind], self._count[kind]
        if n == len(arr):
            arr = self._boxes[kind] = np.concatenate([arr, np.empty_like(arr)])
        arr[n] = rect
        self._count[kind] = n + 1

    @property
    def taken(self) -> list[Rect]:
        return [tuple(r) for r in self._boxes["taken"][: self._count["taken"]].tolist()]

    def block(self, rect: Rect) -> None:
        """A marker or label nothing else may overlap."""
        self._add("taken", rect)

    def block_circle(self, center: Sequence[float], r: float) -> None:
        self.block(circle_rect(center, r))

    def avoid(self, rect: Rect) -> None:
        """Somewhere a label had better not go (an obstacle), if it has a choice."""
        self._add("soft", rect)

    def place(self, candidates: Sequence[Candidate], text: str, size: int,
              padded: bool = False, soft: bool = True) -> Candidate:
        """The first free candidate (the least bad one if none is free), now taken.

        ``soft=False`` ignores the areas to avoid (an obstacle's own name goes inside it)."""
        if not candidates:
            raise ValueError("a label needs at least one candidate position")
        ckey = (text, size, padded, tuple(candidates))
        boxes = _RECTS.get(ckey)
        if boxes is None:
            if len(_RECTS) > 4096:
                _RECTS.clear()
            boxes = _RECTS[ckey] = _candidate_rects(candidates, text, size, padded)
        rects, hull = boxes
        # only boxes that reach the candidates' hull can cost anything: a drag that moves one
        # marker leaves the labels far from it where they were (their memo still hits)
        taken = self._near("taken", hull)
        shun = self._near("soft", hull) if soft else self._boxes["soft"][:0]
        key = (ckey, soft, self.bounds, taken.tobytes(), shun.tobytes())
        hit = _MEMO.get(key)
        if hit is None:
            if len(_MEMO) > 4096:
                _MEMO.clear()
            hit = _MEMO[key] = self._choose(rects, taken, shun)
        self.block(hit[1])
        return candidates[hit[0]]

    def _near(self, kind: str, hull: Rect) -> np.ndarray:
        """The boxes of ``kind`` that overlap ``hull``."""
        b = self._boxes[kind][: self._count[kind]]
        near = (b[:, 0] < hull[2]) & (b[:, 2] > hull[0]) & (b[:, 1] < hull[3]) & (b[:, 3] > hull[1])
        out: np.ndarray = b[near]
        return out

    def _choose(self, rects: np.ndarray, taken: np.ndarray, shun: np.ndarray) -> tuple[int, Rect]:
        """Per candidate box: the area shared with taken boxes plus the part out of bounds, then
        the area shared with the boxes to shun; the first that costs nothing, else the least."""
        hard = _shared(rects, taken)
        if self.bounds is not None:
            b = np.asarray([self.bounds], float)
            hard += (rects[:, 2] - rects[:, 0]) * (rects[:, 3] - rects[:, 1]) - _shared(rects, b)
        cost = _shared(rects, shun)
        free = np.flatnonzero((hard <= 1e-9) & (cost <= 1e-9))
        best = int(free[0]) if len(free) else int(np.lexsort((cost, hard))[0])
        x0_, y0_, x1_, y1_ = rects[best].tolist()
        return best, (x0_, y0_, x1_, y1_)


def _candidate_rects(candidates: Sequence[Candidate], text: str, size: int,
                     padded: bool) -> tuple[np.ndarray, Rect]:
    """The label's box at each candidate (rows ``x0, y0, x1, y1``) and the boxes' hull."""
    w, h = text_size(text, size)
    if padded:
        w, h = w + 2 * PAD[0], h + 2 * PAD[1]
    pos = np.asarray([c[0] for c in candidates], float)
    f = np.asarray([_factors(c[1]) for c in candidates], float)
    x0, y0 = pos[:, 0] - f[:, 0] * w, pos[:, 1] - f[:, 1] * h
    rects = np.stack([x0, y0, x0 + w, y0 + h], axis=1)
    lo, hi = rects[:, :2].min(axis=0).tolist(), rects[:, 2:].max(axis=0).tolist()
    return rects, (lo[0], lo[1], hi[0], hi[1])


def _shared(r: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Total overlap area of each row of ``r`` with the rows of ``b``."""
    if len(b) == 0:
        return np.zeros(len(r))
    w = np.minimum(r[:, None, 2], b[None, :, 2]) - np.maximum(r[:, None, 0], b[None, :, 0])
    h = np.minimum(r[:, None, 3], b[None, :, 3]) - np.maximum(r[:, None, 1], b[None, :, 1])
    out: np.ndarray = (np.maximum(w, 0) * np.maximum(h, 0)).sum(axis=1)
    return out


def around(p: Sequence[float], gap: float, rings: int = 4) -> list[Candidate]:
    """Positions round a marker at ``p``: the four diagonals, then the sides, ring by ring."""
    x, y = float(p[0]), float(p[1])
    out: list[Candidate] = []
    for k in range(1, rings + 1):
        g = gap * k
        out += [((x + g, y - g * 0.6), "bottomleft"), ((x - g, y - g * 0.6), "bottomright"),
                ((x + g, y + g * 0.6), "topleft"), ((x - g, y + g * 0.6), "topright"),
                ((x + g, y), "midleft"), ((x - g, y), "midright"),
                ((x, y - g), "midbottom"), ((x, y + g), "midtop")]
    return out


def along(points: Sequence[Sequence[float]], gap: float,
          fractions: Sequence[float] = (0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8, 0.15, 0.85)) -> list[Candidate]:
    """Positions along a screen polyline: on it, then beside it, at the given fractions."""
    seg = [math.dist(p, q) for p, q in zip(points, points[1:])]
    total = sum(seg)
    on: list[Candidate] = []
    beside: list[Candidate] = []
    if total == 0:
        return around(points[0], gap) if points else []
    for f in fractions:
        s, acc = f * total, 0.0
        for (p, q), d in zip(zip(points, points[1:]), seg):
            if d > 0 and acc + d >= s:
                t = (s - acc) / d
                x, y = p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])
                nx, ny = -(q[1] - p[1]) / d, (q[0] - p[0]) / d
                on.append(((x, y), "center"))
                beside += [((x + gap * nx, y + gap * ny), "center"),
                           ((x - gap * nx, y - gap * ny), "center")]
                break
            acc += d
    return on + beside


def arrow_marks(points: Sequence[Sequence[float]],
                spacing: float) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Short ``(tail, head)`` pairs every ``spacing`` along a polyline (direction arrows)."""
    out: list[tuple[tuple[float, float], tuple[float, float]]] = []
    if spacing <= 0:
        return out
    acc, next_at = 0.0, spacing / 2
    for p, q in zip(points, points[1:]):
        d = math.dist(p, q)
        while d > 0 and acc + d >= next_at:
            t = (next_at - acc) / d
            u = min(1.0, t + 0.2 * spacing / d)
            tail = (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
            out.append((tail, (p[0] + u * (q[0] - p[0]), p[1] + u * (q[1] - p[1]))))
            next_at += spacing
        acc += d
    return out


CLEAR_STEP = 6.0
"""Pixels between the blocked points along a line labels must stay off (each blocks a circle of
half that radius, so the line, 2 px wide, is covered end to end)."""
ARROW_HEAD_PX = 14.0
"""An arrowhead's length (:func:`cablebot.sandbox.render.canvas.arrow_head`): blocked around the tip."""


def scene_placer(view: Any, s: Any, layers: Collection[str], cable_arrows: float,
                 tour_arrows: float, clear_of: Sequence[Sequence[Sequence[float]]] = ()) -> LabelPlacer:
    """A placer for a :class:`cablebot.sandbox.render.scene.Scene`, its markers already blocked:
    anchors, tasks, the robot, representative points, tour and path ends, crossing badges, the
    arrowheads along cables and tours (``*_arrows`` pixels apart) and the polylines ``clear_of``
    (world points: the scenario's motion arrows, drawn over the labels); obstacles to avoid."""
    w, h = view.size
    p = LabelPlacer((0, view.top, w, h - view.bottom))

    def dots(points: Sequence[Sequence[float]], r: float) -> None:
        for q in points:
            p.block_circle(view.to_screen(q), r)

    shown = {name: name in layers for name in ("anchors", "tasks", "robot", "obstacles", "tour",
                                               "sketch", "cables")}
    dots(s.anchors if shown["anchors"] else [], 9)
    dots(s.tasks if shown["tasks"] else [], 10)
    dots([q for q in (s.robot, s.ghost) if q is not None] if shown["robot"] else [], 11)
    dots([o.rep for o in s.environment.obstacles] if shown["obstacles"] else [], 5)
    if shown["tour"]:
        dots([s.tour[0], s.tour[-1]] if len(s.tour) >= 2 else [], 14)
        dots([q for path, _l, _c in s.paths for q in (path[0], path[-1])], 8)
    if shown["sketch"] and s.sketch is not None:
        for sk in s.sketch.sketches:
            dots([x.point for x in sk.crossings], 11)
            dots([sk.start, sk.end], 7)
    lines = [(s.cables if shown["cables"] else [], cable_arrows),
             ([s.tour, *(q for q, _l, _c in s.paths)] if shown["tour"] else [], tour_arrows)]
    for polylines, spacing in lines:  # arrowheads are marks too
        for pts in polylines:
            dots([q for t, e in arrow_marks(pts, spacing / view.scale)
                  for q in (t, ((t[0] + e[0]) / 2, (t[1] + e[1]) / 2), e)], 8)
    for pts in clear_of:  # a line drawn on top: its pixels, every few along it, are taken
        screen = [view.to_screen(q) for q in pts]
        for a, b in zip(screen, screen[1:]):
            n = max(1, math.ceil(math.dist(a, b) / CLEAR_STEP))
            for k in range(n + 1):
                p.block_circle((a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n), CLEAR_STEP / 2)
        if len(screen) >= 2:
            p.block_circle(screen[-1], ARROW_HEAD_PX)
    for o in s.environment.obstacles:
        # the view scales and flips, and rounding keeps order: the screen box of the points is
        # the screen image of their world box (the polygon's bounds, computed once)
        x0, y0, x1, y1 = o.polygon.bounds
        (sx0, sy0), (sx1, sy1) = view.to_screen((x0, y1)), view.to_screen((x1, y0))
        p.avoid((sx0, sy0, sx1, sy1))
    return p
