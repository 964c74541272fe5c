"""Multi-task tours inside a workspace: the task-indicator augmented graph (paper §VI, Fig. 14, 15).

The robot starts at ``v_s`` with task indicator ``beta = 0...0`` and must reach ``v_g`` with
``beta = 1...1``; entering the vertex of task ``l`` sets bit ``l``.  States ``(v, beta)`` are
generated lazily over the workspace's graph, whose edges are the visibility-graph edges lying in
the workspace (for two points inside a workspace the shortest path inside it is the shortest path
in the class of §V-A, so restricting edges to the workspace is the paper's ``P(v, v', h(v' v''))``
rule, computed once per edge).

Two exact searches over it.  The default reduces the augmented graph to the tasks: one Dijkstra
per task gives the exact in-workspace distances between task vertices, and a vectorised Held-Karp
programme over them finds the best order (``O(M^2 2^M)``, 20 tasks in about 2 s).  The reference,
today's search kept as ``method="reference"``, is A* over ``(v, beta)`` with the admissible,
consistent heuristic ``max(d(v, goal), max over unfinished tasks t of d(v, t) + d(t, goal))``
and an MST bound; it expands a small fraction of the ``|V| 2^M`` states but its heap grows to GBs
beyond 16 tasks.  Both give the same length.

>>> from cablebot.core.environment import Environment
>>> from shapely.geometry import box
>>> env = Environment(10, 10)
>>> g = workspace_graph(env, box(0, 0, 10, 10), [(5, 5), (1, 1), (9, 1), (5, 9)])
>>> t = tour_search(g, 0, 0, [1, 2, 3]); t.order, round(t.length, 4)
((2, 1, 0), 26.6011)
"""

from __future__ import annotations

import heapq
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from .environment import Environment
from .errors import CablebotError, NoPathError
from .geometry import Point, as_point
from .motion import CableState, Sample, WorkspaceMotion
from .rerig import Rerig, cable_words, choose_workspace, rerig, tour_workspace
from .visibility import VisibilityGraph
from .workspace_graph import OutsideWorkspaceError, WorkspaceGraph, dijkstra, dijkstra_tree, workspace_graph

Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

__all__ = [
    "CableState", "Sample", "TourPlan", "TourResult", "WorkspaceGraph", "workspace_graph",
    "tour_search", "held_karp", "TOUR_METHODS", "plan_tour", "choose_workspace",
    "DEFAULT_SPEED", "DEFAULT_DT", "MAX_TASKS", "MAX_SAMPLES", "Rerig",
]

DEFAULT_SPEED = 40.0
"""Robot speed in level units per second."""
DEFAULT_DT = 0.1
"""Time step of the cable samples, in seconds."""
MAX_TASKS = 20
"""More tasks than this would need ``|V| 2^M`` memory beyond any interactive use."""
MAX_SAMPLES = 100_000
"""At most this many samples along a tour (length / (speed * dt)); each holds every cable."""
_TABLE_LIMIT = 1 << 21  # precompute the heuristic's task bounds when |V| 2^M is at most this


@dataclass(frozen=True)
class TourResult:
    """An optimal tour over a :class:`WorkspaceGraph`."""

    order: tuple[int, ...]
    length: float
    vertices: tuple[int, ...]
    points: tuple[Point, ...]
    expanded: int


@dataclass(frozen=True)
class TourPlan:
    """A tour with its cable samples (§V-B, §VI).

    ``workspace`` is the index of ``boundary`` in the list the tour chose from (``level_workspaces``
    order, 0-based; ``None`` when the cables' own workspace is not in that list).  ``rerig`` lists
    the cables whose class at the tour's start differs from the level's cables (empty in the
    cables' own workspace, and for a level without cables).

    Parameters
    ----------
    workspace : int or None
        0-based index of ``boundary`` in the list the tour chose from; ``None`` when not in it.
    boundary : Boundary
        The workspace toured in.
    order : tuple of int
        The tasks in visiting order, as 0-based indices into the level's tasks.
    length : float
        The tour's length (level units).
    path : tuple of (float, float)
        The tour's polyline, robot -> tasks -> goal (repeated points dropped).
    samples : tuple of Sample
        The robot and every cable, every ``dt`` seconds along ``path``.
    expanded : int
        States the tour search counted (finite Held-Karp states, or states popped by the reference).
    rerig : tuple of Rerig
        The cables whose class at the tour's start differs from the level's cables.

    Examples
    --------
    >>> from cablebot.core import level_workspaces, load_level, plan_tour
    >>> level = load_level("one-square")
    >>> plan = plan_tour(level, boundaries=level_workspaces(level), dt=1.0)
    >>> plan.workspace, plan.order, round(plan.length, 3), plan.rerig
    (0, (1, 0), 240.0, ())
    >>> plan.path[:2], len(plan.samples), plan.samples[-1].t
    (((100.0, 40.0), (160.0, 40.0)), 7, 6.0)
    """

    workspace: int | None
    boundary: Any
    order: tuple[int, ...]
    length: float
    path: tuple[Point, ...]
    samples: tuple[Sample, ...]
    expanded: int
    rerig: tuple[Rerig, ...] = ()


