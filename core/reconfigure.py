"""Workspaces under moving obstacles: stages, deformed boundaries, expected area (paper §IV-C).

A :class:`~cablebot.core.level.Scenario` moves obstacles simultaneously over ``t`` in ``[0, 1]`` along
waypoints (straight legs at constant velocity).  :func:`motion_stages` finds, exactly, the
ordered events at which h-signatures change (see :mod:`cablebot.core.revision`): a representative point
crossing another obstacle's ray, and a ray sweeping over a fixed point (an anchor).
:func:`deform` revises each path of a boundary through those stages, ``R_j`` of Eq. (1), and
searches the shortest paths in the revised classes in the moved environment (Eq. (2)); it also
gives each cable's maximum length (§IV-C-4).  :func:`expectations` ranks boundaries by their
expected area ``E(omega_m) = sum_j A(P_j(omega_m)) p_j`` (§IV-C-3).

The stages themselves are found exactly, ties included, in :mod:`cablebot.core.stages`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from .boundary import Boundary, make_boundary
from .environment import Environment
from .errors import InvalidLevelError, NoPathError
from .freegroup import Word
from .geometry import Point, as_point
from .level import Level, Scenario
from .revision import Stage, stage_history
from .search import HomotopyPath, shortest_in_class
from .stages import check_scenario, motion_stages
from .visibility import VisibilityGraph

__all__ = [
    "motion_stages", "Configuration", "Expectation", "deform", "current_configuration",
    "max_cable_lengths", "expectations", "best_expectation", "level_expectations",
]



# ---------------------------------------------------------------------------------- deformation

@dataclass(frozen=True)
class Configuration:
    """One obstacle configuration's workspace: the (deformed) boundary and its cable lengths.

    ``history[k]`` lists the words of all paths after stage ``k`` (Table I's rows); the current
    configuration has no stages and probability ``None``.

    Parameters
    ----------
    name : str
        The scenario's name (``"current"`` for the unmoved configuration).
    probability : float or None
        The scenario's probability; ``None`` for the current configuration.
    environment : Environment
        The obstacles at the end of the motion (unmoved for the current configuration).
    stages : tuple of Stage
        The motion's stages (:class:`Crossing` or :class:`Sweep`), in time order (§IV-C-2).
    history : tuple of tuple of Word
        ``history[k]``: every path's word after stage ``k`` (Table I's rows).
    boundary : Boundary
        The shortest paths in the revised classes, in the moved environment (Eq. (2)).
    cable_lengths : tuple of float
        Each cable's maximum length over the workspace (§IV-C-4); empty when not computed.

    Examples
    --------
    >>> from cablebot.core import level_expectations, load_level
    >>> [e], _ = level_expectations(load_level("paper-fig10"))
    >>> p1 = e.scenarios[0]
    >>> p1.name, p1.probability, p1.area, [str(s) for s in p1.stages]
    ('P1', 0.5, 11612.5, ['a along b^-1', 'a along g^-1'])
    >>> [str(w) for w in p1.history[-1]], e.current.probability  # Table I's last row for P1
    (['b^-1 g^-1 a g b', 'b^-1 g^-1 a^-1', 'g b g^-1', 'g'], None)
    """

    name: str
    probability: float | None
    environment: Environment
    stages: tuple[Stage, ...]
    history: tuple[tuple[Word, ...], ...]
    boundary: Boundary
    cable_lengths: tuple[float, ...] = field(default=())

    @property
    def words(self) -> tuple[Word, ...]:
        return self.boundary.words

    @property
    def area(self) -> float:
        return self.boundary.area


class _Searcher:
    """Shortest paths between anchors in one environment, cached by ``(i, j, word)``."""

    def __init__(self, env: Environment, anchors: Sequence[Point]) -> None:
        self.graph = VisibilityGraph(env, anchors)
        self.ids = [self._vertex(a) for a in anchors]
        self.cache: dict[tuple[int, int, Word], HomotopyPath] = {}

    def _vertex(self, a: Point) -> int:
        v = self.graph.find(a)
        if v is None:
            raise NoPathError(f"anchor {a} is not a vertex of the visibility graph")
        return v

    def path(self, i: int, j: int, word: Word) -> HomotopyPath:
        key = (i, j, word)
        if key not in self.cache:
            self.cache[key] = shortest_in_class(self.graph, self.ids[i], self.ids[j], word)
        return self.cache[key]


def _cable_lengths(search: _Searcher, words: Sequence[Word]) -> tuple[float, ...]:
    n = len(words)
    out = []
    for i in range(n):
        best, w = 0.0, Word()
        for step in range(1, n):
            j = (i + step) % n
            w = w * words[(j - 1) % n]
            best = max(best, search.path(i, j, w).length)
        out.append(best)
    return tuple(out)


def max_cable_lengths(
    env: Environment, anchors: Sequence[Sequence[float]], words: Sequence[Word | str]
) -> tuple[float, ...]:
    """Each cable's maximum length over the workspace (§IV-C-4).

    Cable ``i`` is longest when the robot sits at another anchor ``c_j``: the shortest path
    ``c_i -> c_j`` in the class ``h(tau_i) h(tau_i+1) ... h(tau_j-1)`` (indices mod n) of the
    boundary words.  For a null-homotopic boundary the class is the same both ways round.

    Parameters
    ----------
    env : Environment
        The room and its obstacles.
    anchors : sequence of (float, float)
        The winches, in order along the walls.
    words : sequence of Word or str
        The boundary's words, ``words[i]`` for the side ``c_i -> c_i+1``.

    Returns
    -------
    tuple of float
        Each cable's maximum length, in anchor order.

    Examples
    --------
    >>> from cablebot.core.environment import Environment
    >>> corners = [(0, 0), (0, 10), (10, 10), (10, 0)]
    >>> [round(x, 3) for x in max_cable_lengths(Environment(10, 10), corners, ["", "", "", ""])]
    [14.142, 14.142, 14.142, 14.142]
    """
    pts = [as_point(a) for a in anchors]
    ws = [Word.parse(w) if isinstance(w, str) else w for w in words]
    return _cable_lengths(_Searcher(env, pts), ws)


def _configuration(
    name: str,
    probability: float | None,
    search: _Searcher,
    stages: Sequence[Stage],
    history: Sequence[tuple[Word, ...]],
    words: Sequence[Word],
    cables: bool,
) -> Configuration:
    n = len(words)
    try:
        paths = [search.path(i, (i + 1) % n, words[i]) for i in range(n)]
        lengths = _cable_lengths(search, words) if cables else ()
    except NoPathError as exc:
        raise NoPathError(f"configuration {name!r}: {exc}") from None
    return Configuration(
        name, probability, search.graph.env, tuple(stages), tuple(history), make_boundary(paths), lengths
    )


def _revised(words: Sequence[Word], stages: Sequence[Stage]) -> list[tuple[Word, ...]]:
    """Table I: each path's word after every stage (path ``k`` runs from anchor k to k+1)."""
    n = len(words)
    per_path = [stage_history(words[k], stages, start=k, end=(k + 1) % n) for k in range(n)]
    return [tuple(per_path[k][s] for k in range(n)) for s in range(len(stages))]


