"""Revision of h-signatures when obstacles move (paper §IV-C-2, docs/design.md §4.6).

A path between fixed points keeps its homotopy class while the obstacles move, but its word is
read with rays that move with the representative points, so the word changes at two kinds of
events (*stages*):

* a representative point ``zeta_a`` crosses the ray ``r_b`` of another one -- the paper's
  "``zeta_a`` going along ``b^-1``" (left to right) or "along ``b``" (right to left).  The exact
  change is the *point-push* automorphism of the free group: ``a -> b^-1 a b`` for a
  left-to-right crossing, ``a -> b a b^-1`` right to left, every other letter fixed
  (:func:`revise`);
* a ray sweeps over the path's start or end point: the word gains or loses one letter at that
  end (:func:`sweep_endpoint`).

The paper states the first map as four rewriting rules (add/remove, interchange, insert pair,
simplify).  They agree with the push on Table I, but not always: for ``a b`` with ``a`` going
along ``b^-1`` the interchange gives ``b a`` while the push gives ``b^-1 a b b`` (tests check the
push against an explicit deformation of the polyline).  :func:`revise_literal` keeps the
paper's rules for comparison.

>>> str(revise("a", "a", "b^-1")), str(revise("a^-1 b^-1 g^-1", "a", "b^-1"))
('b^-1 a b', 'b^-1 a^-1 g^-1')
>>> str(revise("a b", "a", "b^-1")), str(revise_literal("a b", "a", "b^-1"))
('b^-1 a b b', 'b a')
>>> str(sweep_endpoint("a", "b", at="end", direction="right"))
'a b'
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

from .errors import InvalidWordError
from .freegroup import Letter, Word

__all__ = [
    "Crossing", "Sweep", "Stage", "revise", "revise_literal", "sweep_endpoint", "stage_history",
    "revised_word", "along_letter",
]

End = Literal["start", "end"]
Direction = Literal["right", "left"]


@dataclass(frozen=True)
class Crossing:
    """At ``time``, ``zeta_mover`` crosses the ray of ``ray``; ``along`` is ``"ray^-1"`` or ``"ray"``.

    ``along`` is the h-signature of the mover's trajectory relative to ``zeta_ray`` (§IV-C-2):
    ``ray^-1`` when the mover passes from the left of the ray to its right.

    Parameters
    ----------
    time : float
        When it happens, in the scenario's time ``[0, 1]``.
    mover : str
        Id of the obstacle whose representative point crosses.
    ray : str
        Id of the obstacle whose ray is crossed.
    along : str
        ``"ray^-1"`` (left to right) or ``"ray"`` (right to left), with the ray's id for ``ray``.

    Examples
    --------
    >>> from cablebot.core import Crossing, revised_word
    >>> c = Crossing(0.3, "a", "b", "b^-1")  # zeta_a passes r_b left to right
    >>> str(c), c.time
    ('a along b^-1', 0.3)
    >>> str(revised_word("a g", [c]))
    'b^-1 a b g'
    """

    time: float
    mover: str
    ray: str
    along: str

    def __str__(self) -> str:
        return f"{self.mover} along {self.along}"


@dataclass(frozen=True)
class Sweep:
    """At ``time``, the ray of ``ray`` sweeps over the fixed point ``point`` towards ``direction``."""

    time: float
    ray: str
    point: int
    direction: Direction

    def __str__(self) -> str:
        return f"r_{self.ray} sweeps point {self.point} to the {self.direction}"


Stage = Crossing | Sweep


def along_letter(along: Word | str) -> Letter:
    """The single letter ``(id, ±1)`` of a trajectory word such as ``"b^-1"``."""
    w = Word.parse(along) if isinstance(along, str) else along
    if len(w) != 1:
        raise InvalidWordError(f"a stage's trajectory word must be one letter, got {str(w) or '(empty)'!r}")
    return w.letters[0]


def _word(word: Word | str) -> Word:
    return Word.parse(word) if isinstance(word, str) else word


def _check_mover(mover: str, ray: str) -> None:
    if mover == ray:
        raise InvalidWordError(f"an obstacle cannot cross its own ray ({mover!r})")


def revise(word: Word | str, mover: str, along: Word | str) -> Word:
    """The exact revision of one crossing stage: the point-push automorphism (§IV-C-2).

    Obstacle ``mover``'s representative point crosses the ray of obstacle ``b``; ``along`` is the
    word that crossing writes for the mover's own trajectory (the paper's "``zeta_a`` going
    along ``b^-1``"), so it reads like any path's word:

    ==========  ==========================================  ========================
    ``along``   ``zeta_mover`` crosses ``r_b``              letter ``mover`` becomes
    ==========  ==========================================  ========================
    ``"b^-1"``  left to right (moving towards +x)           ``b^-1 mover b``
    ``"b"``     right to left (moving towards -x)           ``b mover b^-1``
    ==========  ==========================================  ========================

    ``mover^-1`` becomes the inverse, other letters are unchanged, and the result is reduced.

    Parameters
    ----------
    word : Word or str
        The path's word before the stage (``"a b^-1"`` or a :class:`Word`).
    mover : str
        The id of the obstacle whose representative point moves.
    along : Word or str
        One letter, ``b`` or ``b^-1``: the ray crossed and the way across (table above).

    Returns
    -------
    Word
        The word after the stage, reduced.

    Raises
    ------
    InvalidWordError
        ``along`` is not one letter, a word cannot be parsed, or ``mover`` is ``along``'s obstacle.

    Examples
    --------
    >>> str(revise("g b g^-1", "b", "g^-1")), str(revise("g b g^-1", "b", "a"))
    ('b', 'g a b a^-1 g^-1')
    """
    ray, e = along_letter(along)
    _check_mover(mover, ray)
    out: list[Letter] = []
    for name, exp in _word(word):
        if name == mover:
            out.extend([(ray, e), (name, exp), (ray, -e)])
        else:
            out.append((name, exp))
    return Word(out)


def sweep_endpoint(word: Word | str, ray: str, *, at: End, direction: Direction) -> Word:
    """The end-point correction when ``r_ray`` sweeps over the path's start or end (§IV-C-2a).

    A ray moving right past the end point appends ``ray``; moving left appends ``ray^-1``.  At
    the start point the same sweep prepends the inverse letter.

    Parameters
    ----------
    word : Word or str
        The path's word before the sweep.
    ray : str
        The id of the obstacle whose ray moves.
    at : {"start", "end"}
        Which end point of the path the ray sweeps over.
    direction : {"right", "left"}
        Which way the ray moves.

    Returns
    -------
    Word
        The corrected word, reduced.

    Raises
    ------
    ValueError
        ``at`` or ``direction`` is not one of the values above.

    Examples
    --------
    >>> str(sweep_endpoint("a b", "b", at="end", direction="left"))
    'a'
    >>> str(sweep_endpoint("a", "a", at="start", direction="right"))
    '(empty)'
    """
    if at not in ("start", "end"):
        raise ValueError(f"at must be 'start' or 'end', got {at!r}")
    if direction not in ("right", "left"):
        raise ValueError(f"direction must be 'right' or 'left', got {direction!r}")
    e = 1 if direction == "right" else -1
    w = _word(word)
    if at == "end":
        return w * Word([(ray, e)])
    return Word([(ray, -e)]) * w


def revise_literal(word: Word | str, mover: str, along: Word | str) -> Word:
    """The paper's literal rules b)-d) for one crossing stage, kept for comparison with :func:`revise`.

    Scanning the mover's letters from left to right: *interchange* a letter ``mover^e`` with a
    neighbour ``ray^e`` of the same exponent (the right neighbour first; a letter moves at most
    once); else, when neither neighbour in the given word is ``ray^±1``, *insert* ``b^e`` on
    its left and ``b^-e`` on its right (``along = b^e``); otherwise leave it; finally *simplify*
    (free reduction).  Not always right: see the module docstring.

    Parameters
    ----------
    word : Word or str
        The path's word before the stage.
    mover : str
        The id of the obstacle whose representative point moves.
    along : Word or str
        One letter, as in :func:`revise` (``"b^-1"``: left to right across ``r_b``).

    Returns
    -------
    Word
        The word the literal rules give, reduced.

    Raises
    ------
    InvalidWordError
        As :func:`revise`.

    Examples
    --------
    >>> str(revise_literal("a^-1 b^-1 g^-1", "a", "b^-1")), str(revise_literal("g b g^-1", "b", "g^-1"))
    ('b^-1 a^-1 g^-1', 'b')
    """
    ray, e = along_letter(along)
    _check_mover(mover, ray)
    letters = list(_word(word))
    out: list[Letter] = []
    i = 0
    while i < len(letters):
        name, exp = letters[i]
        if name != mover:
            out.append(letters[i])
            i += 1
            continue
        left = letters[i - 1] if i > 0 else None  # neighbours in the word as given
        right = letters[i + 1] if i + 1 < len(letters) else None
        if right == (ray, exp):
            out.extend([right, (name, exp)])
            i += 2
            continue
        if left == (ray, exp) and out and out[-1] == left:  # not already moved by a swap
            out[-1:] = [(name, exp), left]
        elif (left is None or left[0] != ray) and (right is None or right[0] != ray):
            out.extend([(ray, e), (name, exp), (ray, -e)])
        else:
            out.append((name, exp))
        i += 1
    return Word(out)


def stage_history(
    word: Word | str,
    stages: Iterable[Stage],
    *,
    start: int | None = None,
    end: int | None = None,
    exact: bool = True,
) -> list[Word]:
    """A path's word after each stage in turn (§IV-C-2, Table I's rows); see :func:`revised_word` for the last.

    Parameters
    ----------
    word : Word or str
        The path's word before the first stage.
    stages : iterable of Crossing or Sweep
        The stages in time order (:func:`cablebot.core.reconfigure.motion_stages`).
    start, end : int, optional
        The indices of the path's end points among the fixed points the sweeps refer to; a
        sweep of another point leaves the word as it is.
    exact : bool
        Crossings by the point-push :func:`revise` (default) or by the paper's literal rules
        (:func:`revise_literal`).

    Returns
    -------
    list of Word
        One word per stage: ``[k]`` is the word after stage ``k``; empty when there are no stages.

    Examples
    --------
    >>> stages = [Crossing(0.3, "a", "b", "b^-1"), Crossing(0.7, "a", "g", "g^-1")]
    >>> [str(w) for w in stage_history("a", stages)]
    ['b^-1 a b', 'b^-1 g^-1 a g b']
    """
    step = revise if exact else revise_literal
    w = _word(word)
    out: list[Word] = []
    for s in stages:
        if isinstance(s, Crossing):
            w = step(w, s.mover, s.along)
        else:
            if s.point == end:
                w = sweep_endpoint(w, s.ray, at="end", direction=s.direction)
            if s.point == start:
                w = sweep_endpoint(w, s.ray, at="start", direction=s.direction)
        out.append(w)
    return out


def revised_word(
    word: Word | str,
    stages: Iterable[Stage],
    *,
    start: int | None = None,
    end: int | None = None,
    exact: bool = True,
) -> Word:
    """A path's word after all ``stages`` (the word itself when there are none).

    Parameters
    ----------
    word, stages, start, end, exact
        As in :func:`stage_history`.

    Returns
    -------
    Word
        The word after the last stage.

    Examples
    --------
    >>> str(revised_word("a", [Crossing(0.3, "a", "b", "b^-1")])), str(revised_word("a", []))
    ('b^-1 a b', 'a')
    """
    history = stage_history(word, stages, start=start, end=end, exact=exact)
    return history[-1] if history else _word(word)
