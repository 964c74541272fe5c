"""The scene renderer: toggleable layers drawn through one Canvas interface (docs/design.md §5).

Every backend is a :class:`~cablebot.sandbox.render.canvas.Canvas`.

One drawing path serves the window, headless screenshots, GIF frames and the notebook.  A
:class:`Scene` is plain data (what to show); :func:`draw_scene` paints it layer by layer, bottom
to top, in world coordinates:

``workspaces``  every valid workspace (§III-H) faintly, one highlighted with its area, length and
                boundary words; ``graph``  the reduced visibility graph (§II-A); ``rays``  the
                vertical rays r_i from the representative points with their letters (§II-C);
``obstacles``   polygons with their ids and representative points; ``tour``  the planned
                multi-task tour (§VI); ``cables``  each cable b_i with its h-signature word;
``anchors``     control points c1..cn; ``tasks``  task points; ``robot``; ``statics``  cable
                tension arrows at the robot (§III-A..C); ``sketch``  hand-drawn paths with
                their numbered ray crossings and words (:mod:`cablebot.sandbox.model.sketch`);
``info``        title, workspace line, status.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cablebot.core import (
    EMPTY,
    CablebotError,
    CableState,
    Environment,
    Point,
    classify,
    hold,
    homotopy_word,
    polyline_length,
)

from .canvas import Canvas, Color, PygameCanvas
from .design import draw_heat_strip
from .heat import draw_wrench_heat
from .heat import legend_items as heat_legend
from .labels import Candidate, along, around, arrow_marks, scene_placer, text_rect, text_size
from .legend import HEAD, LINE, ROW, STATUS_SIZE, LegendItem, draw_legend, info_height, legend_rows, wrap_px
from .overlays import FACE_SIZE, draw_overlays, face_labels, scenario_arrows
from .palette import (
    BACKGROUND,
    BOUNDS,
    CABLE_COLORS,
    FORCE,
    GRAPH,
    HIGHLIGHT_EDGE,
    HIGHLIGHT_FILL,
    INFO_BG,
    INK,
    LESSON_INK,
    MUTED,
    ROBOT,
    TASK,
    TASK_DONE,
    TOUR,
    WORKSPACE_EDGE,
    WORKSPACE_FILL,
    obstacle_color,
    over_white,
)
from .sketch import PANEL, draw_sketch
from .view import View

__all__ = ["LAYERS", "DEFAULT_LAYERS", "Scene", "draw_scene", "make_view", "render_surface",
           "save_png", "png_bytes", "parse_layers", "statics_arrows"]

LAYERS = ("workspaces", "graph", "rays", "obstacles", "cables", "tour", "anchors", "tasks",
          "statics", "robot", "sketch", "info", "wrench")
DEFAULT_LAYERS = frozenset(LAYERS) - {"graph", "wrench"}
"""The heat map (``wrench``) is asked for: it costs a map of the workspace (``cablebot statics --map``)."""
BACKDROP_LAYERS = frozenset({"workspaces", "wrench"})
"""Drawn first, under everything, and kept between frames (:mod:`cablebot.sandbox.render.backdrop`)."""

LESSON_LINES = 4
LESSON_PANEL = 8 + 19 * LESSON_LINES
"""Pixels under the title for a lesson's step and feedback."""
LONG_LABEL = 28
"""A cable label longer than this (characters) is drawn smaller."""
CABLE_ARROWS, TOUR_ARROWS = 170, 110
"""Pixels between the arrowheads that show which way a cable (robot -> anchor) or tour runs."""
MAX_OUTLINED = 6
"""Non-highlighted workspaces are outlined only when there are at most this many."""


