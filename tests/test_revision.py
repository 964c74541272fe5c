"""Revision of h-signatures under moving obstacles (paper §IV-C-2, Table I, docs/design.md §4.6).

The oracle is geometric and shares no code with :mod:`cablebot.core.revision`: a polyline is deformed
by an explicit point-push (wherever it crosses the moving representative point's straight
motion it detours round the point's new position), then its word is read with the moved rays
(:func:`cablebot.core.homotopy.polyline_codes`).  A simultaneous motion is cut into sub-steps in which
the movers are pushed one after the other, each along its chord; that is the same braid as
moving them together when, within the sub-step, the convex hulls of the movers' positions keep
apart from each other, from the points at rest and from the path's ends (the cube of partial
moves then has no collision).  Before each push the word is realised as a fresh polyline
(lassos hanging from a corridor below every point), so the detours never pile up; that needs
distinct ``x`` in every configuration visited, the partial ones included.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, event, example, given
from hypothesis import strategies as st
from shapely.geometry import LineString, MultiPoint, Point

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.errors import InvalidWordError
from cablebot.core.freegroup import Word
from cablebot.core.homotopy import polyline_codes
from cablebot.core.level import Scenario, load_level
from cablebot.core.reconfigure import motion_stages
from cablebot.core.revision import Crossing, Sweep, apply_stages, revise, revise_literal, sweep_endpoint

IDS = ("a", "b", "c", "d")

# Table I of the paper, as (stage, mover, along, words after the stage).
TABLE_I = {
    "current": ["a", "a^-1 b^-1 g^-1", "g b g^-1", "g"],
    "P1": [("a", "b^-1", ["b^-1 a b", "b^-1 a^-1 g^-1", "g b g^-1", "g"]),
           ("a", "g^-1", ["b^-1 g^-1 a g b", "b^-1 g^-1 a^-1", "g b g^-1", "g"])],
    "P2": [("b", "g^-1", ["a", "a^-1 g^-1 b^-1", "b", "g"]),
           ("a", "g^-1", ["g^-1 a g", "g^-1 a^-1 b^-1", "b", "g"])],
    "P3": [("b", "a", ["a", "b^-1 a^-1 g^-1", "g a b a^-1 g^-1", "g"])],
}


# ------------------------------------------------------------------------------- oracle

def read_word(points: list[tuple[float, float]], reps: np.ndarray, ids=IDS) -> Word:
    return Word.from_codes(polyline_codes(points, reps), ids)


def _cross(ax: float, ay: float, bx: float, by: float) -> float:
    return ax * by - ay * bx


def push(points, z0, z1, delta: float):
    """Deform a polyline by pushing the puncture ``z0`` straight to ``z1``.

    A strand crossing the open motion segment is dragged ahead of the moving point: it runs
    along the segment on its own side, round the front of ``z1`` and back on the other side.
    """
    (x0, y0), (x1, y1) = z0, z1
    sx, sy = x1 - x0, y1 - y0
    norm = math.hypot(sx, sy)
    dx, dy = sx / norm, sy / norm
    nx, ny = -dy, dx
    out = [points[0]]
    for (px, py), (qx, qy) in itertools.pairwise(points):
        rx, ry = qx - px, qy - py
        den = _cross(rx, ry, sx, sy)
        if den != 0:
            t = _cross(x0 - px, y0 - py, sx, sy) / den
            u = _cross(x0 - px, y0 - py, rx, ry) / den
            if 0 < t < 1 and 0 < u < 1:
                cx, cy = px + t * rx, py + t * ry
                side = 1.0 if _cross(sx, sy, px - x0, py - y0) > 0 else -1.0
                ox, oy = side * delta * nx, side * delta * ny
                tx, ty = x1 + delta * dx, y1 + delta * dy
                out += [(cx + ox, cy + oy), (tx + ox, ty + oy), (tx - ox, ty - oy), (cx - ox, cy - oy)]
        out.append((qx, qy))
    return out


def realise(word: Word, reps: np.ndarray, ids, s, t, margin_points=(), shrink: float = 1.0):
    """A polyline from ``s`` to ``t`` whose word is ``word``: one thin lasso per letter.

    A lasso is the strip ``|x - x_i| < eps`` from below every point to above it, so it holds
    only ``zeta_i`` when the points' ``x`` are distinct.
    """
    if len({float(x) for x in reps[:, 0]}) != len(reps):
        raise AssertionError(f"realise: two points share an x, a lasso would hold both: {reps.tolist()}")
    xs = sorted({float(x) for x in reps[:, 0]} | {s[0], t[0]})
    gaps = [b - a for a, b in itertools.pairwise(xs)]
    eps = shrink * min(gaps + [1.0]) / 4
    ys = [float(y) for y in reps[:, 1]] + [s[1], t[1]] + [p[1] for p in margin_points]
    low, top = min(ys) - 1.0, max(ys) + 1.0
    pts = [s, (s[0] + eps / 3, s[1]), (s[0] + eps / 3, low)]
    for name, e in word:
        x = float(reps[ids.index(name), 0])
        loop = [(x + eps, low), (x + eps, top), (x - eps, top), (x - eps, low)]
        pts += loop if e == 1 else loop[::-1]
    pts += [(t[0] + eps / 3, low), (t[0] + eps / 3, t[1]), t]
    return pts, eps


def pushed_word(word: Word, reps: np.ndarray, i: int, z1, s, t, ids=IDS) -> Word:
    """Oracle for one straight move of representative point ``i``: realise, push, read."""
    track = LineString([reps[i], z1])
    others = [Point(r) for k, r in enumerate(reps) if k != i]
    for k in range(8):  # keep the lassos off the point's new position
        pts, eps = realise(word, reps, ids, s, t, margin_points=[z1], shrink=0.77**k)
        if LineString(pts).distance(Point(z1)) > eps / 10:
            break
    else:
        raise AssertionError(f"pushed_word: every realisation passes through {z1}")
    delta = eps * 1e-3
    if any(track.distance(q) <= 2 * delta for q in others):  # the fingers run within delta
        raise AssertionError("pushed_word: the track passes over another point")
    new = reps.copy()
    new[i] = z1
    return read_word(push(pts, tuple(reps[i]), tuple(z1), delta), new, ids)


def _x_gap(reps: np.ndarray, s, t) -> float:
    """Smallest x gap between points, or between a point and an end (exact ties allowed there)."""
    xs = sorted(float(x) for x in reps[:, 0])
    gaps = [b - a for a, b in itertools.pairwise(xs)]
    gaps += [abs(x - e[0]) for x in xs for e in (s, t) if x != e[0]]
    return min(gaps, default=math.inf)


def _positions(reps: np.ndarray, scenario: Scenario, ids, t: float) -> np.ndarray:
    off = scenario.offsets_at(t)
    return np.array([reps[i] + np.array(off.get(o, (0.0, 0.0))) for i, o in enumerate(ids)])


def _track(p0, p1):
    return Point(p0) if np.array_equal(p0, p1) else LineString([p0, p1])


TRACK_SEP = 1e-3  # within a sub-step, tracks keep this far apart (and from the path's ends)
X_SEP = 1e-4  # every configuration visited keeps its x this far apart


def _substep_ok(reps: np.ndarray, scenario: Scenario, ids, s, t, t0: float, t1: float) -> bool:
    """Do sequential straight pushes over ``[t0, t1]`` (movers in index order) realise the motion?

    Each mover stays in the convex hull of its positions at ``t0``, ``t1`` and the breakpoints
    between (its chord and its bent path both lie there); disjoint hulls make every partial
    motion collision-free, so the pushes along the chords give the same braid.
    """
    times = [t0, *(b for b in scenario.breakpoints() if t0 < b < t1), t1]
    pos = [_positions(reps, scenario, ids, u) for u in times]
    hulls = [MultiPoint([p[i] for p in pos]).convex_hull for i in range(len(ids))]
    hulls += [Point(s), Point(t)]
    moving = [i for i in range(len(ids)) if any(not np.array_equal(p[i], pos[0][i]) for p in pos)]
    for i in moving:
        if any(j != i and not (j in moving and j < i) and hulls[i].distance(hulls[j]) <= TRACK_SEP
               for j in range(len(hulls))):
            return False
    mixed = pos[0].copy()
    for i in moving:
        mixed[i] = pos[-1][i]
        if _x_gap(mixed, s, t) <= X_SEP:
            return False
    return True


def _cut(reps: np.ndarray, scenario: Scenario, ids, s, t, t0: float, t1: float) -> float:
    """A time near the middle of ``(t0, t1)`` whose configuration has distinct x."""
    for j in range(1, 50):
        tm = (t0 + t1) / 2 + (j // 2) * (-1) ** j * 1e-3 * (t1 - t0)
        if _x_gap(_positions(reps, scenario, ids, tm), s, t) > X_SEP:
            return tm
    raise AssertionError(f"oracle: no configuration with distinct x near t={(t0 + t1) / 2}")


def substeps(reps: np.ndarray, scenario: Scenario, ids, s, t, steps: int = 1) -> list[tuple[float, float]]:
    """The motion cut into ``steps`` (nudged) equal parts, each bisected until :func:`_substep_ok`."""
    cuts = [0.0, *(_cut(reps, scenario, ids, s, t, (k - 1) / steps, (k + 1) / steps) for k in range(1, steps)), 1.0]
    todo = list(itertools.pairwise(cuts))[::-1]
    out = []
    while todo:
        t0, t1 = todo.pop()
        if _substep_ok(reps, scenario, ids, s, t, t0, t1):
            out.append((t0, t1))
            continue
        if t1 - t0 < 1e-9:
            raise AssertionError(f"oracle: cannot cut the motion near t={t0}")
        tm = _cut(reps, scenario, ids, s, t, t0, t1)
        todo += [(tm, t1), (t0, tm)]
    return out


def oracle_scenario(word: Word, reps: np.ndarray, scenario: Scenario, ids, s, t, steps: int = 1) -> Word:
    """Oracle for a simultaneous motion: in each sub-step, each mover pushed in turn.

    ``steps`` only refines the cutting (the answer must not depend on it).
    """
    for t0, t1 in substeps(reps, scenario, ids, s, t, steps):
        p0, p1 = _positions(reps, scenario, ids, t0), _positions(reps, scenario, ids, t1)
        cur = p0.copy()
        for i in range(len(ids)):
            if not np.array_equal(p0[i], p1[i]):
                word = pushed_word(word, cur, i, p1[i], s, t, ids)
                cur[i] = p1[i]
    return word


def env_of(reps: np.ndarray, ids=IDS, size: float = 1000.0) -> Environment:
    h = 1e-3
    return Environment(size, size, tuple(
        Obstacle.make(ids[i], [(x - h, y - h), (x + h, y - h), (x + h, y + h), (x - h, y + h)], (x, y))
        for i, (x, y) in enumerate(reps.tolist())
    ))


def exact_word(word: Word, reps: np.ndarray, scenario: Scenario, s, t, ids=IDS) -> Word:
    stages = motion_stages(env_of(reps, ids), scenario, [s, t])
    hist = apply_stages(word, stages, start=0, end=1)
    return hist[-1] if hist else word


# ------------------------------------------------------------------------------- Table I

@pytest.mark.parametrize("exact", [True, False], ids=["push", "literal"])
@pytest.mark.parametrize("cfg", ["P1", "P2", "P3"])
def test_table_one_word_for_word(cfg: str, exact: bool) -> None:
    step = revise if exact else revise_literal
    words = [Word.parse(w) for w in TABLE_I["current"]]
    for mover, along, expected in TABLE_I[cfg]:
        words = [step(w, mover, along) for w in words]
        assert [str(w) for w in words] == expected


def test_table_one_from_the_level_motion() -> None:
    """paper-fig10's scenarios produce Table I's stages, and the stages Table I's words."""
    level = load_level("paper-fig10")
    words = [Word.parse(w) for w in TABLE_I["current"]]
    for sc in level.scenarios:
        stages = motion_stages(level.environment, sc, level.anchors)
        assert [(s.mover, s.along) for s in stages if isinstance(s, Crossing)] == [
            (m, a) for m, a, _ in TABLE_I[sc.name]
        ]
        assert not any(isinstance(s, Sweep) for s in stages)
        rows = [apply_stages(words[k], stages, start=k, end=(k + 1) % 4) for k in range(4)]
        for j, (_, _, expected) in enumerate(TABLE_I[sc.name]):
            assert [str(rows[k][j]) for k in range(4)] == expected


