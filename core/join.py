"""Algorithm 2 as a vectorised meet in the middle (§III-G, Proposition 1).

A choice of one class per anchor pair closes a workspace boundary only when the product of its
words is the empty word.  Split the pairs into two halves: the product is empty exactly when
the left half's product equals the inverse of the right half's.  Both halves are enumerated as
numpy arrays over length-sorted class lists (a choice is never built when the lengths already
exceed the limit), and matched by sorting.

Words are compared through a group homomorphism into ``SL(2, Z / 2^64)``: every obstacle letter
maps to a fixed random matrix of determinant 1, a word to the product of its letters' matrices.
Unsigned 64-bit numpy arithmetic wraps modulo ``2^64``, so a product is eight multiplications
and four additions, with no reduction step.  Equal words have equal matrices, so no match is
ever missed; the (rare) unequal words whose matrices or keys collide are removed by multiplying
the candidates' words exactly (:func:`~cablebot.core.freegroup.multiply_codes`).  The length
test is the reference's, ``(l_1 + l_2) + (l_3 + l_4) <= L``, in the same order.

>>> codes = [[(1,), ()], [(-1,), ()]]
>>> lengths = [[1.0, 2.0], [1.0, 2.0]]
>>> sorted(matches(lengths, codes, 10.0))
[(0, 0), (1, 1)]
"""

from __future__ import annotations

import functools
import itertools
import random
from collections.abc import Callable, Iterator, Sequence

import numpy as np

from .errors import CablebotError
from .freegroup import multiply_codes
from .geometry import FloatArray

__all__ = ["word_matrices", "matches", "candidate_blocks", "closes", "JoinTooLarge", "MAX_ROWS"]

_MOD = 1 << 64
_SEED = 20240613
_CHUNK = 1 << 20  # right-half rows matched at once
_BLOCK = 1 << 15  # rows multiplied at once: the temporaries stay in the cache
Matrices = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""The entries ``a, b, c, d`` of ``[[a, b], [c, d]]`` (one uint64 array each, one row per matrix)."""


MAX_ROWS = 10_000_000
"""Most half choices the join builds (about 60 bytes each): beyond, :class:`JoinTooLarge`."""


class JoinTooLarge(CablebotError):
    """The meet in the middle would build more half choices than :data:`MAX_ROWS`."""

    def __init__(self, rows: int) -> None:
        super().__init__(f"the join of Alg. 2 would build {rows:,} half choices (more than {MAX_ROWS:,}): "
                         "give a smaller length limit, or a budget to get the shorter workspaces")
        self.rows = rows


@functools.lru_cache(maxsize=8)
def _letters(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Random matrices of determinant 1 (mod 2^64) for letters 1..n (row k), and their inverses."""
    rng = random.Random(_SEED)  # fixed: the same words always get the same matrices
    rows, inverses = [], []
    for _ in range(n + 1):
        a, b, c = rng.randrange(_MOD) | 1, rng.randrange(_MOD), rng.randrange(_MOD)  # a odd: a unit
        d = (1 + b * c) * pow(a, -1, _MOD) % _MOD
        rows.append((a, b, c, d))
        inverses.append((d, -b % _MOD, -c % _MOD, a))
    return np.array(rows, dtype=np.uint64), np.array(inverses, dtype=np.uint64)


def _mul(x: Matrices, y: Matrices) -> Matrices:
    """Row-wise 2x2 products (wrapping modulo 2^64)."""
    xa, xb, xc, xd = x
    ya, yb, yc, yd = y
    return xa * ya + xb * yc, xa * yb + xb * yd, xc * ya + xd * yc, xc * yb + xd * yd


def _take(m: Matrices, rows: np.ndarray) -> Matrices:
    return m[0][rows], m[1][rows], m[2][rows], m[3][rows]


def _products(x: Matrices, xrows: np.ndarray, y: Matrices, yrows: np.ndarray) -> Matrices:
    """``x[xrows] @ y[yrows]`` row by row, in blocks of :data:`_BLOCK` rows."""
    out = tuple(np.empty(len(xrows), dtype=np.uint64) for _ in range(4))
    for s in range(0, len(xrows), _BLOCK):
        got = _mul(_take(x, xrows[s:s + _BLOCK]), _take(y, yrows[s:s + _BLOCK]))
        for o, v in zip(out, got, strict=True):
            o[s:s + _BLOCK] = v
    return out  # type: ignore[return-value]