def _mst(nodes: Sequence[int], dist: Sequence[Sequence[float]]) -> float:
    """Weight of a minimum spanning tree over ``nodes`` (Prim; ``dist[a][b]`` key-point distances)."""
    if len(nodes) < 2:
        return 0.0
    best = {u: dist[nodes[0]][u] for u in nodes[1:]}
    total = 0.0
    while best:
        u = min(best, key=best.__getitem__)
        total += best.pop(u)
        for w in best:
            if dist[u][w] < best[w]:
                best[w] = dist[u][w]
    return total


class _Heuristic:
    """Consistent lower bounds on the rest of a tour from ``(v, beta)`` (memoised).

    ``max`` of two bounds, each consistent: ``max_t d(v, t) + d(t, goal)`` over unfinished tasks
    ``t``, and ``min_u d(v, u) + MST(U + goal)`` over the unfinished set ``U`` -- a tour's rest is
    a first edge plus a spanning path of ``U + goal``.
    """

    def __init__(self, dist_task: list[list[float]], to_goal: list[float], tasks: Sequence[int], goal: int) -> None:
        self.m = len(tasks)
        self.rows = np.asarray([*dist_task, to_goal], float).reshape(self.m + 1, -1)
        self.key_dist = [[float(row[v]) for v in (*tasks, goal)] for row in self.rows]
        self.to_goal = np.asarray([self.key_dist[t][self.m] for t in range(self.m)], float)
        self.by_mask: dict[int, list[float]] = {}
        self.far: Array | None = None
        self.near: Array | None = None
        if (1 << self.m) * self.rows.shape[1] <= _TABLE_LIMIT:
            self.far, self.near = self._tables()

    def __call__(self, v: int, mask: int) -> float:
        row = self.by_mask.get(mask)
        if row is None:
            row = self.by_mask[mask] = self._vertices(mask)
        return row[v]

    def _tables(self) -> tuple[Array, Array]:
        """Both vertex bounds' task parts for every task indicator at once (one pass per task)."""
        masks = np.arange(1 << self.m)
        goal_row = self.rows[self.m]
        far = np.tile(goal_row, (len(masks), 1))
        near = far.copy()
        for t in range(self.m):
            sel = (masks >> t & 1) == 0  # task t unfinished
            far[sel] = np.maximum(far[sel], self.rows[t] + self.to_goal[t])
            near[sel] = np.minimum(near[sel], self.rows[t])
        return far, near

    def _vertices(self, mask: int) -> list[float]:
        """The bound at every vertex for one task indicator (numpy over the vertices)."""
        open_ = [t for t in range(self.m) if not mask >> t & 1]
        tree = _mst([*open_, self.m], self.key_dist)
        if self.far is not None and self.near is not None:
            return np.maximum(self.far[mask], self.near[mask] + tree).tolist()  # type: ignore[no-any-return]
        goal_row = self.rows[self.m]
        val, near = goal_row, goal_row
        if open_:
            a = self.rows[open_]
            val = np.maximum(val, (a + self.to_goal[open_, None]).max(axis=0))
            near = np.minimum(near, a.min(axis=0))
        return np.maximum(val, near + tree).tolist()  # type: ignore[no-any-return]