def test_table_one_footnote_before_simplification() -> None:
    """P2 stage 1 on ``g b g^-1``: the literal interchange gives ``b g g^-1`` before reducing."""
    assert str(Word.parse("b g g^-1")) == str(revise_literal("g b g^-1", "b", "g^-1")) == "b"


# ------------------------------------------------------------------------------- the maps

words_st = st.lists(st.tuples(st.sampled_from(IDS[:3]), st.sampled_from([1, -1])), max_size=8).map(Word)
pair_st = st.permutations(IDS[:3]).map(lambda p: (p[0], p[1]))


@given(words_st, words_st, pair_st, st.sampled_from([1, -1]))
def test_revise_is_an_automorphism(u: Word, v: Word, pair, e: int) -> None:
    mover, ray = pair
    along = ray if e == 1 else f"{ray}^-1"
    back = f"{ray}^-1" if e == 1 else ray
    assert revise(u * v, mover, along) == revise(u, mover, along) * revise(v, mover, along)
    assert revise(u.inverse(), mover, along) == revise(u, mover, along).inverse()
    assert revise(revise(u, mover, along), mover, back) == u


@given(words_st, st.sampled_from(IDS[:3]), st.sampled_from(["start", "end"]))
def test_sweeps_undo_each_other(w: Word, ray: str, at: str) -> None:
    there = sweep_endpoint(w, ray, at=at, direction="right")
    assert sweep_endpoint(there, ray, at=at, direction="left") == w
    assert len(there) in (len(w) - 1, len(w) + 1)