def deform(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    words: Sequence[Word | str],
    scenario: Scenario,
    *,
    cables: bool = True,
    search: _Searcher | None = None,
) -> Configuration:
    """The boundary ``P_j(omega_m)`` of Eq. (2): revise each path's word through the scenario's
    stages, then take the shortest path in each revised class in the moved environment.

    ``words[k]`` is the word of the path from anchor ``k`` to anchor ``k + 1`` (mod n).  With
    ``cables`` the maximum cable lengths (§IV-C-4) are computed too.  (``search`` is an
    internal cache of the moved environment's graph, shared by :func:`expectations`.)

    Parameters
    ----------
    env : Environment
        The obstacles before the motion.
    anchors : sequence of (float, float)
        The winches, in order along the walls.
    words : sequence of Word or str
        The boundary's words.
    scenario : Scenario
        The motion.
    cables : bool
        Also compute the maximum cable lengths.
    search : optional
        Internal: a cache of the moved environment's graph.

    Returns
    -------
    Configuration
        The stages, revised words, deformed paths and area.

    Examples
    --------
    >>> from cablebot.core.environment import Environment, Obstacle
    >>> env = Environment(200, 200, (Obstacle.make("a", [(40, 120), (60, 120), (60, 140), (40, 140)], (50, 130)),
    ...                              Obstacle.make("b", [(120, 40), (140, 40), (140, 60), (120, 60)], (130, 50))))
    >>> corners = [(0, 0), (0, 200), (200, 200), (200, 0)]
    >>> c = deform(env, corners, ["a", "a^-1 b^-1", "", "b"], Scenario("right", 1.0, {"a": ((100.0, 0.0),)}))
    >>> [str(s) for s in c.stages], [str(w) for w in c.words], c.area
    (['a along b^-1'], ['b^-1 a b', 'b^-1 a^-1', '(empty)', 'b'], 15800.0)
    """
    pts = [as_point(a) for a in anchors]
    ws = [Word.parse(w) if isinstance(w, str) else w for w in words]
    stages = motion_stages(env, scenario, pts)
    history = _revised(ws, stages)
    final = history[-1] if history else tuple(ws)
    if search is None:
        search = _Searcher(env.moved(scenario.final_offsets()), pts)
    return _configuration(scenario.name, scenario.probability, search, stages, history, final, cables)


