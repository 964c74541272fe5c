"""The rig: the cables' homotopy classes, which a tour keeps unless it is told to re-rig (§IV-A, §V-B, §VI).

A cable cannot change class without moving (its winch would have to carry it round an
obstacle), so the workspace the robot may tour in is the one its cables define (§IV-A): side
``i`` in class ``h(b_i)^-1 h(b_i+1)``.  :func:`cablebot.core.tour.plan_tour` plans there unless
it is given another workspace; in another workspace the cables start the tour in other classes,
and :func:`rerig` lists which (a *re-rig*: the cables must be re-wound before the tour can run).

Numbering (docs/design.md §3, "One numbering"): :attr:`Rerig.cable` is a Python index, so
``"cable": 1`` in JSON is the cable people read as ``b2``; :meth:`Rerig.describe` prints ``b2``.

>>> from cablebot.core.freegroup import Word
>>> changes = rerig([Word.parse("(empty)"), Word.parse("a")], [Word.parse("a"), Word.parse("a")])
>>> [c.to_json() for c in changes], changes[0].describe()
([{'cable': 0, 'from': '(empty)', 'to': 'a'}], 'b1: (empty) -> a')
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import shapely

from .boundary import boundary_ring
from .environment import Environment
from .errors import CablebotError, NoPathError
from .freegroup import Word
from .geometry import Point
from .motion import TOLERANCE, OutsideWorkspaceError, workspace_region

__all__ = [
    "Rerig", "TasksOutsideError", "rerig", "cable_words", "describe_rerig", "own_workspace", "holds",
    "choose_workspace", "tour_workspace", "workspace_rerig",
]


@dataclass(frozen=True)
class Rerig:
    """Cable ``cable`` (a 0-based index; people read ``b{cable + 1}``) goes from class ``before`` to ``after``.

    Parameters
    ----------
    cable : int
        The cable's index (0-based: people read ``b{cable + 1}``).
    before : Word
        The cable's class in the rig, robot -> anchor.
    after : Word
        Its class at the tour's start, robot -> anchor.

    Examples
    --------
    >>> from cablebot.core import level_workspaces, load_level, workspace_rerig
    >>> level = load_level("one-square")
    >>> (change,) = workspace_rerig(level, level_workspaces(level)[3])
    >>> change.cable, str(change.before), str(change.after)
    (1, '(empty)', 'a')
    >>> change.describe(), change.to_json()
    ('b2: (empty) -> a', {'cable': 1, 'from': '(empty)', 'to': 'a'})
    """

    cable: int
    before: Word
    after: Word

    def to_json(self) -> dict[str, Any]:
        """``{"cable": i, "from": "...", "to": "..."}``: ``cable`` indexes the ``cables`` arrays (0-based)."""
        return {"cable": self.cable, "from": str(self.before), "to": str(self.after)}

    def describe(self) -> str:
        """``b2: d a -> a`` (the numbering people read, from 1)."""
        return f"b{self.cable + 1}: {self.before} -> {self.after}"


class TasksOutsideError(OutsideWorkspaceError):
    """The workspace the cables define does not hold every point of the tour.

    ``tasks`` are the 0-based indices of the tasks outside it (the message names them from 1,
    ``t3 (40, 150)``); ``workspace`` is the cables' workspace's index in the list the tour was
    given (``None`` when it is not in that list, e.g. longer than the limit).

    Parameters
    ----------
    message : str
        The points outside (tasks numbered from 1) and the workspace that would hold them.
    tasks : sequence of int
        The 0-based indices of the tasks outside the cables' workspace (kept as a tuple).
    workspace : int or None
        The cables' workspace's 0-based index in the list the tour was given, ``None`` when not in it.

    Examples
    --------
    >>> import dataclasses
    >>> from cablebot.core import TasksOutsideError, level_workspaces, load_level, plan_tour
    >>> level = load_level("one-square")  # the cables' workspace dips under the square
    >>> above = dataclasses.replace(level, tasks=((100, 160),))
    >>> plan_tour(above, boundaries=level_workspaces(level))
    Traceback (most recent call last):
        ...
    cablebot.core.rerig.TasksOutsideError: t1 (100, 160) is outside the workspace the cables define (#1: ...),
    and a cable cannot change class without moving; workspace #3 holds them all; ...
    >>> try:
    ...     plan_tour(above, boundaries=level_workspaces(level))
    ... except TasksOutsideError as exc:
    ...     print(exc.tasks, exc.workspace)
    (0,) 0
    """

    def __init__(self, message: str, tasks: Sequence[int], workspace: int | None) -> None:
        super().__init__(message)
        self.tasks = tuple(tasks)
        self.workspace = workspace


def cable_words(level: Any) -> tuple[Word, ...]:
    """The words of the level's cables, robot -> anchor (``()`` for a level without cables).

    Parameters
    ----------
    level : Level
        A loaded level (:func:`cablebot.core.level.load_level`).

    Returns
    -------
    tuple of Word
        ``h(b_i)`` for each cable ``i``, read in the direction of its points.
    """
    from .homotopy import homotopy_word

    return tuple(homotopy_word(c, level.environment) for c in level.cables)


def rerig(before: Sequence[Word], after: Sequence[Word]) -> tuple[Rerig, ...]:
    """The cables whose class differs between ``before`` (the rig) and ``after`` (the tour's start).

    Parameters
    ----------
    before : sequence of Word
        The cables' words now (the level's cables); empty when the level has no cables, which
        then have no class to keep.
    after : sequence of Word
        The words the tour starts with, one per cable.

    Returns
    -------
    tuple of Rerig
        One entry per cable that changes class, in cable order; empty when none does.
    """
    if not before:
        return ()
    return tuple(Rerig(i, b, a) for i, (b, a) in enumerate(zip(before, after, strict=True)) if b != a)


def workspace_rerig(level: Any, boundary: Any) -> tuple[Rerig, ...]:
    """The cables that would change class for the robot to tour in ``boundary`` (§IV-A, §V-B).

    Inside a workspace each cable's class at the robot follows from the boundary walk (§V-B);
    the cables that class differs from are the re-rig a tour there needs.  Cheaper than
    planning the tour: one walk round the boundary.

    Parameters
    ----------
    level : Level
        The scene, with its robot and cables.
    boundary : Boundary
        A workspace holding the robot.

    Returns
    -------
    tuple of Rerig
        The cables that change class; empty for the cables' own workspace or a level without cables.

    Raises
    ------
    OutsideWorkspaceError
        The robot is outside ``boundary``.

    Examples
    --------
    >>> from cablebot.core import level_workspaces, load_level, workspace_rerig
    >>> level = load_level("one-square")
    >>> spaces = level_workspaces(level)
    >>> workspace_rerig(level, spaces[0]), [c.describe() for c in workspace_rerig(level, spaces[2])]
    ((), ['b3: (empty) -> a^-1'])
    >>> workspace_rerig(level, spaces[1])
    Traceback (most recent call last):
        ...
    cablebot.core.workspace_graph.OutsideWorkspaceError: robot (100, 40) is outside the workspace
    """
    if not level.cables or level.robot is None:
        return ()
    from .motion import WorkspaceMotion

    motion = WorkspaceMotion.of(level.environment, boundary)
    return rerig(cable_words(level), [w.inverse() for w in motion.cable_words(level.robot)])  # robot -> anchor


def describe_rerig(changes: Sequence[Rerig]) -> str:
    """One line for a person: ``b1: (empty) -> a; b2: d a -> a``, or ``none`` when the cables keep their classes.

    Parameters
    ----------
    changes : sequence of Rerig
        A tour's re-rig (:attr:`cablebot.core.tour.TourPlan.rerig`).

    Returns
    -------
    str
        The line a table or status shows.

    Examples
    --------
    >>> from cablebot.core import describe_rerig, level_workspaces, load_level, workspace_rerig
    >>> level = load_level("paper-fig7")
    >>> describe_rerig(workspace_rerig(level, level_workspaces(level)[1]))
    'b2: a -> (empty); b3: b^-1 g^-1 -> g^-1'
    >>> describe_rerig(())
    'none (every cable keeps its class)'
    """
    return "; ".join(c.describe() for c in changes) if changes else "none (every cable keeps its class)"


def holds(env: Environment, boundary: Any, points: Sequence[Point]) -> bool:
    """Does the (closed) workspace hold every point?  No visibility graph needed."""
    poly = workspace_region(boundary_ring(boundary.paths))
    tol = TOLERANCE * max(env.width, env.height)
    return all(poly.distance(shapely.Point(p)) <= tol for p in points)


def own_workspace(
    level: Any, boundaries: Sequence[Any] | None, points: Sequence[Point]
) -> tuple[int | None, Any]:
    """The workspace the level's cables define (§IV-A), and its index in ``boundaries``.

    ``points`` are the robot, the goal, then the tasks.  Raises :class:`TasksOutsideError`
    naming the points that workspace does not hold (tasks from 1, ``t3 (40, 150)``), and
    :class:`cablebot.core.workspace.WorkspaceError` when the cables are tangled.
    """
    from .workspace import boundary_from_cables

    env = level.environment
    own = boundary_from_cables(env, level.anchors, level.robot, level.cables)
    k = next((i for i, b in enumerate(boundaries or ()) if tuple(b.words) == tuple(own.words)), None)
    if k is not None and boundaries is not None:
        own = boundaries[k]
    names = ["the robot", "the goal", *(f"t{i + 1}" for i in range(len(points) - 2))]
    lost = [i for i, p in enumerate(points) if not holds(env, own, [p])]
    if lost:
        listed = ", ".join(f"{names[i]} ({points[i][0]:g}, {points[i][1]:g})" for i in lost)
        where = f"#{k + 1}" if k is not None else "not listed within the limit"
        words = " | ".join(str(w) for w in own.words)
        other = next((j for j, b in enumerate(boundaries or ()) if holds(env, b, points)), None)
        hint = (f"workspace #{other + 1} holds them all; a tour there re-rigs the cables "
                f"(`cablebot tour --workspace {other + 1}`)" if other is not None
                else "no listed workspace holds them all")
        raise TasksOutsideError(
            f"{listed} {'is' if len(lost) == 1 else 'are'} outside the workspace the cables define "
            f"({where}: {words}), and a cable cannot change class without moving; {hint}",
            [i - 2 for i in lost if i >= 2], k)
    return k, own


def choose_workspace(level: Any, boundaries: Sequence[Any], workspace: int | None, points: Sequence[Point]) -> int:
    """Index of the workspace to use: ``workspace``, or the largest holding all ``points``.

    Parameters
    ----------
    level : Level
        The level (its name and environment).
    boundaries : sequence of Boundary
        Sorted by area, largest first (``level_workspaces`` order).
    workspace : int or None
        A 0-based index into ``boundaries``, or ``None`` to choose.
    points : sequence of Point
        The robot, the goal, then the tasks.

    Returns
    -------
    int
        A 0-based index into ``boundaries``.

    Raises
    ------
    NoPathError
        The level has no valid workspace.
    CablebotError
        ``workspace`` is out of range.
    OutsideWorkspaceError
        No workspace holds every point; the message names the points (tasks from 1).
    """
    if not boundaries:
        raise NoPathError(f"level {level.name!r} has no valid workspace")
    if workspace is not None:
        if not 0 <= workspace < len(boundaries):
            n = len(boundaries)
            raise CablebotError(f"workspace index {workspace} does not exist: the level has {n} "
                                f"workspaces (#1 to #{n}, indices 0 to {n - 1})")
        return workspace
    env = level.environment
    for k, b in enumerate(boundaries):
        if holds(env, b, points):
            return k
    names = ["the robot", "the goal", *(f"task t{i + 1}" for i in range(len(points) - 2))]
    shown = [f"{n} ({p[0]:g}, {p[1]:g})" for n, p in zip(names, points, strict=False)]
    lost = [s for s, p in zip(shown, points, strict=True) if not any(holds(env, b, [p]) for b in boundaries)]
    if lost:
        raise OutsideWorkspaceError(f"{', '.join(lost)} {'is' if len(lost) == 1 else 'are'} in no workspace")
    return _split_tasks(env, boundaries, points, shown)


def _split_tasks(env: Environment, boundaries: Sequence[Any], points: Sequence[Point], shown: Sequence[str]) -> int:
    """Raise the error for tasks split between workspaces, naming what the best candidate leaves out."""
    ends = [k for k, b in enumerate(boundaries) if holds(env, b, points[:2])]
    if not ends:
        raise OutsideWorkspaceError(f"no workspace holds both {shown[0]} and {shown[1]}")
    outside = {k: [i for i in range(2, len(points)) if not holds(env, boundaries[k], [points[i]])] for k in ends}
    best = min(ends, key=lambda k: (len(outside[k]), k))
    left = outside[best]
    raise OutsideWorkspaceError(
        f"no workspace holds the robot, the goal and all tasks together: the best, #{best + 1}, leaves out "
        f"{', '.join(shown[i] for i in left)}; `cablebot workspaces --cover-tasks` lists those holding every task")


def tour_workspace(
    level: Any, workspace: int | None, boundaries: Sequence[Any] | None, points: Sequence[Point]
) -> tuple[int | None, Any]:
    """The workspace a tour uses (the rule of :func:`cablebot.core.tour.plan_tour`) and its index.

    The cables' own workspace (:func:`own_workspace`) unless ``workspace`` is given; a level
    without cables has no class to keep and takes :func:`choose_workspace`'s.  ``points`` are
    the robot, the goal, then the tasks.
    """
    from .workspace import level_workspaces

    if workspace is None and level.cables:
        try:
            return own_workspace(level, boundaries, points)
        except TasksOutsideError:
            if boundaries is not None:
                raise
        # a refusal names the cables' workspace by number and the one that would do: list them
        return own_workspace(level, level_workspaces(level), points)
    if boundaries is None:
        boundaries = level_workspaces(level)
    k = choose_workspace(level, boundaries, workspace, points)
    return k, boundaries[k]