def test_words_as_strings_and_bad_input() -> None:
    assert revise("a", "a", Word.parse("b")) == Word.parse("b a b^-1")
    with pytest.raises(InvalidWordError):
        revise("a", "a", "b c")
    with pytest.raises(InvalidWordError):
        revise("a", "a", "a^-1")
    with pytest.raises(InvalidWordError):
        revise("a ^", "a", "b")
    with pytest.raises(ValueError):
        sweep_endpoint("a", "a", at="middle", direction="right")  # type: ignore[arg-type]


# ------------------------------------------------------------------------------- oracle tests

REPS3 = np.array([[4.0, 5.0], [10.0, 2.0], [16.0, 8.0]])


def _one_stage(word: Word, mover: int, ray: int, left_to_right: bool) -> Word:
    """Push ``mover`` over ``ray``'s ray (above its point), crossing no other ray."""
    reps = REPS3.copy()
    rx, ry = reps[ray]
    reps[mover] = (rx - 1.5 if left_to_right else rx + 1.5, ry + 4.0)
    z1 = (rx + 1.5 if left_to_right else rx - 1.5, ry + 4.5)
    return pushed_word(word, reps, mover, z1, (0.5, -3.0), (19.5, -3.0), IDS[:3])


@given(words_st, pair_st, st.booleans())
def test_push_oracle_agrees_with_revise(w: Word, pair, left_to_right: bool) -> None:
    mover, ray = IDS.index(pair[0]), IDS.index(pair[1])
    along = f"{pair[1]}^-1" if left_to_right else pair[1]
    assert _one_stage(w, mover, ray, left_to_right) == revise(w, pair[0], along)