def current_configuration(
    env: Environment, anchors: Sequence[Sequence[float]], words: Sequence[Word | str], *, cables: bool = True
) -> Configuration:
    """The boundary of ``words`` in the unmoved environment, as a :class:`Configuration`."""
    pts = [as_point(a) for a in anchors]
    ws = [Word.parse(w) if isinstance(w, str) else w for w in words]
    return _configuration("current", None, _Searcher(env, pts), (), (), ws, cables)


# ---------------------------------------------------------------------------------- expectation

@dataclass(frozen=True)
class Expectation:
    """A boundary, its deformations in every scenario, and its expected area (§IV-C-3).

    Parameters
    ----------
    current : Configuration
        The boundary in the unmoved environment.
    scenarios : tuple of Configuration
        Its deformation in each scenario, with the scenario's probability.

    Examples
    --------
    >>> from cablebot.core import level_expectations, load_level
    >>> [e], _ = level_expectations(load_level("paper-fig10"))
    >>> e.current.area, [c.area for c in e.scenarios], e.expected_area  # 0.5, 0.3 and 0.2 likely
    (16200.0, [11612.5, 14150.0, 13700.0], 12791.25)
    >>> [round(x, 1) for x in e.max_cable_lengths]
    [433.6, 483.8, 421.4, 483.8]
    """

    current: Configuration
    scenarios: tuple[Configuration, ...]

    @property
    def expected_area(self) -> float:
        return sum(c.area * (c.probability or 0.0) for c in self.scenarios)

    @property
    def max_cable_lengths(self) -> tuple[float, ...]:
        """Each cable's maximum length over the current and all potential configurations."""
        rows = [c.cable_lengths for c in (self.current, *self.scenarios) if c.cable_lengths]
        return tuple(max(col) for col in zip(*rows, strict=True)) if rows else ()

    def sort_key(self) -> tuple[float, float, tuple[str, ...]]:
        """Largest expectation first, then the boundary order of :meth:`Boundary.sort_key`."""
        return (-round(self.expected_area, 6), *self.current.boundary.sort_key()[1:])


def expectations(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    boundaries: Iterable[Sequence[Word | str] | Boundary],
    scenarios: Sequence[Scenario],
    *,
    cables: bool = True,
) -> list[Expectation]:
    """Every boundary's deformations and expected area, largest expectation first (§IV-C-3).

    ``boundaries`` are :class:`Boundary` objects or word lists.  One visibility graph is built
    per configuration and shortest paths are shared between boundaries.

    Parameters
    ----------
    env : Environment
        The obstacles before the motion.
    anchors : sequence of (float, float)
        The winches, in order along the walls.
    boundaries : iterable of Boundary or of word lists
        The boundaries to evaluate.
    scenarios : sequence of Scenario
        The potential motions, with probabilities summing to 1.
    cables : bool
        Also compute the maximum cable lengths.

    Returns
    -------
    list of Expectation
        Largest expectation first.

    Raises
    ------
    InvalidLevelError
        No scenario given.
    CablebotError
        A revised class has no path in a moved configuration.

    Examples
    --------
    >>> from cablebot.core.environment import Environment, Obstacle
    >>> env = Environment(200, 200, (Obstacle.make("a", [(40, 120), (60, 120), (60, 140), (40, 140)], (50, 130)),
    ...                              Obstacle.make("b", [(120, 40), (140, 40), (140, 60), (120, 60)], (130, 50))))
    >>> corners = [(0, 0), (0, 200), (200, 200), (200, 0)]
    >>> still, right = Scenario("still", 0.25, {}), Scenario("right", 0.75, {"a": ((100.0, 0.0),)})
    >>> [e] = expectations(env, corners, [["a", "a^-1 b^-1", "", "b"]], [still, right])
    >>> [c.area for c in e.scenarios], e.expected_area
    ([26800.0, 15800.0], 18550.0)
    """
    if not scenarios:
        raise InvalidLevelError("scenarios", "expected areas need at least one scenario")
    pts = [as_point(a) for a in anchors]
    for s in scenarios:
        check_scenario(env, s)
    here = _Searcher(env, pts)
    moved = [_Searcher(env.moved(s.final_offsets()), pts) for s in scenarios]
    out = []
    for b in boundaries:
        words = list(b.words) if isinstance(b, Boundary) else [Word.parse(w) if isinstance(w, str) else w for w in b]
        cur = _configuration("current", None, here, (), (), words, cables)
        dep = tuple(deform(env, pts, words, s, cables=cables, search=m) for s, m in zip(scenarios, moved, strict=True))
        out.append(Expectation(cur, dep))
    out.sort(key=Expectation.sort_key)
    return out