def word_matrices(words: Sequence[Sequence[int]], letters: int) -> Matrices:
    """The homomorphic image of each code word (letters ``1..letters``), one row per word."""
    fwd, inv = _letters(letters)
    table = np.concatenate([inv[:0:-1], fwd])  # row letters + c is the matrix of code c
    count = len(words)
    sizes = np.fromiter((len(w) for w in words), dtype=np.intp, count=count)
    flat = np.fromiter(itertools.chain.from_iterable(words), dtype=np.int64, count=int(sizes.sum()))
    order = np.argsort(-sizes, kind="stable")  # longest first: the words still growing are a prefix
    starts = (np.cumsum(sizes) - sizes)[order]
    longer = np.searchsorted(-sizes[order], -np.arange(int(sizes.max(initial=0))), side="left")
    out: Matrices = (np.ones(count, np.uint64), np.zeros(count, np.uint64),
                     np.zeros(count, np.uint64), np.ones(count, np.uint64))
    for j, stop in enumerate(longer.tolist()):
        m = table[flat[starts[:stop] + j] + letters]
        got = _mul((out[0][:stop], out[1][:stop], out[2][:stop], out[3][:stop]), (m[:, 0], m[:, 1], m[:, 2], m[:, 3]))
        for o, v in zip(out, got, strict=True):
            o[:stop] = v
    back = np.empty(count, dtype=np.intp)
    back[order] = np.arange(count)
    return _take(out, back)


def _inverse(m: Matrices) -> Matrices:
    """Inverses of determinant-1 matrices: ``[[d, -b], [-c, a]]``."""
    zero = np.uint64(0)
    return m[3], zero - m[1], zero - m[2], m[0]


def _key(m: Matrices) -> np.ndarray:
    """A 64-bit key per matrix (wrapping arithmetic; a collision only costs an exact check)."""
    k: np.ndarray = m[0] * np.uint64(0x9E3779B97F4A7C15)
    k += m[1] * np.uint64(0xC2B2AE3D27D4EB4F)
    k += m[2] * np.uint64(0x165667B19E3779F9)
    k += m[3] * np.uint64(0x27D4EB2F165667C5)
    return k