def literal_disagreements(max_len: int = 3) -> list[tuple[str, str, str, str]]:
    """Every word up to ``max_len`` letters where the paper's rules and the push differ."""
    letters = [(n, e) for n in IDS[:3] for e in (1, -1)]
    out = []
    for k in range(1, max_len + 1):
        for combo in itertools.product(letters, repeat=k):
            w = Word(combo)
            if len(w) != k:
                continue
            for along in ("b^-1", "b"):
                lit, ex = revise_literal(w, "a", along), revise(w, "a", along)
                if lit != ex:
                    out.append((str(w), along, str(lit), str(ex)))
    return out


def test_literal_rules_disagree_with_the_push() -> None:
    """Where the paper's four rules go wrong, the explicit push sides with :func:`revise`.

    Mover ``a`` crossing ``r_b``.  Of the 16 two-letter cases (``a^±1`` next to ``b^±1``, either
    direction) the rules are right in only four, the interchanges ``b a``, ``a^-1 b^-1`` along
    ``b^-1`` and ``a b``, ``b^-1 a^-1`` along ``b``.  Wrong, e.g.: ``a b`` along ``b^-1``
    (rules ``b a``, push ``b^-1 a b b``), ``b a`` along ``b`` (``a b`` vs ``b b a b^-1``), and
    every ``a`` next to a ``b`` of the opposite exponent, which the rules leave alone
    (``a b^-1`` along ``b^-1``: push ``b^-1 a``).  110 disagreements up to three letters.
    """
    found = literal_disagreements(3)
    table = {(w, al): (lit, ex) for w, al, lit, ex in found}
    assert table[("a b", "b^-1")] == ("b a", "b^-1 a b b")
    assert table[("b^-1 a^-1", "b^-1")] == ("a^-1 b^-1", "b^-1 b^-1 a^-1 b")
    assert table[("b a", "b")] == ("a b", "b b a b^-1")
    assert table[("a b^-1", "b^-1")] == ("a b^-1", "b^-1 a")
    assert ("b a", "b^-1") not in table and ("a^-1 b^-1", "b^-1") not in table
    assert len(found) == 110
    assert len(literal_disagreements(2)) == 12
    for w, along, lit, ex in found:
        pushed = _one_stage(Word.parse(w), 0, 1, along == "b^-1")
        assert str(pushed) == ex != lit, (w, along)