def _prepare(
    graph: WorkspaceGraph, start: int, goal: int, tasks: Sequence[int]
) -> tuple[list[int], list[list[float]], list[float]]:
    """Task bits per vertex and exact distances to every task and the goal; reachability checks."""
    m = len(tasks)
    if m > MAX_TASKS:
        raise CablebotError(f"{m} tasks: at most {MAX_TASKS} are supported")
    adj = graph.adjacency
    bits = [0] * len(adj)
    for t, v in enumerate(tasks):
        bits[v] |= 1 << t
    dist_task = [dijkstra(adj, v) for v in tasks]
    to_goal = dijkstra(adj, goal)
    unreachable = [t for t in range(m) if math.isinf(dist_task[t][start])]
    if unreachable or math.isinf(to_goal[start]):
        what = ("tasks " + ", ".join(f"t{t + 1}" for t in unreachable)) if unreachable else "the goal"
        raise NoPathError(f"{what} cannot be reached inside the workspace")
    return bits, dist_task, to_goal


TOUR_METHODS = ("held-karp", "reference")
"""``held-karp``: the DP over in-workspace distances (default); ``reference``: the augmented-graph A*."""


def tour_search(
    graph: WorkspaceGraph, start: int, goal: int, tasks: Sequence[int], *, heuristic: bool = True,
    method: str = "held-karp",
) -> TourResult:
    """The shortest walk from ``start`` to ``goal`` through every task vertex (§VI, exact).

    ``method="held-karp"`` runs a vectorised Held-Karp programme over the exact in-workspace
    distances between the task vertices (one Dijkstra per task; ``O(M^2 2^M)`` time and
    ``M 2^M`` floats: 168 MB at 20 tasks); ``expanded`` counts its finite states.
    ``method="reference"`` is the A* over the task-indicator augmented graph ``(v, beta)`` of
    §VI (plain Dijkstra with ``heuristic=False``); ``expanded`` counts the states popped.  Both
    are exact and return the same length.  Raises :class:`NoPathError` when some task or the
    goal cannot be reached.

    Parameters
    ----------
    graph : WorkspaceGraph
        The workspace's graph (:func:`workspace_graph`).
    start, goal : int
        Vertex ids of the tour's start and end.
    tasks : sequence of int
        Vertex ids of the tasks (at most :data:`MAX_TASKS`).
    heuristic : bool
        ``method="reference"`` only: A* (default) or plain Dijkstra.
    method : {"held-karp", "reference"}
        Which exact search runs.

    Returns
    -------
    TourResult
        The task order (indices into ``tasks``), the length, and the walk's vertices and points.

    Raises
    ------
    NoPathError
        Some task or the goal cannot be reached inside the workspace.
    CablebotError
        Too many tasks, or an unknown ``method``.

    Examples
    --------
    >>> from shapely.geometry import box
    >>> from cablebot.core import Environment, Obstacle, tour_search
    >>> from cablebot.core.tour import workspace_graph
    >>> env = Environment(10, 10, (Obstacle.make("a", [(4, 4), (6, 4), (6, 6), (4, 6)], (5, 5)),))
    >>> g = workspace_graph(env, box(0, 0, 10, 10).difference(box(4, 4, 6, 6)), [(5, 1), (5, 9), (1, 5), (9, 5)])
    >>> start, *tasks = g.query
    >>> tour = tour_search(g, start, start, tasks)
    >>> tour.order, round(tour.length, 3), tour.points[:3]
    ((2, 0, 1), 22.627, ((5.0, 1.0), (9.0, 5.0), (5.0, 9.0)))
    >>> round(tour_search(g, start, start, tasks, method="reference").length, 3)
    22.627
    """
    if method == "held-karp":
        return _held_karp_search(graph, start, goal, tasks)
    if method == "reference":
        return _augmented_search(graph, start, goal, tasks, heuristic)
    raise CablebotError(f"unknown tour method {method!r}: choose one of {', '.join(TOUR_METHODS)}")