@dataclass
class Scene:
    """What to draw: the environment and whatever planning results are at hand.

    ``workspaces`` holds objects with ``ring``, ``area``, ``length`` and ``words`` (a
    :class:`cablebot.core.workspace.Boundary`); ``graph`` a :class:`cablebot.core.visibility.VisibilityGraph`;
    ``cables`` polylines from the robot to anchor i; ``forces`` (start, vector) arrows in world
    units; ``tour`` the planned path.  ``status`` is the app's bottom line.
    """

    environment: Environment
    anchors: Sequence[Point]
    title: str = ""
    tasks: Sequence[Point] = ()
    tasks_done: frozenset[int] = frozenset()
    robot: Point | None = None
    cables: Sequence[Sequence[Point]] = ()
    workspaces: Sequence[Any] = ()
    highlight: int | None = 0
    graph: Any = None
    tour: Sequence[Point] = ()
    forces: Sequence[tuple[Point, Point]] = ()
    statics: str = ""
    status: str = ""
    selected: str | None = None
    own: int | None = None
    ghost: Point | None = None
    paths: Sequence[tuple[Sequence[Point], str, Color]] = ()
    pending: bool = False
    cable_words: list[str] | None = field(default=None)
    sketch: Any = None
    """A :class:`cablebot.sandbox.model.sketch.Sketchpad` (sketch mode), drawn by the ``sketch`` layer."""
    lesson: Sequence[str] = ()
    """The lesson panel's lines (:mod:`cablebot.sandbox.model.lesson`), under the title."""
    scenario: Any = None  # a scenario_play.ScenarioFrame: ghosts, motion, stages (§IV-C)
    drag_panel: Sequence[str] = ()  # the drag's stages so far and the words they produced
    cable_panel: Sequence[str] = ()
    """The cable under the pointer: its word, wraps, wrap angle, free segment, crossings (issue 25;
    :mod:`cablebot.sandbox.controller.cables`)."""
    strip: Any = None  # a design_view.HeatStrip: the objective along the walls for a dragged winch
    heat: Any = None
    """A :class:`cablebot.sandbox.render.heat.HeatMap`: the capacity margin over the chosen
    workspace (issue 25), drawn by the ``wrench`` layer above the workspaces, in the backdrop."""
    panels_outside: bool = False
    """The window's side panel shows the texts (sketch words, scenario and drag panels): the
    scene draws none of them over the room."""

    def words(self) -> list[str]:
        """The cables' h-signature words (§II-C), read from their polylines."""
        if self.cable_words is None:
            self.cable_words = [str(homotopy_word(c, self.environment)) or EMPTY
                                for c in self.cables]
        return self.cable_words


def parse_layers(text: str | None) -> frozenset[str]:
    """``"all"``, ``"default"``, ``"+graph"``, ``"-rays,-graph"`` or an explicit list."""

    if not text or text == "default":
        return DEFAULT_LAYERS
    items = [t.strip() for t in text.split(",") if t.strip()]
    if items == ["all"]:
        return frozenset(LAYERS)
    relative = all(t[0] in "+-" for t in items)
    chosen = set(DEFAULT_LAYERS) if relative else set()
    for t in items:
        name = t.lstrip("+-")
        if name not in LAYERS:
            raise CablebotError(f"unknown layer {name!r}; layers are {', '.join(LAYERS)}")
        (chosen.discard if t.startswith("-") else chosen.add)(name)
    return frozenset(chosen)