def best_expectation(
    env: Environment,
    anchors: Sequence[Sequence[float]],
    boundaries: Iterable[Sequence[Word | str] | Boundary],
    scenarios: Sequence[Scenario],
) -> Expectation:
    """The boundary with the largest expected area (§IV-C-3), with its cable lengths.

    Parameters
    ----------
    env, anchors, boundaries, scenarios
        As in :func:`expectations`.

    Returns
    -------
    Expectation
        The largest expectation, with the maximum cable lengths.

    Raises
    ------
    NoPathError
        No boundary to choose from.

    Examples
    --------
    >>> from cablebot.core import best_expectation, level_workspaces, load_level
    >>> lv = load_level("paper-fig10")
    >>> best = best_expectation(lv.environment, lv.anchors, level_workspaces(lv), lv.scenarios)
    >>> [str(w) for w in best.current.words], best.current.area, best.expected_area
    (['(empty)', 'g^-1', '(empty)', 'g'], 22587.5, 22807.5)
    """
    ranked = expectations(env, anchors, boundaries, scenarios, cables=False)
    if not ranked:
        raise NoPathError("no boundary to choose from")
    best = ranked[0]
    return expectations(env, anchors, [best.current.words], scenarios)[0]


def level_expectations(
    level: Level, *, limit: float | None = None, cables: bool = True
) -> tuple[list[Expectation], str]:
    """A level's boundaries under its scenarios, and where the boundaries came from.

    With cables the level's current boundary (§IV-A) is evaluated (``"cables"``); otherwise
    every valid boundary up to the length limit (``"limit"``), largest expectation first.

    Parameters
    ----------
    level : Level
        A level with scenarios.
    limit : float, optional
        Evaluate every valid boundary up to this length, even when the level has cables.
    cables : bool
        Also compute the maximum cable lengths.

    Returns
    -------
    tuple of (list of Expectation, str)
        The expectations, largest first, and ``"cables"`` or ``"limit"``.

    Raises
    ------
    InvalidLevelError
        The level has no scenarios, has cables but no robot, or needs a limit it does not set.

    Examples
    --------
    >>> from cablebot.core import level_expectations, load_level
    >>> ranked, source = level_expectations(load_level("paper-fig10"))
    >>> source, len(ranked), ranked[0].expected_area  # the cables' boundary, under P1, P2, P3
    ('cables', 1, 12791.25)
    >>> level_expectations(load_level("one-square"))
    Traceback (most recent call last):
    ...
    cablebot.core.errors.InvalidLevelError: scenarios: level 'one-square' has no scenarios to expect over
    """
    from .workspace import boundary_from_cables, level_workspaces

    env = level.environment
    if not level.scenarios:
        raise InvalidLevelError("scenarios", f"level {level.name!r} has no scenarios to expect over")
    if level.cables and limit is None:
        if level.robot is None:
            raise InvalidLevelError("robot", "cables are given but no robot position")
        b = boundary_from_cables(env, level.anchors, level.robot, level.cables)
        return expectations(env, level.anchors, [b], level.scenarios, cables=cables), "cables"
    bs = level_workspaces(level, limit)
    return expectations(env, level.anchors, bs, level.scenarios, cables=cables), "limit"