def _augmented_search(
    graph: WorkspaceGraph, start: int, goal: int, tasks: Sequence[int], heuristic: bool
) -> TourResult:
    """Today's reference: A* over ``(v, beta)`` with the consistent bounds of :class:`_Heuristic`."""
    m = len(tasks)
    adj = graph.adjacency
    bits, dist_task, to_goal = _prepare(graph, start, goal, tasks)
    h = _Heuristic(dist_task, to_goal, tasks, goal) if heuristic else (lambda v, mask: 0.0)
    n, full = len(adj), (1 << m) - 1
    # a state (v, beta) is the int beta * n + v: cheaper to hash than a tuple
    s0 = bits[start] * n + start
    best = {s0: 0.0}
    parent: dict[int, int] = {s0: -1}
    counter = itertools.count()
    heap = [(h(start, bits[start]), next(counter), 0.0, s0)]
    done: set[int] = set()
    target = full * n + goal
    while heap:
        _, _, cost, key = heapq.heappop(heap)
        if key in done:
            continue
        done.add(key)
        if key == target:
            return _result(graph, parent, key, cost, tasks, len(done))
        mask, v = divmod(key, n)
        for w, ln in adj[v]:
            nmask = mask | bits[w]
            nkey = nmask * n + w
            nc = cost + ln
            if nc < best.get(nkey, math.inf):
                best[nkey] = nc
                parent[nkey] = key
                heapq.heappush(heap, (nc + h(w, nmask), next(counter), nc, nkey))
    raise NoPathError("no tour visits every task inside the workspace")


def _key_trees(
    graph: WorkspaceGraph, start: int, goal: int, tasks: Sequence[int]
) -> tuple[list[int], dict[int, tuple[list[float], list[int]]]]:
    """Distinct task vertices and a shortest-path tree rooted at each of them and at the goal."""
    if len(tasks) > MAX_TASKS:
        raise CablebotError(f"{len(tasks)} tasks: at most {MAX_TASKS} are supported")
    keys = list(dict.fromkeys(tasks))
    trees = {v: dijkstra_tree(graph.adjacency, v) for v in (*keys, goal)}
    unreachable = [t for t, v in enumerate(tasks) if math.isinf(trees[v][0][start])]
    if unreachable or math.isinf(trees[goal][0][start]):
        what = ("tasks " + ", ".join(f"t{t + 1}" for t in unreachable)) if unreachable else "the goal"
        raise NoPathError(f"{what} cannot be reached inside the workspace")
    return keys, trees


def _popcount_layers(k: int) -> list[IntArray]:
    """The subsets of ``k`` keys as bit masks, grouped by size (index = size)."""
    masks = np.arange(1 << k)
    pop = np.zeros(1 << k, np.int64)
    for j in range(k):
        pop += masks >> j & 1
    order = np.argsort(pop, kind="stable")
    return np.split(order, np.cumsum(np.bincount(pop, minlength=k + 1))[:-1])


def held_karp(d: Array, first: Array, last: Array) -> tuple[float, list[int]]:
    """Shortest walk start -> every key once -> goal over key distances (Held & Karp, 1962).

    ``d[i, j]`` is the distance between keys ``i`` and ``j``, ``first[j]`` from the start to key
    ``j``, ``last[i]`` from key ``i`` to the goal.  ``dp[j, mask]``, the shortest walk from the
    start through the keys of ``mask`` ending at ``j``, is filled one subset size at a time, each
    size and end key as one numpy reduction.  Returns the length and the key order.

    >>> d = np.array([[0.0, 1.0, 5.0], [1.0, 0.0, 1.0], [5.0, 1.0, 0.0]])
    >>> held_karp(d, np.array([0.0, 1.0, 5.0]), np.array([5.0, 1.0, 0.0]))
    (2.0, [0, 1, 2])
    """
    k = len(first)
    if k == 0:
        raise ValueError("held_karp needs at least one key")
    one = 1 << np.arange(k)
    dp = np.full((k, 1 << k), np.inf)  # one row per end key: the gathers below read long rows
    dp[np.arange(k), one] = first
    for layer in _popcount_layers(k)[2:]:
        for j in range(k):
            sel = layer[(layer >> j & 1) == 1]
            prev = sel ^ one[j]
            best = np.full(len(sel), np.inf)
            for i in range(k):
                if i != j:
                    np.minimum(best, dp[i, prev] + d[i, j], out=best)
            dp[j, sel] = best
    mask = (1 << k) - 1
    total = dp[:, mask] + last
    j = int(np.argmin(total))
    length, seq = float(total[j]), [j]
    while mask != one[j]:
        mask ^= int(one[j])
        j = int(np.argmin(dp[:, mask] + d[:, j]))
        seq.append(j)
    return length, seq[::-1]