def _half(
    lengths: Sequence[FloatArray], mats: Sequence[Matrices], budget: float
) -> tuple[FloatArray, Matrices, np.ndarray]:
    """Every choice over the given pairs with total length within ``budget`` (sorted lists).

    Returns the lengths (summed left to right), the product matrices and the choices (one
    column per pair).  A choice is extended only while its length plus the shortest of the
    remaining pairs fits.
    """
    rest = [float(sum(ln[0] for ln in lengths[j + 1:])) for j in range(len(lengths))]
    keep = lengths[0] + rest[0] <= budget
    length = lengths[0][keep].copy()
    mat = _take(mats[0], np.flatnonzero(keep))
    choice = np.flatnonzero(keep)[:, None]
    for j in range(1, len(lengths)):
        nl = lengths[j]
        room = budget - rest[j] - length
        cnt = np.searchsorted(nl, room + 1e-9 * max(1.0, abs(budget)), side="right")
        if int(cnt.sum()) > MAX_ROWS:
            raise JoinTooLarge(int(cnt.sum()))
        row = np.repeat(np.arange(len(length)), cnt)
        col = np.arange(len(row)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        total = length[row] + nl[col]
        ok = total + rest[j] <= budget
        row, col = row[ok], col[ok]
        length = total[ok]
        mat = _products(mat, row, mats[j], col)
        choice = np.concatenate([choice[row], col[:, None]], axis=1)
    return length, mat, choice


def matches(
    lengths: Sequence[Sequence[float]],
    codes: Sequence[Sequence[Sequence[int]]],
    limit: float,
    *,
    letters: int | None = None,
    tick: Callable[[], None] | None = None,
) -> Iterator[tuple[int, ...]]:
    """Choices (one index per pair) whose words multiply to the empty word, within ``limit``.

    ``lengths[i]`` must be sorted increasingly; ``codes[i][k]`` is class ``k``'s code word.
    ``tick`` is called between chunks of work (it may raise to stop the run).  Each choice is
    yielded once, in increasing right-half length (ties by the right half's, then the left
    half's enumeration order).
    """
    for block in candidate_blocks(lengths, codes, limit, letters=letters, tick=tick):
        for row in block.tolist():
            choice = tuple(row)
            if closes(codes, choice):
                yield choice


def candidate_blocks(
    lengths: Sequence[Sequence[float]],
    codes: Sequence[Sequence[Sequence[int]]],
    limit: float,
    *,
    letters: int | None = None,
    tick: Callable[[], None] | None = None,
) -> Iterator[np.ndarray]:
    """:func:`matches` before its exact check: blocks of choices (one row each, one column per
    pair) within ``limit`` whose words' matrices match, in :func:`matches`' order.

    Every closing choice is in some block, once; a row whose words do not multiply to the empty
    word (a key or matrix collision, rare) fails :func:`closes`.  Raises :class:`JoinTooLarge`
    before the first block when a half would be too large.
    """
    n = len(lengths)
    if n < 2:
        raise CablebotError(f"the join needs at least two anchor pairs, got {n}")
    if any(len(ln) == 0 for ln in lengths):
        return
    nletters = letters if letters is not None else max((abs(c) for ws in codes for w in ws for c in w), default=0)
    lens = [np.asarray(ln, float) for ln in lengths]
    mats = [word_matrices(ws, nletters) for ws in codes]
    m = n // 2
    mins = [float(ln[0]) for ln in lens]
    left_l, left_m, left_c = _half(lens[:m], mats[:m], limit - sum(mins[m:]))
    if len(left_l) == 0:
        return
    lkeys = _key(left_m)
    del left_m
    order = np.argsort(lkeys)  # ties in any order: the candidates are put back in order below
    lkeys = lkeys[order]
    right_l, right_m, right_c = _half(lens[m:], mats[m:], limit - sum(mins[:m]))
    by_len = np.argsort(right_l, kind="stable")
    for s in range(0, len(by_len), _CHUNK):
        part = by_len[s:s + _CHUNK]
        for lidx, rpos in _candidates(lkeys, order, _key(_inverse(_take(right_m, part))), tick):
            ridx = part[rpos]
            ok = left_l[lidx] + right_l[ridx] <= limit
            lidx, rpos = lidx[ok], rpos[ok]
            first = np.lexsort((lidx, rpos))
            if len(first):
                yield np.concatenate([left_c[lidx[first]], right_c[part[rpos[first]]]], axis=1)


def _candidates(
    lkeys: np.ndarray, order: np.ndarray, want: np.ndarray, tick: Callable[[], None] | None
) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """``(left index, query position)`` arrays of equal keys, in slices of at most about :data:`MAX_ROWS`.

    ``lkeys`` are the left keys sorted (``order`` maps them back to left indices); the slices
    follow the queries' order.  The queries are looked up sorted (far fewer cache misses).
    """
    by_key = np.argsort(want)
    lo = np.empty(len(want), dtype=np.intp)
    hi = np.empty(len(want), dtype=np.intp)
    lo[by_key] = np.searchsorted(lkeys, want[by_key], side="left")
    hi[by_key] = np.searchsorted(lkeys, want[by_key], side="right")
    cnt = hi - lo
    ends = np.cumsum(cnt)
    cuts = np.searchsorted(ends, np.arange(MAX_ROWS, int(ends[-1]) if len(ends) else 0, MAX_ROWS), side="right")
    for a, b in itertools.pairwise([0, *sorted(set(cuts.tolist())), len(want)]):
        if tick is not None:
            tick()
        c = cnt[a:b]
        rpos = np.repeat(np.arange(a, b), c)
        lpos = np.arange(len(rpos)) - np.repeat(np.cumsum(c) - c, c) + np.repeat(lo[a:b], c)
        yield order[lpos], rpos


def closes(codes: Sequence[Sequence[Sequence[int]]], choice: tuple[int, ...]) -> bool:
    """Whether the choice's code words multiply to the empty word (exactly, Proposition 1)."""
    q: tuple[int, ...] = ()
    for i, k in enumerate(choice):
        q = multiply_codes(q, codes[i][k])
    return not q