def make_view(env: Environment, size: tuple[int, int] = (800, 800), *, sketch: bool = False,
              status_lines: int = 3, legend_rows: int = 1, lesson: bool = False) -> View:
    """The standard view: margins for ray letters and anchor labels, a title, the info panel
    (workspace line, status lines, legend rows) and, with ``sketch``, room under the title for
    the sketches' words."""
    m = max(30, size[0] // 22)
    top = 28 + (PANEL if sketch else 0) + (LESSON_PANEL if lesson else 0)
    return View(env.width, env.height, size, margin=m, top=top,
                bottom=info_height(status_lines, legend_rows))


def _draw_workspaces(c: Canvas, s: Scene) -> None:
    # the bottom layer lies on the white rectangle, so opaque fills look translucent and cost
    # no per-pixel blending (the app redraws them every frame)
    hi = s.highlight if s.highlight is not None and 0 <= s.highlight < len(s.workspaces) else None
    others = [b.ring for i, b in enumerate(s.workspaces) if i != hi]
    c.polygons(others, fill=over_white(WORKSPACE_FILL))
    if hi is not None:
        c.polygon(s.workspaces[hi].ring, fill=over_white(HIGHLIGHT_FILL))
    if len(others) <= MAX_OUTLINED:  # beyond that the outlines are a tangle: the fill is enough
        for ring in others:
            c.polyline(ring, WORKSPACE_EDGE, width=1, closed=True)
    if hi is not None:  # dashed while a recompute for the edited scene is on its way
        c.polyline(s.workspaces[hi].ring, HIGHLIGHT_EDGE, width=3, closed=True, dashed=s.pending)


def _draw_graph(c: Canvas, s: Scene) -> None:
    g = s.graph
    if g is None:
        return
    for u, edges in enumerate(g.adjacency):
        for v, _length, _codes in edges:
            if u < v:
                c.polyline([g.points[u], g.points[v]], GRAPH, width=1)
    for p in g.points:
        c.circle(p, 2.5, fill=GRAPH)


def _place(c: Canvas, candidates: list[Candidate], text: str, size: int,
           padded: bool = False, soft: bool = True) -> Candidate:
    """Where a label goes: the scene's placer when there is one, else the first candidate."""
    if c.labels is None:
        return candidates[0]
    out: Candidate = c.labels.place(candidates, text, size, padded, soft)
    return out


def _draw_rays(c: Canvas, s: Scene) -> None:
    env = s.environment
    for i, o in enumerate(env.obstacles):
        c.polyline([o.rep, (o.rep[0], env.height)], obstacle_color(i), width=2, dashed=True)
    for i, o in sorted(enumerate(env.obstacles), key=lambda io: io[1].rep[0]):
        x, y = c.view.to_screen((o.rep[0], env.height))
        nudges = [0, *(d * k for k in range(1, 7) for d in (10, -10))]  # close rays' letters move apart
        cands = [((x + d, y - 4), "midbottom") for d in nudges]
        cands += [((x + d, y + 4), "midtop") for d in nudges]  # crowded: a row under the top wall
        pos, anchor = _place(c, cands, o.id, 24)
        c.text(pos, o.id, color=obstacle_color(i), size=24, anchor=anchor, screen=True)


def _draw_obstacles(c: Canvas, s: Scene) -> None:
    for i, o in enumerate(s.environment.obstacles):
        col = obstacle_color(i)
        light = over_white((*col[:3], 140))
        edge = INK if o.id == s.selected else col
        c.polygon(o.points, fill=light, outline=edge, width=4 if o.id == s.selected else 2)
        c.circle(o.rep, 4, fill=col)
        x, y = c.view.to_screen(o.rep)
        pos, anchor = _place(c, [((x, y + 6), "midtop"), ((x, y - 6), "midbottom"),
                                 ((x + 7, y), "midleft"), ((x - 7, y), "midright"),
                                 *around((x, y), 14)], o.id, 26, soft=False)
        c.text(pos, o.id, color=INK, size=26, anchor=anchor, screen=True)


def _arrows(c: Canvas, points: Sequence[Point], color: Color, spacing_px: float) -> None:
    """Arrowheads along a polyline: which way it runs."""
    for tail, head in arrow_marks(points, spacing_px / c.view.scale):
        c.arrow(tail, head, color, width=3)


def _draw_tour(c: Canvas, s: Scene) -> None:
    if len(s.tour) >= 2:
        c.polyline(s.tour, TOUR, width=3, dashed=True)
        _arrows(c, s.tour, TOUR, TOUR_ARROWS)
        ends = [(s.tour[0], "tour start")] if s.tour[0] != s.tour[-1] else []
        ends.append((s.tour[-1], "tour end" if ends else "tour start and end"))
        for p, label in ends:  # a square, unlike every round marker
            x, y = c.view.to_screen(p)
            c.polygon([c.view.to_world(q) for q in ((x - 13, y - 13), (x + 13, y - 13),
                                                   (x + 13, y + 13), (x - 13, y + 13))],
                      outline=TOUR, width=3)
            pos, anchor = _place(c, around(c.view.to_screen(p), 16), label, 18, padded=True)
            c.text(pos, label, color=TOUR, size=18, anchor=anchor,
                   background=(255, 255, 255, 220), screen=True)
    for points, _label, color in s.paths:  # other planned paths, each with its label
        c.polyline(points, color, width=4)
        _arrows(c, points, color, TOUR_ARROWS)
    for points, label, color in s.paths:
        c.circle(points[0], 7, fill=INK)
        c.circle(points[-1], 7, fill=INK)
        pos, anchor = _place(c, along([c.view.to_screen(p) for p in points], 18), label, 22,
                             padded=True)
        c.text(pos, label, color=color, size=22, anchor=anchor,
               background=(255, 255, 255, 220), screen=True)


def _draw_cables(c: Canvas, s: Scene) -> None:
    words = s.words()
    for i, cable in enumerate(s.cables):
        col = CABLE_COLORS[i % len(CABLE_COLORS)]
        c.polyline(cable, col, width=3)
        if len(cable) <= 12:  # a planned cable: mark its bends (a physical chain has many links)
            for p in cable[1:-1]:
                c.circle(p, 4, fill=col)
        _arrows(c, cable, col, CABLE_ARROWS)  # robot -> anchor, the direction its word reads
    for i, cable in enumerate(s.cables):
        col = CABLE_COLORS[i % len(CABLE_COLORS)]
        text = f"b{i + 1}: {words[i]}"
        size = 20 if len(text) <= LONG_LABEL else 17  # a long word (a dense scene) in smaller type
        pos, anchor = _place(c, along([c.view.to_screen(p) for p in cable], 16), text, size,
                             padded=True)
        c.text(pos, text, color=col, size=size, anchor=anchor, background=(255, 255, 255, 200),
               screen=True)


def _draw_anchors(c: Canvas, s: Scene) -> None:
    env = s.environment
    if s.strip is not None:
        draw_heat_strip(c, s.strip, s.anchors[s.strip.anchor] if s.strip.anchor < len(s.anchors) else None)
    for i, a in enumerate(s.anchors):
        col = CABLE_COLORS[i % len(CABLE_COLORS)] if s.cables else INK
        c.circle(a, 8, fill=col, outline=INK, width=2)
        sx, sy = c.view.to_screen(a)
        # outwards first, away from the rectangle's centre
        cx, cy = c.view.to_screen((env.width / 2, env.height / 2))
        dx, dy = sx - cx, sy - cy
        n = max(1e-9, (dx * dx + dy * dy) ** 0.5)
        first = ((sx + 20 * dx / n, sy + 16 * dy / n), "center")
        text = f"c{i + 1}"
        pos, anchor = _place(c, [first, *around((sx, sy), 12)], text, 22)
        c.text(pos, text, color=INK, size=22, anchor=anchor, screen=True)


def _draw_tasks(c: Canvas, s: Scene) -> None:
    for i, t in enumerate(s.tasks):
        done = i in s.tasks_done
        col = TASK_DONE if done else TASK
        x, y = c.view.to_screen(t)
        c.polygon([c.view.to_world(q) for q in ((x, y - 9), (x + 9, y), (x, y + 9), (x - 9, y))],
                  fill=col, outline=INK, width=1)
        text = f"t{i + 1}"
        pos, anchor = _place(c, around((x, y), 11), text, 18)
        c.text(pos, text, color=MUTED if done else TASK, size=18, anchor=anchor, screen=True)


def _draw_robot(c: Canvas, s: Scene) -> None:
    if s.ghost is not None:  # the planned position, when the physical robot lags behind it
        c.circle(s.ghost, 10, outline=ROBOT, width=2)
    if s.robot is not None:
        c.circle(s.robot, 10, fill=ROBOT, outline=(255, 255, 255), width=2)


def _draw_statics(c: Canvas, s: Scene) -> None:
    for start, vec in s.forces:
        c.arrow(start, (start[0] + vec[0], start[1] + vec[1]), FORCE, width=3)
    # the static state ("interior", ...) is named in the legend, not beside the robot


def statics_arrows(robot: Point, cables: Sequence[Sequence[Point]], env: Environment,
                   scale: float | None = None, load: tuple[Any, Any, str] | None = None
                   ) -> tuple[list[tuple[Point, Point]], str]:
    """Tension arrows at the robot and its static state (§III-A..C, :mod:`cablebot.core.statics`).

    Each taut cable pulls towards its bend nearest the robot; arrows are the non-negative
    tensions scaled so the largest is ``scale`` world units (default: 12% of the width).
    Without a balancing distribution (a boundary state) no arrows are drawn.  With a ``load``
    (``(Limits, mu, mode)``, the wrench layer's) the tensions are the ones that hold it within the
    winch limits (:func:`cablebot.core.hold`), the same the heat map and ``cablebot statics`` use.
    """

    targets = [c[1] for c in cables if len(c) >= 2]
    if len(targets) < 2:
        return [], ""
    if load is not None:
        return _load_arrows(robot, [c for c in cables if len(c) >= 2], env, scale, load)
    st = classify(robot, targets, env=env)
    label = st.state if not st.touching else "touching an obstacle"
    if st.tensions is None:
        return [], label + " (no balancing tensions)"
    return _scaled(robot, st.directions, st.tensions, scale or 0.12 * env.width), label


def _scaled(robot: Point, directions: Any, tensions: Sequence[float], longest: float) -> list[tuple[Point, Point]]:
    """One arrow per cable along its unit direction, the largest tension ``longest`` world units long."""
    k = longest / (max(tensions) or 1.0)
    arrows = [(robot, (float(e[0]) * f * k, float(e[1]) * f * k)) for e, f in zip(directions, tensions)]
    return [a for a in arrows if a[1] != (0.0, 0.0)]


def _load_arrows(robot: Point, cables: Sequence[Sequence[Point]], env: Environment, scale: float | None,
                 load: tuple[Any, Any, str]) -> tuple[list[tuple[Point, Point]], str]:
    """The arrows of :func:`statics_arrows` under a load: the tensions :func:`cablebot.core.hold` finds."""
    limits, mu, mode = load
    states = [CableState(i, tuple(c), polyline_length(c), 0.0, c[1]) for i, c in enumerate(cables)]
    h = hold(env, robot, states, limits, mu, mode)
    if h.tensions is None:
        return [], "load not held here"
    gaps = [(c[1][0] - robot[0], c[1][1] - robot[1]) for c in cables]
    directions = [(dx / n, dy / n) if (n := math.hypot(dx, dy)) > 0 else (0.0, 0.0) for dx, dy in gaps]
    return _scaled(robot, directions, h.tensions, scale or 0.12 * env.width), "holding the load"


def _workspace_line(s: Scene) -> str:
    if not s.anchors:
        return ""
    if not s.workspaces:
        return "no valid workspace with this L"
    if s.highlight is None or not 0 <= s.highlight < len(s.workspaces):
        return f"{len(s.workspaces)} valid workspaces"
    b = s.workspaces[s.highlight]
    words = " | ".join(str(w) or EMPTY for w in b.words)
    own = "  (the cables' own)" if s.highlight == s.own else ""
    name = "boundary" if s.scenario is not None else f"workspace #{s.highlight + 1}/{len(s.workspaces)}"
    return (f"{name}{own}   area {b.area:.0f}   "
            f"length {b.length:.1f}   words {words}")


STATES = {"interior": "robot interior: tensions balance",
          "boundary": "boundary state: cannot balance"}
"""The static states of §III-B in the legend's words."""


def legend(s: Scene, layers: frozenset[str] | set[str]) -> list[LegendItem]:
    """What each kind of mark in the picture means (only the kinds that are drawn)."""
    items: list[LegendItem] = []
    heat = "wrench" in layers and s.heat is not None
    if heat:  # first: a short panel keeps its first rows, and a heat map means nothing without its key
        items.extend(heat_legend(s.heat))
    if "workspaces" in layers and s.workspaces:
        if s.highlight is not None and not (heat and s.heat.fills):  # the heat map covers the chosen one
            items.append(("fill", over_white(HIGHLIGHT_FILL), "chosen workspace"))
        if len(s.workspaces) > 1:
            items.append(("fill", over_white(WORKSPACE_FILL), "other workspaces"))
    if "rays" in layers and s.environment.obstacles:
        items.append(("dashed", MUTED, "ray: crossing it writes a letter"))
    if "cables" in layers and s.cables:
        items.append(("arrow", CABLE_COLORS[1], "cable bi: robot to winch ci"))
    if "statics" in layers and s.statics:
        items.append(("arrow", FORCE, "tension, " + STATES.get(s.statics, s.statics)))
    if "tasks" in layers and s.tasks:
        items.append(("diamond", TASK, "task"))
        if s.tasks_done:
            items.append(("diamond", TASK_DONE, "task done"))
    if "tour" in layers and len(s.tour) >= 2:
        items.append(("dashed", TOUR, "tour (square: its start and end)"))
    if "robot" in layers and s.ghost is not None:
        items.append(("ring", ROBOT, "planned robot"))
    return items


def info_layout(s: Scene, layers: frozenset[str] | set[str],
                width: int) -> tuple[str, list[str], list[list[LegendItem]]]:
    """The workspace line, the status wrapped to the width, and the legend's rows."""
    head, status = _workspace_line(s), s.status
    if text_size(head, 20)[0] > width - 20 and "   words " in head:  # narrow: words go below
        head, words = head.split("   words ", 1)
        status = f"words {words}.  {status}"
    return head, wrap_px(status, STATUS_SIZE, width - 20), legend_rows(legend(s, layers), width - 20)


def info_fit(s: Scene, layers: frozenset[str] | set[str], size: tuple[int, int],
             share: float = 0.4) -> tuple[int, int]:
    """Status lines and legend rows for a picture: all of them, unless the panel would take
    more than ``share`` of the height (a thumbnail), then as many as fit, status first."""
    _head, lines, rows = info_layout(s, layers, size[0])
    n_lines, n_rows = max(1, len(lines)), len(rows)
    budget = int(share * size[1])
    if info_height(n_lines, n_rows) > budget:
        n_rows = min(n_rows, max(0, (budget - info_height(min(n_lines, 2), 0)) // ROW))
        n_lines = max(1, min(n_lines, (budget - info_height(0, n_rows)) // LINE))
    return n_lines, n_rows


TITLE_SIZES = (24, 22, 20, 18)
"""The title's text sizes, largest first: a long title is drawn smaller so that it fits its band."""


def title_size(title: str, width: float) -> int | None:
    """The largest of :data:`TITLE_SIZES` at which ``title`` fits ``width`` pixels; None if even
    the smallest does not (the window then shows the title in its side panel, issue 22)."""
    for size in TITLE_SIZES:
        if text_size(title, size)[0] <= width:
            return size
    return None


def _shortened(title: str, size: int, width: float) -> str:
    """A picture too narrow for its title (no side panel to show it in): the words that fit, then
    ``...``."""
    words = title.split()
    while len(words) > 1 and text_size(" ".join(words) + " ...", size)[0] > width:
        words.pop()
    return " ".join(words) + " ..."


def _draw_info(c: Canvas, s: Scene, layers: frozenset[str] | set[str]) -> None:
    w, h = c.view.size
    bottom = c.view.bottom
    c.panel((0, 0, w, 28), INFO_BG)
    if s.title:
        size = title_size(s.title, w - 20)
        title = s.title if size is not None else _shortened(s.title, TITLE_SIZES[-1], w - 20)
        c.text((10, 14), title, color=INK, size=size or TITLE_SIZES[-1], anchor="midleft", screen=True)
    c.panel((0, h - bottom, w, bottom), INFO_BG)
    head, lines, rows = info_layout(s, layers, w)
    c.text((10, h - bottom + 12), head,
           color=HIGHLIGHT_EDGE if s.workspaces else MUTED, size=20, anchor="midleft", screen=True)
    rows = rows[: max(0, (bottom - HEAD - 4 - LINE * min(len(lines), 2)) // ROW)]
    room = max(1, (bottom - HEAD - ROW * len(rows) - 4) // LINE)
    if len(lines) > room:  # only a window smaller than its text cuts it
        lines = [*lines[: room - 1], lines[room - 1] + " ..."]
    for i, line in enumerate(lines):
        c.text((10, h - bottom + HEAD - 2 + LINE * i), line, color=MUTED, size=STATUS_SIZE,
               anchor="midleft", screen=True)
    draw_legend(c, rows, h - bottom + HEAD - 8 + LINE * len(lines))
    if s.lesson:
        _draw_lesson(c, s)


def _draw_lesson(c: Canvas, s: Scene) -> None:
    """The lesson's step, prediction and feedback, wrapped into the panel under the title."""
    w = c.view.size[0]
    top = 28 + (PANEL if s.sketch is not None and not s.panels_outside else 0)  # under the sketch words drawn here
    lines = [part for line in s.lesson for part in wrap_px(line, 19, w - 20)][:LESSON_LINES]
    c.panel((0, top, w, LESSON_PANEL), (255, 250, 225, 240))
    for i, line in enumerate(lines):
        c.text((10, top + 12 + 19 * i), line, color=LESSON_INK if i else INK, size=19,
               anchor="midleft", screen=True)


def _draw_sketch(c: Canvas, s: Scene) -> None:
    if s.sketch is not None:
        draw_sketch(c, s.sketch, panel=not s.panels_outside)


_PAINTERS = {
    "workspaces": _draw_workspaces, "graph": _draw_graph, "rays": _draw_rays,
    "obstacles": _draw_obstacles, "tour": _draw_tour, "cables": _draw_cables,
    "anchors": _draw_anchors, "tasks": _draw_tasks, "robot": _draw_robot,
    "statics": _draw_statics, "sketch": _draw_sketch,
}


def _draw_backdrop(canvas: Canvas, scene: Scene, layers: frozenset[str] | set[str]) -> None:
    """The background, the room's rectangle and the workspaces layer."""
    canvas.clear(BACKGROUND)
    with canvas.layer("bounds"):
        env = scene.environment
        canvas.polygon([(0, 0), (env.width, 0), (env.width, env.height), (0, env.height)],
                       fill=(255, 255, 255), outline=BOUNDS, width=2)
    if "workspaces" in layers:
        with canvas.layer("workspaces"):
            _draw_workspaces(canvas, scene)
    if "wrench" in layers and scene.heat is not None:
        with canvas.layer("wrench"):
            draw_wrench_heat(canvas, scene.heat)


def draw_scene(canvas: Canvas, scene: Scene, layers: frozenset[str] | set[str] = DEFAULT_LAYERS,
               backdrop: Any = None) -> None:
    """Draw ``scene`` on ``canvas``, the chosen layers in their fixed bottom-to-top order.

    ``backdrop`` (a :class:`cablebot.sandbox.render.backdrop.Backdrop`, the app's) copies the bottom
    of the picture from the last frame when it is unchanged."""
    if backdrop is None:
        _draw_backdrop(canvas, scene, layers)
    else:
        backdrop.draw(canvas, scene, layers, lambda: _draw_backdrop(canvas, scene, layers))
    canvas.labels = scene_placer(canvas.view, scene, layers, CABLE_ARROWS, TOUR_ARROWS,
                                 clear_of=scenario_arrows(scene.scenario))
    for p, text in face_labels(scene.scenario):  # drawn over the scene afterwards: keep the labels off them
        canvas.labels.block(text_rect(canvas.view.to_screen(p), text, FACE_SIZE, padded=True))
    try:
        for name in LAYERS:
            if name in layers and name not in BACKDROP_LAYERS:
                with canvas.layer(name):
                    if name == "info":
                        _draw_info(canvas, scene, layers)
                    else:
                        _PAINTERS[name](canvas, scene)
    finally:
        canvas.labels = None
    if scene.scenario is not None or scene.drag_panel or scene.cable_panel:
        with canvas.layer("scenario"):
            draw_overlays(canvas, scene.scenario, scene.drag_panel or scene.cable_panel,
                          text=not scene.panels_outside)


def render_surface(scene: Scene, layers: frozenset[str] | set[str] = DEFAULT_LAYERS,
                   size: tuple[int, int] = (800, 800)) -> Any:
    """A new pygame surface with the scene drawn on it (no display needed)."""
    import pygame

    surface = pygame.Surface(size)
    n_lines, n_rows = info_fit(scene, layers, size)
    view = make_view(scene.environment, size, sketch=scene.sketch is not None,
                     status_lines=n_lines, legend_rows=n_rows, lesson=bool(scene.lesson))
    draw_scene(PygameCanvas(surface, view), scene, layers)
    return surface


def save_png(surface: Any, path: str | Path) -> Path:
    import pygame

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    pygame.image.save(surface, str(path))
    return path


def png_bytes(surface: Any) -> bytes:
    import io

    import pygame

    buf = io.BytesIO()
    pygame.image.save(surface, buf, "png")
    return buf.getvalue()