coords = st.integers(min_value=1, max_value=19).map(float)


@given(
    st.lists(st.tuples(coords, coords), min_size=2, max_size=3, unique_by=lambda p: p[0]),
    st.lists(st.tuples(coords, coords), min_size=2, max_size=6),
    st.tuples(st.integers(-12, 12), st.integers(-12, 12)),
)
def test_straight_motion_of_any_path(reps_l, path, move) -> None:
    """A random polyline, one point moving straight (crossings, sweeps and half-open ties)."""
    assume(move != (0, 0))
    reps = np.array(reps_l)
    ids = IDS[: len(reps)]
    z0 = reps[0]
    z1 = z0 + np.array(move, float)
    assume(all(z1[0] != x for x in reps[1:, 0]))
    line = LineString([z0, z1]) if move != (0, 0) else None
    poly = LineString(path)
    assume(all(line.distance(Point(p)) > 1e-3 for p in path))
    assume(all(line.distance(Point(r)) > 1e-3 for r in reps[1:]))
    assume(all(poly.distance(Point(r)) > 1e-3 for r in [*reps, z1]))
    w0 = read_word(path, reps, ids)
    new = reps.copy()
    new[0] = z1
    tip = push(path, tuple(z0), tuple(z1), 1e-6)
    expected = read_word(tip, new, ids)
    sc = Scenario("p", 1.0, {"a": (tuple(map(float, move)),)})
    stages = motion_stages(env_of(reps, ids), sc, [path[0], path[-1]])
    crossings = sum(isinstance(x, Crossing) for x in stages)
    event(f"crossings: {crossings}, sweeps: {len(stages) - crossings}")
    assert exact_word(w0, reps, sc, path[0], path[-1], ids) == expected


def _min_gap(reps: np.ndarray, sc: Scenario, ids, fixed=()) -> float:
    """Exact closest approach of two points, or of a point and a ``fixed`` one, over the motion.

    On each leg the difference of two positions moves straight, so its least norm is the
    distance from the origin to a segment.
    """
    best = math.inf
    for t0, t1 in itertools.pairwise(sc.breakpoints()):
        p0, p1 = _positions(reps, sc, ids, t0), _positions(reps, sc, ids, t1)
        q0 = np.vstack([p0, np.reshape(fixed, (-1, 2))])
        q1 = np.vstack([p1, np.reshape(fixed, (-1, 2))])
        for i, j in itertools.combinations(range(len(q0)), 2):
            if i < len(reps):
                best = min(best, _track(q0[i] - q0[j], q1[i] - q1[j]).distance(Point(0, 0)))
    return best


