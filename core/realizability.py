"""Which homotopy classes exist: a word's class has a path iff the folded graph reads it (§II-C).

Among disjoint obstacles every reduced word is the h-signature of some path between two free
points (the free space's fundamental group is free on the obstacles).  Obstacles that touch each
other or a wall are one solid (docs/design.md §3): a word that passes between them names no path, and a
search for the shortest path in its class (§II-D) can only give up.  This module decides it
exactly.

Every class that has a path has a shortest one, and that path is a walk in the reduced
visibility graph (it bends only at corners it is tangent to).  So the classes from ``s`` to ``t``
are the reduced words of the graph's walks from ``s`` to ``t``.  Write each edge as a chain of
one-letter edges (its ray crossings), then fold: wherever two edges with one label leave one
vertex, merge their ends (Stallings, "Topology of finite graphs", 1983).  In the folded graph
the reduced words of walks from ``[s]`` to ``[t]`` are exactly the words one can read from
``[s]``, letter by letter, that end at ``[t]``; reading is deterministic, so a class is checked
in the time of its word.

>>> from cablebot.core.environment import Environment, Obstacle
>>> from cablebot.core.visibility import VisibilityGraph
>>> floor = Obstacle.make("a", [(40, 0), (60, 0), (60, 20), (40, 20)], (50, 10))  # on the floor
>>> g = VisibilityGraph(Environment(100, 100, (floor,)), [(0, 0), (100, 0)])
>>> folded = FoldedGraph(g)
>>> [folded.realizable(g.n_corners, g.n_corners + 1, w) for w in ("(empty)", "a^-1", "a^-1 a^-1")]
[False, True, False]
"""

from __future__ import annotations

from .freegroup import Word
from .visibility import VisibilityGraph

__all__ = ["FoldedGraph"]


class FoldedGraph:
    """The visibility graph's walks, folded: one labelled edge per letter and vertex at most.

    Built from the graph as it is (its query points included); vertex ids are the graph's.

    Parameters
    ----------
    g : VisibilityGraph
        The graph to fold, as it is (query points included); its vertex ids are kept.

    Examples
    --------
    An obstacle standing on the floor: a path between the bottom corners must pass over it.

    >>> from cablebot.core import Environment, FoldedGraph, Obstacle, VisibilityGraph
    >>> floor = Obstacle.make("a", [(40, 0), (60, 0), (60, 20), (40, 20)], (50, 10))
    >>> g = VisibilityGraph(Environment(100, 100, (floor,)), [(0, 0), (100, 0)])
    >>> folded, start, goal = FoldedGraph(g), g.n_corners, g.n_corners + 1
    >>> [folded.realizable(start, goal, w) for w in ("(empty)", "a^-1", "a^-1 a^-1")]
    [False, True, False]
    """

    def __init__(self, g: VisibilityGraph) -> None:
        self.index = g.env.index
        self._parent: list[int] = list(range(len(g)))
        self._out: list[dict[int, int]] = [{} for _ in range(len(g))]
        merges: list[tuple[int, int]] = []
        for a, adj in enumerate(g.adjacency):
            for b, _, codes in adj:
                if a < b:  # each edge is listed from both ends; its reverse reads the inverse
                    merges += self._chain(a, b, codes)
        self._fold(merges)

    def _new(self) -> int:
        self._parent.append(len(self._parent))
        self._out.append({})
        return len(self._parent) - 1

    def _chain(self, a: int, b: int, codes: tuple[int, ...]) -> list[tuple[int, int]]:
        """Add the edge ``a -> b`` as one-letter edges; the merges it calls for."""
        if not codes:
            return [(a, b)]
        merges = []
        u = a
        for i, c in enumerate(codes):
            v = b if i == len(codes) - 1 else self._new()
            merges += self._link(u, c, v)
            u = v
        return merges

    def _link(self, u: int, c: int, v: int) -> list[tuple[int, int]]:
        merges = []
        for x, letter, y in ((u, c, v), (v, -c, u)):
            x = self._find(x)
            old = self._out[x].setdefault(letter, y)
            if old != y:
                merges.append((old, y))
        return merges

    def _find(self, v: int) -> int:
        parent = self._parent
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    def _fold(self, merges: list[tuple[int, int]]) -> None:
        """Merge vertex pairs, and whatever pairs their merge calls for, until none is left."""
        while merges:
            a, b = (self._find(v) for v in merges.pop())
            if a == b:
                continue
            if len(self._out[a]) < len(self._out[b]):
                a, b = b, a
            self._parent[b] = a
            out_a = self._out[a]
            for letter, y in self._out[b].items():
                old = out_a.setdefault(letter, y)
                if old != y:
                    merges.append((old, y))
            self._out[b] = {}

    def realizable(self, start: int, goal: int, word: Word | str) -> bool:
        """Does some path from vertex ``start`` to vertex ``goal`` have h-signature ``word``?"""
        w = Word.parse(word) if isinstance(word, str) else word
        v = self._find(start)
        for c in w.codes(self.index):
            nxt = self._out[v].get(c)
            if nxt is None:
                return False
            v = self._find(nxt)
        return v == self._find(goal)