def _held_karp_search(graph: WorkspaceGraph, start: int, goal: int, tasks: Sequence[int]) -> TourResult:
    """Held-Karp over the in-workspace distances, then the walk along the shortest-path trees."""
    keys, trees = _key_trees(graph, start, goal, tasks)
    k = len(keys)
    if k:
        d = np.array([[trees[b][0][a] for b in keys] for a in keys], float).reshape(k, k)
        first = np.array([trees[b][0][start] for b in keys], float)
        last = np.array([trees[goal][0][a] for a in keys], float)
        length, seq = held_karp(d, first, last)
    else:
        length, seq = trees[goal][0][start], []
    stops = [start, *(keys[i] for i in seq), goal]
    vertices = [start]
    for a, b in itertools.pairwise(stops):
        pred = trees[b][1]
        while a != b:
            a = pred[a]
            vertices.append(a)
    order = _first_visits(vertices, tasks)
    return TourResult(order, length, tuple(vertices), tuple(graph.points[v] for v in vertices), k << max(k - 1, 0))


def _first_visits(vertices: Sequence[int], tasks: Sequence[int]) -> tuple[int, ...]:
    """Task indices in the order the walk first reaches their vertices (ties by index)."""
    at: dict[int, list[int]] = {}
    for t, v in enumerate(tasks):
        at.setdefault(v, []).append(t)
    order: list[int] = []
    for v in vertices:
        order.extend(at.pop(v, ()))
    return tuple(order)


def _result(
    graph: WorkspaceGraph, parent: dict[int, int], key: int, cost: float, tasks: Sequence[int], expanded: int
) -> TourResult:
    n = len(graph.adjacency)
    chain: list[tuple[int, int]] = []
    k = key
    while k >= 0:
        mask, v = divmod(k, n)
        chain.append((v, mask))
        k = parent[k]
    chain.reverse()
    order: list[int] = []
    seen = 0
    for _, mask in chain:
        new = mask & ~seen
        order.extend(t for t in range(len(tasks)) if new >> t & 1)
        seen |= mask
    vertices = tuple(v for v, _ in chain)
    return TourResult(tuple(order), cost, vertices, tuple(graph.points[v] for v in vertices), expanded)


def _outside(motion: WorkspaceMotion, points: Sequence[Point]) -> list[int]:
    return [i for i, p in enumerate(points) if not motion.contains(p)]


def _check_inside(
    motion: WorkspaceMotion, boundary: Any, k: int | None, points: tuple[Point, Point, Sequence[Point]]
) -> None:
    """The user's own points in the chosen workspace, in the user's numbering (#K, t1, ...)."""
    start, end, tasks = points
    label = _label(k)
    pinched = "" if getattr(boundary, "connected", True) else "; it is pinched into separate faces"
    for what, p in (("the robot", start), ("the goal", end)):
        if not motion.contains(p):
            raise OutsideWorkspaceError(f"{what} ({p[0]:g}, {p[1]:g}) is outside {label}{pinched}")
    bad = _outside(motion, tasks)
    if bad:
        listed = ", ".join(f"t{i + 1} ({tasks[i][0]:g}, {tasks[i][1]:g})" for i in bad)
        raise OutsideWorkspaceError(
            f"task{'s' if len(bad) > 1 else ''} {listed} {'are' if len(bad) > 1 else 'is'} outside {label}"
            f"{pinched}; `cablebot workspaces --cover-tasks` lists the workspaces holding every task")


def _cable_trouble(motion: WorkspaceMotion, exc: Exception) -> str:
    """Why the cables cannot follow, in terms of winches and cables rather than graph points."""
    lost = [i for i, a in enumerate(motion.anchors) if not motion.contains(a)]
    if lost:
        names = ", ".join(f"c{i + 1} ({motion.anchors[i][0]:g}, {motion.anchors[i][1]:g})" for i in lost)
        return (f"winch {names} {'lie' if len(lost) > 1 else 'lies'} outside the region its boundary "
                "encloses (the boundary runs there twice, enclosing nothing)")
    return f"a cable cannot reach the robot inside the workspace ({exc})"


def _motion(env: Environment, boundary: Any, graph: VisibilityGraph | None = None) -> WorkspaceMotion:
    return WorkspaceMotion.of(env, boundary, graph)


def _check_request(level: Any, speed: float, dt: float) -> None:
    if level.robot is None:
        raise CablebotError(f"level {level.name!r} has no robot (start) position")
    if len(level.tasks) > MAX_TASKS:
        raise CablebotError(f"{len(level.tasks)} tasks: a tour visits at most {MAX_TASKS} (its search keeps "
                            "|V| 2^M states); raise cablebot.core.tour.MAX_TASKS to try more")
    if not (math.isfinite(speed) and speed > 0 and math.isfinite(dt) and dt > 0):
        raise CablebotError(f"speed and dt must be positive finite numbers, got {speed!r} and {dt!r}")