step_st = st.tuples(st.integers(-12, 12), st.integers(-6, 6)).map(lambda p: (float(p[0]), float(p[1])))


@given(
    st.lists(st.tuples(st.integers(3, 17), st.integers(3, 12)), min_size=3, max_size=3, unique=True),
    st.dictionaries(st.sampled_from(IDS[:3]), st.lists(step_st, min_size=1, max_size=2), min_size=2),
    words_st,
    st.sampled_from([((0.0, 0.0), (20.0, 0.0)), ((5.5, 15.0), (14.5, 15.0)), ((9.0, 15.0), (13.0, 0.0))]),
)
@example(  # a partial step of the old uniform oracle put c right above a (equal x)
    [(3, 3), (16, 7), (9, 3)], {"c": [(5.0, 4.0)], "a": [(11.0, 0.0)]}, Word.parse("a"),
    ((0.0, 0.0), (20.0, 0.0)),
)
def test_simultaneous_motion_matches_stepwise_push(reps_l, moves, w, ends) -> None:
    """Several points moving at once through waypoints, paths between boundary points."""
    reps = np.array(reps_l, float) + np.array([0.1, 0.37]) * np.arange(3)[:, None]
    ids = IDS[:3]
    waypoints = {k: tuple(itertools.accumulate(v, lambda a, b: (a[0] + b[0], a[1] + b[1]))) for k, v in moves.items()}
    sc = Scenario("p", 1.0, waypoints)
    final = [reps[i] + np.array(sc.offsets_at(1.0).get(o, (0, 0))) for i, o in enumerate(ids)]
    assume(len({float(p[0]) for p in final}) == 3)
    assume(all(0.5 < p[1] < 14.5 for p in final))
    s, t = ends
    assume(_min_gap(reps, sc, ids) > 0.2)  # near passes included: the oracle cuts finer there
    assume(_min_gap(reps, sc, ids, [s, t]) > 0.01)  # a point over an end: the path is undefined
    exact = exact_word(w, reps, sc, s, t, ids)
    assume(len(exact) <= 60)
    event(f"stages: {len(motion_stages(env_of(reps, ids), sc, [s, t]))}")
    event(f"sub-steps: {len(substeps(reps, sc, ids, s, t))}")
    assert oracle_scenario(w, reps, sc, ids, s, t) == exact


def test_the_oracle_fails_loudly_on_equal_x() -> None:
    """Two points on one vertical: a lasso would hold both, so the oracle refuses."""
    reps = np.array([[14.0, 3.0], [16.1, 7.37], [14.0, 7.58]])
    with pytest.raises(AssertionError, match="share an x"):
        pushed_word(Word.parse("a"), reps, 2, (14.2, 7.74), (0.0, 0.0), (20.0, 0.0), IDS[:3])


def test_revision_depends_on_the_motion_not_only_the_end() -> None:
    """``a`` ends at the same place passing over ``b`` or under it: different words."""
    reps = np.array([[2.0, 5.0], [10.0, 5.0]])
    over = Scenario("over", 1.0, {"a": ((0.0, 5.0), (16.0, 5.0), (16.0, 0.0))})
    under = Scenario("under", 1.0, {"a": ((0.0, -4.0), (16.0, -4.0), (16.0, 0.0))})
    s, t = (0.0, 0.0), (20.0, 0.0)
    w = Word.parse("a")
    got = {exact_word(w, reps, sc, s, t, IDS[:2]) for sc in (over, under)}
    assert got == {Word.parse("b^-1 a b"), Word.parse("a")}
    for sc in (over, under):
        assert oracle_scenario(w, reps, sc, IDS[:2], s, t) == exact_word(w, reps, sc, s, t, IDS[:2])
