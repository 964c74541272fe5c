"""Algorithm 2 as a vectorised meet in the middle (§III-G, Proposition 1).

A choice of one class per anchor pair closes a workspace boundary only when the product of its
words is the empty word.  Split the pairs into two halves: the product is empty exactly when
the left half's product equals the inverse of the right half's.  Both halves are enumerated as
numpy arrays over length-sorted class lists (a choice is never built when the lengths already
exceed the limit), and matched by sorting.

Words are compared through a group homomorphism into ``SL(2, Z_p)``: every obstacle letter maps
to a fixed random matrix, a word to the product of its letters' matrices.  Equal words have
equal matrices, so no match is ever missed; the (rare) unequal words whose matrices collide are
removed by multiplying the candidates' words exactly (:func:`~cablebot.core.freegroup.multiply_codes`).
The length test is the reference's, ``(l_1 + l_2) + (l_3 + l_4) <= L``, in the same order.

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

__all__ = ["word_matrices", "matches", "JoinTooLarge", "MAX_ROWS"]

_P = 2_147_483_647  # the prime 2^31 - 1: products of two residues stay below 2^62
_SEED = 20240613
_CHUNK = 1 << 20  # half-product rows built at once
IntMatrix = np.ndarray  # (..., 4) int64 rows: the entries a, b, c, d of [[a, b], [c, d]] mod p


MAX_ROWS = 10_000_000
"""Most half choices the join builds (about 60 bytes each): beyond, :class:`JoinTooLarge`."""


class JoinTooLarge(CablebotError):
    """The meet in the middle would build more half choices than :data:`MAX_ROWS`."""

    def __init__(self, rows: int) -> None:
        super().__init__(f"the join of Alg. 2 would build {rows:,} half choices (more than {MAX_ROWS:,}): "
                         "give a smaller length limit, or a budget to get the shorter workspaces")
        self.rows = rows


@functools.lru_cache(maxsize=8)
def _letters(n: int) -> tuple[IntMatrix, IntMatrix]:
    """Random matrices of determinant 1 for letters 1..n (row k), and their inverses."""
    rng = random.Random(_SEED)  # fixed: the same words always get the same matrices
    rows, inverses = [], []
    for _ in range(n + 1):
        a, b, c = rng.randrange(1, _P), rng.randrange(_P), rng.randrange(_P)
        d = (1 + b * c) * pow(a, _P - 2, _P) % _P
        rows.append((a, b, c, d))
        inverses.append((d, -b % _P, -c % _P, a))
    return np.array(rows, dtype=np.int64), np.array(inverses, dtype=np.int64)


def _mul(x: IntMatrix, y: IntMatrix) -> IntMatrix:
    """Row-wise 2x2 products modulo p."""
    a = (x[:, 0] * y[:, 0] % _P + x[:, 1] * y[:, 2] % _P) % _P
    b = (x[:, 0] * y[:, 1] % _P + x[:, 1] * y[:, 3] % _P) % _P
    c = (x[:, 2] * y[:, 0] % _P + x[:, 3] * y[:, 2] % _P) % _P
    d = (x[:, 2] * y[:, 1] % _P + x[:, 3] * y[:, 3] % _P) % _P
    return np.stack([a, b, c, d], axis=1)


def word_matrices(words: Sequence[Sequence[int]], letters: int) -> IntMatrix:
    """The homomorphic image of each code word (letters ``1..letters``), one row per word."""
    fwd, inv = _letters(letters)
    out = np.tile(np.array([1, 0, 0, 1], dtype=np.int64), (len(words), 1))
    sizes = np.fromiter((len(w) for w in words), dtype=np.intp, count=len(words))
    flat = np.fromiter(itertools.chain.from_iterable(words), dtype=np.int64, count=int(sizes.sum()))
    starts = np.cumsum(sizes) - sizes
    for j in range(int(sizes.max(initial=0))):
        rows = np.flatnonzero(sizes > j)
        code = flat[starts[rows] + j]
        mats = np.where((code > 0)[:, None], fwd[np.abs(code)], inv[np.abs(code)])
        out[rows] = _mul(out[rows], mats)
    return out


def _inverse(m: IntMatrix) -> IntMatrix:
    return np.stack([m[:, 3], (_P - m[:, 1]) % _P, (_P - m[:, 2]) % _P, m[:, 0]], axis=1)


def _key(m: IntMatrix) -> np.ndarray:
    """A 64-bit key per matrix (wrapping arithmetic; a collision only costs an exact check)."""
    u = m.astype(np.uint64)
    k: np.ndarray = (u[:, 0] * np.uint64(0x9E3779B97F4A7C15) + u[:, 1] * np.uint64(0xC2B2AE3D27D4EB4F)
                     + u[:, 2] * np.uint64(0x165667B19E3779F9) + u[:, 3] * np.uint64(0x27D4EB2F165667C5))
    return k


def _half(
    lengths: Sequence[FloatArray], mats: Sequence[IntMatrix], budget: float
) -> tuple[FloatArray, IntMatrix, np.ndarray]:
    """Every choice over the given pairs with total length within ``budget`` (sorted lists).

    Returns the lengths (summed left to right), the product matrices and the choices (one
    column per pair).  A choice is extended only while its length plus the shortest of the
    remaining pairs fits.
    """
    rest = [float(sum(ln[0] for ln in lengths[j + 1:])) for j in range(len(lengths))]
    keep = lengths[0] + rest[0] <= budget
    length = lengths[0][keep].copy()
    mat = mats[0][keep]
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
        mat = _mul(mat[row], mats[j][col])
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
    yielded once, in increasing right-half length.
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
    order = np.argsort(_key(left_m), kind="stable")
    right_l, right_m, right_c = _half(lens[m:], mats[m:], limit - sum(mins[:m]))
    lkeys = _key(left_m)[order]
    by_len = np.argsort(right_l, kind="stable")
    for s in range(0, len(by_len), _CHUNK):
        part = by_len[s:s + _CHUNK]
        for lidx, ridx in _candidates(lkeys, order, part, _key(_inverse(right_m[part])), tick):
            ok = left_l[lidx] + right_l[ridx] <= limit
            for li, ri in zip(lidx[ok].tolist(), ridx[ok].tolist(), strict=True):
                choice = (*left_c[li].tolist(), *right_c[ri].tolist())
                if _empty(codes, choice):
                    yield choice


def _candidates(
    lkeys: np.ndarray, order: np.ndarray, part: np.ndarray, want: np.ndarray, tick: Callable[[], None] | None
) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """``(left, right)`` index arrays of equal keys, in slices of at most about :data:`MAX_ROWS`."""
    lo = np.searchsorted(lkeys, want, side="left")
    cnt = np.searchsorted(lkeys, want, side="right") - lo
    ends = np.cumsum(cnt)
    cuts = np.searchsorted(ends, np.arange(MAX_ROWS, int(ends[-1]) if len(ends) else 0, MAX_ROWS), side="right")
    for a, b in itertools.pairwise([0, *sorted(set(cuts.tolist())), len(part)]):
        if tick is not None:
            tick()
        c = cnt[a:b]
        ridx = np.repeat(part[a:b], c)
        lpos = np.arange(len(ridx)) - np.repeat(np.cumsum(c) - c, c) + np.repeat(lo[a:b], c)
        yield order[lpos], ridx


def _empty(codes: Sequence[Sequence[Sequence[int]]], choice: tuple[int, ...]) -> bool:
    q: tuple[int, ...] = ()
    for i, k in enumerate(choice):
        q = multiply_codes(q, codes[i][k])
    return not q