def plan_tour(
    level: Any,
    *,
    workspace: int | None = None,
    goal: Sequence[float] | None = None,
    speed: float = DEFAULT_SPEED,
    dt: float = DEFAULT_DT,
    boundaries: Sequence[Any] | None = None,
) -> TourPlan:
    """Plan the level's tour: from ``level.robot`` through every task to ``goal`` (§V-B, §VI).

    The tour keeps the cables' classes: a level with cables tours in the workspace its cables
    define (§IV-A) unless ``workspace`` names another one; then :attr:`TourPlan.rerig` lists the
    cables that start the tour in another class.  A level without cables has no class to keep:
    the largest workspace holding the robot, the goal and every task is used.

    Parameters
    ----------
    level : Level
        The scene, with its robot, tasks and (optionally) cables.
    workspace : int, optional
        A 0-based index into ``boundaries`` (``--workspace K`` is index ``K - 1``): tour there,
        re-rigging the cables if its classes differ from theirs.
    goal : (float, float), optional
        Where the tour ends (default: back at the robot's start).
    speed : float
        Robot speed in level units per second (default :data:`DEFAULT_SPEED`).
    dt : float
        Seconds between the cable samples (default :data:`DEFAULT_DT`).
    boundaries : sequence of Boundary, optional
        The workspaces to choose from (default ``level_workspaces(level)``, largest first);
        the cables' own workspace need not be among them.

    Returns
    -------
    TourPlan
        The order of the tasks, the path, the cable samples and the re-rig (if any).

    Raises
    ------
    TasksOutsideError
        The cables' own workspace does not hold every task (or the goal); the message names
        them (``t3 (40, 150)``) and that workspace.
    OutsideWorkspaceError
        The chosen workspace does not hold the robot, the goal or some task.
    CablebotError
        No robot, too many tasks, bad ``speed`` / ``dt``, or a tour needing too many samples.

    Examples
    --------
    >>> from cablebot.core import load_level
    >>> plan = plan_tour(load_level("one-square"), dt=1.0)
    >>> plan.workspace is None, plan.rerig, [t + 1 for t in plan.order]
    (True, (), [2, 1])
    """
    _check_request(level, speed, dt)
    start = as_point(level.robot)
    end = as_point(goal) if goal is not None else start
    tasks = [as_point(t) for t in level.tasks]
    k, boundary = tour_workspace(level, workspace, boundaries, [start, end, *tasks])
    env = level.environment
    motion = _motion(env, boundary)
    _check_inside(motion, boundary, k, (start, end, tasks))
    wg = workspace_graph(env, motion.polygon, [start, end, *tasks])
    tour = tour_search(wg, wg.query[0], wg.query[1], wg.query[2:])
    path = _dedupe(tour.points)
    steps = tour.length / (speed * dt)
    label = _label(k)
    if steps > MAX_SAMPLES:
        raise CablebotError(
            f"the tour ({tour.length:g} long) at speed {speed:g} sampled every {dt:g} needs {steps:.3g} samples, "
            f"more than {MAX_SAMPLES}: raise the speed or dt (or cablebot.core.tour.MAX_SAMPLES)")
    try:
        samples = motion.samples(path, speed, dt)
    except (OutsideWorkspaceError, NoPathError) as exc:
        raise CablebotError(f"{label} cannot drive the cables along the tour: "
                            f"{_cable_trouble(motion, exc)}") from None
    first = [c.word for c in (samples[0].cables if samples else motion.cables_at(start))]  # robot -> anchor
    return TourPlan(k, boundary, tour.order, tour.length, path, samples, tour.expanded,
                    rerig(cable_words(level), first))


def _label(k: int | None) -> str:
    """How a person names the tour's workspace (from 1)."""
    return "the cables' own workspace" if k is None else f"workspace #{k + 1} (--workspace {k + 1})"


def _dedupe(points: Sequence[Point]) -> tuple[Point, ...]:
    out = [points[0]]
    for p in points[1:]:
        if p != out[-1]:
            out.append(p)
    return tuple(out)
