"""Reduced words of the free group on the obstacles: the h-signature's values (paper §II-C).

A letter is an obstacle id with an exponent of +1 or -1.  A :class:`Word` is always freely
reduced, so ``==`` and ``hash`` are equality in the group and words can key dictionaries.

>>> w = Word.parse("a b^-1 g")
>>> str(w), str(w.inverse())
('a b^-1 g', 'g^-1 b a^-1')
>>> w * w.inverse() == Word()
True
>>> Word.parse("a a^-1 b")
Word.parse('b')

The empty word is written ``(empty)`` (docs/design.md §3), and that is the only spelling: obstacle ids
are identifiers, so none can collide with it, and ``e`` or ``1`` are ordinary letters or errors.

>>> str(Word()), Word.parse("(empty)") == Word.parse("") == Word()
('(empty)', True)
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence

from .errors import InvalidWordError

__all__ = ["Letter", "Word", "EMPTY", "MAX_LETTERS", "reduce_codes", "multiply_codes", "invert_codes"]

Letter = tuple[str, int]
"""``(obstacle_id, +1 | -1)``."""

_TOKEN = re.compile(r"^([A-Za-z][A-Za-z0-9_]*)(?:\^\{?([+-]?\d+)\}?)?$")
EMPTY = "(empty)"
"""How the empty word is written, and read."""
MAX_LETTERS = 10_000
"""The longest word :meth:`Word.parse` builds (``a^k`` counts k letters): a typed word that
expands further is refused rather than allocated."""


def reduce_codes(codes: Iterable[int]) -> tuple[int, ...]:
    """Free reduction of a sequence of signed letter codes (``-k`` is the inverse of ``k``)."""
    out: list[int] = []
    for c in codes:
        if out and out[-1] == -c:
            out.pop()
        else:
            out.append(c)
    return tuple(out)


def multiply_codes(left: tuple[int, ...], right: Sequence[int]) -> tuple[int, ...]:
    """Product of a reduced code word with a reduced code word; cancels only at the junction."""
    n, i, m = len(left), 0, len(right)
    while i < m and n > 0 and left[n - 1] == -right[i]:
        n -= 1
        i += 1
    if i == 0:
        return left + tuple(right)
    return left[:n] + tuple(right[i:])


def invert_codes(codes: Sequence[int]) -> tuple[int, ...]:
    """Inverse of a code word: reversed order, opposite exponents."""
    return tuple(-c for c in reversed(codes))


def _short(token: str) -> str:
    return token if len(token) <= 40 else token[:37] + "..."


class Word:
    """A freely reduced word; letters are ``(id, ±1)`` pairs.  Immutable and hashable.

    Parameters
    ----------
    letters : iterable of (str, int)
        ``(obstacle id, +1 or -1)`` pairs, in order; the word is reduced on construction.

    Raises
    ------
    InvalidWordError
        An exponent other than +1 or -1.

    Examples
    --------
    >>> from cablebot.core import Word
    >>> w = Word.parse("a b^-1")
    >>> str(w * w), str(w.inverse()), str(w * w.inverse()), w ** 2 == w * w
    ('a b^-1 a b^-1', 'b a^-1', '(empty)', True)
    >>> w.exponent_sums(["a", "b", "g"]), w.codes({"a": 0, "b": 1})
    ([1, -1, 0], (1, -2))
    >>> Word.parse("a^x")
    Traceback (most recent call last):
        ...
    cablebot.core.errors.InvalidWordError: cannot read 'a^x' in a word: use forms like 'a b^-1' or '(empty)'
    """

    __slots__ = ("_letters", "_hash")

    def __init__(self, letters: Iterable[Letter] = ()) -> None:
        out: list[Letter] = []
        for name, exp in letters:
            if exp not in (1, -1):
                raise InvalidWordError(f"exponent of {name!r} must be +1 or -1, got {exp!r}")
            if out and out[-1] == (name, -exp):
                out.pop()
            else:
                out.append((name, exp))
        self._letters: tuple[Letter, ...] = tuple(out)
        self._hash = hash(self._letters)

    @classmethod
    def parse(cls, text: str) -> Word:
        """Parse ``"a b^-1 g"`` (also ``a^2``, ``a^{-1}``, ``a^+1``); ``""`` or ``"(empty)"`` is empty.

        At most :data:`MAX_LETTERS` letters after expanding powers.
        """
        if not isinstance(text, str):
            raise InvalidWordError(f"a word must be a string, got {type(text).__name__}")
        letters: list[Letter] = []
        for token in text.split():
            if token == EMPTY:
                continue
            m = _TOKEN.match(token)
            if m is None:
                raise InvalidWordError(f"cannot read {_short(token)!r} in a word: use forms like 'a b^-1' or "
                                       f"'{EMPTY}'")
            digits = (m.group(2) or "1").lstrip("+-")
            if len(digits) > len(str(MAX_LETTERS)) or len(letters) + int(digits) > MAX_LETTERS:
                raise InvalidWordError(f"the word has more than {MAX_LETTERS} letters (at {_short(token)!r}): "
                                       "write a shorter word")
            power = int(m.group(2)) if m.group(2) is not None else 1
            if power == 0:
                raise InvalidWordError(f"exponent 0 in {token!r}")
            letters.extend([(m.group(1), 1 if power > 0 else -1)] * abs(power))
        return cls(letters)

    @classmethod
    def from_codes(cls, codes: Iterable[int], ids: Sequence[str]) -> Word:
        """Word from signed 1-based codes: ``k`` is ``ids[k-1]``, ``-k`` its inverse."""
        return cls((ids[abs(c) - 1], 1 if c > 0 else -1) for c in codes)

    def codes(self, index: Mapping[str, int]) -> tuple[int, ...]:
        """Signed 1-based codes of this word for an ``id -> 0-based index`` mapping."""
        try:
            return tuple((index[n] + 1) * e for n, e in self._letters)
        except KeyError as exc:
            raise InvalidWordError(f"word {self} names unknown obstacle {exc.args[0]!r}") from None

    @property
    def letters(self) -> tuple[Letter, ...]:
        return self._letters

    def inverse(self) -> Word:
        return Word((n, -e) for n, e in reversed(self._letters))

    def __mul__(self, other: Word) -> Word:
        if not isinstance(other, Word):
            return NotImplemented
        return Word(self._letters + other._letters)

    def __pow__(self, k: int) -> Word:
        base = self if k >= 0 else self.inverse()
        return Word(base._letters * abs(k))

    def __len__(self) -> int:
        return len(self._letters)

    def __bool__(self) -> bool:
        return bool(self._letters)

    def __iter__(self):  # type: ignore[no-untyped-def]
        return iter(self._letters)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Word) and self._letters == other._letters

    def __hash__(self) -> int:
        return self._hash

    def __str__(self) -> str:
        return " ".join(n if e == 1 else f"{n}^-1" for n, e in self._letters) or EMPTY

    def __repr__(self) -> str:
        return f"Word.parse({str(self)!r})"

    def exponent_sums(self, ids: Sequence[str]) -> list[int]:
        """Abelianisation: the exponent sum of each id (the H-signature, docs/design.md §3)."""
        sums = dict.fromkeys(ids, 0)
        for n, e in self._letters:
            if n in sums:
                sums[n] += e
        return [sums[i] for i in ids]
