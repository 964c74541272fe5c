"""The fast, anytime workspace enumeration against the reference (§III-F..H) and brute force."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core.enumeration import Budget, enumerate_workspaces, stream_workspaces
from cablebot.core.environment import Environment
from cablebot.core.freegroup import multiply_codes, reduce_codes
from cablebot.core.geometry import segments_meet
from cablebot.core.join import matches
from cablebot.core.search import successive_classes
from cablebot.core.untangled import (
    ClassSearch,
    remaining_lengths,
    shortest_length,
    tables,
    untangled_classes,
    unwind,
)
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import WorkspaceError, valid_boundaries
from tests.scenes import random_environment


def _corners(env: Environment) -> list[tuple[float, float]]:
    s = env.width
    return [(0.0, 0.0), (0.0, s), (s, s), (s, 0.0)]


@st.composite
def cluttered(draw: st.DrawFn) -> tuple[Environment, list[tuple[float, float]], float]:
    """Random scenes as in the benchmarks (4 corner anchors, L a multiple of the perimeter)."""
    n = draw(st.integers(1, 7))
    env = random_environment(n, draw(st.integers(0, 10_000)), size=draw(st.sampled_from([100, 140, 180])))
    anchors = _corners(env)
    if draw(st.booleans()):
        anchors.reverse()
    return env, anchors, 4 * env.width * draw(st.floats(1.0, 1.22))


def _key(bs: list) -> list:
    return [(b.words, round(b.area, 9), round(b.length, 9), tuple(p.points for p in b.paths)) for b in bs]


# ------------------------------------------------------------------ equality with the reference
@given(cluttered())
def test_fast_equals_reference_on_random_scenes(scene: tuple) -> None:
    env, anchors, limit = scene
    g = VisibilityGraph(env, anchors)
    fast = valid_boundaries(env, anchors, limit, graph=g)
    assert _key(fast) == _key(valid_boundaries(env, anchors, limit, graph=g, method="reference"))


@given(cluttered())
@settings(max_examples=25)
def test_pair_search_equals_reference_search(scene: tuple) -> None:
    env, anchors, limit = scene
    g = VisibilityGraph(env, anchors)
    s, t = g.n_corners, g.n_corners + 1
    cap = limit / 3
    fast = sorted((round(c, 9), codes) for c, codes, _ in untangled_classes(g, s, t, cap))
    ref = sorted((round(p.length, 9), p.word.codes(env.index))
                 for p in successive_classes(g, s, t, limit=cap, simple=True))
    assert fast == ref


@pytest.mark.parametrize("n, seed, factor", [(10, 0, 1.1), (10, 1, 1.15), (12, 3, 1.1)])
def test_fast_equals_reference_on_cluttered_scenes(n: int, seed: int, factor: float) -> None:
    env = random_environment(n, seed)
    anchors = _corners(env)
    g = VisibilityGraph(env, anchors)
    limit = factor * 4 * env.width
    fast = valid_boundaries(env, anchors, limit, graph=g)
    assert _key(fast) == _key(valid_boundaries(env, anchors, limit, graph=g, method="reference"))


@given(cluttered(), st.lists(st.floats(0.0, 1.0), min_size=1, max_size=4))
@settings(max_examples=25)
def test_class_search_in_bands_equals_the_reference_search(scene: tuple, cuts: list[float]) -> None:
    """Bands deliver each class once, in length order, and all of them: as Dijkstra does in one go."""
    env, anchors, limit = scene
    g = VisibilityGraph(env, anchors)
    s, t = g.n_corners, g.n_corners + 1
    cap = limit / 3
    search = ClassSearch(g, s, t, cap)
    got = [c for band in sorted(cuts) + [1.0] for c in search.upto(search.first + band * (cap - search.first))]
    assert [c for c, _, _ in got] == sorted(c for c, _, _ in got) and search.exhausted
    ref = sorted((round(p.length, 9), p.word.codes(env.index), p.points)
                 for p in successive_classes(g, s, t, limit=cap, simple=True))
    assert sorted((round(c, 9), codes, tuple(g.points[v] for v in unwind(tr))) for c, codes, tr in got) == ref


def test_a_cancelled_class_search_returns_no_cut_band() -> None:
    env = random_environment(8, 5)
    g = VisibilityGraph(env, _corners(env))
    cap = 1.2 * 2 * env.width
    assert len(ClassSearch(g, g.n_corners, g.n_corners + 1, cap).upto(cap)) > 100
    search = ClassSearch(g, g.n_corners, g.n_corners + 1, cap, cancelled=lambda: True)
    assert search.upto(cap) == [] and search.stopped and search.upto(cap) == []
    assert not search.exhausted  # its band's states are gone: classes nobody saw may remain


def test_a_budget_at_the_end_of_a_long_band_stops_before_filing_it() -> None:
    """The band's last slice ends with the budget gone: the search stops rather than sort and file
    the band (a million classes take seconds); it is then neither exhausted nor usable."""
    env = random_environment(8, 5)
    g = VisibilityGraph(env, _corners(env))
    cap = 1.2 * 2 * env.width
    pauses = sum(1 for _ in ClassSearch(g, g.n_corners, g.n_corners + 1, cap).sliced(cap, 64))
    late = [False]
    search = ClassSearch(g, g.n_corners, g.n_corners + 1, cap, cancelled=lambda: late[0])
    for i, _ in enumerate(search.sliced(cap, 64)):
        late[0] = i == pauses - 1  # from the last pause on, the budget is gone
    assert pauses > 1 and search.stopped and search.taken == [] and not search.exhausted


@given(cluttered(), st.integers(1, 64))
@settings(max_examples=15)
def test_a_band_in_slices_gives_the_classes_of_the_band_in_one_go(scene: tuple, slice_: int) -> None:
    """:meth:`ClassSearch.sliced` yields between slices of a few expansions and ends with exactly
    the classes :meth:`upto` returns; a band abandoned between slices leaves the search stopped."""
    env, anchors, limit = scene
    g = VisibilityGraph(env, anchors)
    s, t, cap = g.n_corners, g.n_corners + 1, limit / 3
    whole = ClassSearch(g, s, t, cap).upto(cap)
    search = ClassSearch(g, s, t, cap)
    pauses = sum(1 for _ in search.sliced(cap, slice_))
    assert search.taken == whole and search.exhausted
    assert pauses >= (search.expanded - 1) // slice_  # it paused after every slice but the last
    if pauses:
        cut = ClassSearch(g, s, t, cap)
        band = cut.sliced(cap, slice_)
        next(band)
        band.close()
        assert cut.stopped and cut.upto(cap) == []


def test_classes_come_in_increasing_length() -> None:
    env = random_environment(8, 5)
    g = VisibilityGraph(env, _corners(env))
    lengths = [c for c, _, _ in untangled_classes(g, g.n_corners, g.n_corners + 1, 1.2 * 2 * env.width)]
    assert len(lengths) > 20 and lengths == sorted(lengths)


# ------------------------------------------------------------------ the pieces against oracles
def test_edge_meets_table_is_segments_meet() -> None:
    env = random_environment(6, 11, size=120)
    g = VisibilityGraph(env, _corners(env))
    t = tables(g)
    segs = [((a, b), (c, d)) for a, b, c, d in t.ends.tolist()]
    for k, (p, q) in enumerate(segs):
        row = t.meets(k)
        assert [bool(row >> j & 1) for j in range(len(segs))] == [segments_meet(p, q, r, s) for r, s in segs]


@given(st.integers(0, 10_000))
@settings(max_examples=20)
def test_remaining_lengths_are_consistent_and_exact_at_the_start(seed: int) -> None:
    from cablebot.core.search import shortest_path

    env = random_environment(5, seed, size=120)
    anchors = _corners(env)
    g = VisibilityGraph(env, anchors)
    t = tables(g)
    s, goal = g.n_corners, g.n_corners + 2
    rest = remaining_lengths(g, goal)
    for de in range(len(t.head)):
        for nde, _, length, _, _ in t.taut(de):
            assert rest[de] <= length + rest[nde] + 1e-9
    assert math.isclose(shortest_length(g, s, rest), shortest_path(g, anchors[0], anchors[2]).length)


def _brute_matches(codes: list[list[tuple[int, ...]]], lengths: list[list[float]], limit: float) -> set:
    out = set()
    for choice in itertools.product(*(range(len(ws)) for ws in codes)):
        q: tuple[int, ...] = ()
        for i, k in enumerate(choice):
            q = multiply_codes(q, codes[i][k])
        if not q and sum(lengths[i][k] for i, k in enumerate(choice)) <= limit:
            out.add(choice)
    return out


@given(st.lists(st.lists(st.lists(st.sampled_from([1, -1, 2, -2, 3]), max_size=3), min_size=1, max_size=5),
                min_size=2, max_size=4),
       st.integers(0, 1000))
def test_join_matches_brute_force(words: list[list[list[int]]], seed: int) -> None:
    rng = np.random.default_rng(seed)
    codes = [[reduce_codes(w) for w in ws] for ws in words]
    lengths = [sorted(rng.uniform(1, 3, len(ws)).tolist()) for ws in words]
    limit = float(rng.uniform(2, 3.0 * len(words)))
    got = list(matches(lengths, codes, limit))
    assert len(got) == len(set(got)) and set(got) == _brute_matches(codes, lengths, limit)
    half = len(codes) // 2  # the documented order: increasing right-half length
    rights = [sum((lengths[i][k] for i, k in enumerate(c) if i >= half), 0.0) for c in got]
    assert rights == sorted(rights)


@given(st.lists(st.lists(st.sampled_from([1, -1, 2, -2, 5, -5]), max_size=12), min_size=1, max_size=30))
@settings(max_examples=50)
def test_word_matrices_are_products_of_the_letter_matrices(words: list[list[int]]) -> None:
    """Each word's image is the product of its letters' matrices, in Python integers mod 2^64."""
    from cablebot.core.join import _letters, word_matrices

    fwd, inv = _letters(5)

    def product(word: tuple[int, ...]) -> tuple[int, ...]:
        a, b, c, d = 1, 0, 0, 1
        for x in word:
            e, f, g, h = (int(v) for v in (fwd[x] if x > 0 else inv[-x]))
            a, b, c, d = a * e + b * g, a * f + b * h, c * e + d * g, c * f + d * h
        return tuple(v % 2**64 for v in (a, b, c, d))

    codes = [reduce_codes(w) for w in words]
    got = word_matrices(codes, 5)
    assert [tuple(int(x[i]) for x in got) for i in range(len(codes))] == [product(w) for w in codes]
    assert all(product((k, -k)) == (1, 0, 0, 1) for k in range(1, 6))  # inverses are inverses


@pytest.mark.parametrize("seed", range(4))
def test_join_is_exact_when_every_key_collides(monkeypatch: pytest.MonkeyPatch, seed: int) -> None:
    """The matrix keys only shortlist: with all keys equal the exact word check must decide."""
    import cablebot.core.join as join

    rng = np.random.default_rng(seed)
    codes = [[reduce_codes(rng.choice([1, -1, 2, -2], int(rng.integers(0, 4))).tolist()) for _ in range(5)]
             for _ in range(4)]
    lengths = [sorted(rng.uniform(1, 3, 5).tolist()) for _ in range(4)]
    monkeypatch.setattr(join, "_key", lambda m: np.zeros(len(m[0]), dtype=np.uint64))
    got = list(matches(lengths, codes, 10.0))
    assert len(got) == len(set(got)) and set(got) == _brute_matches(codes, lengths, 10.0)


# ------------------------------------------------------------------ anytime: stream, budget, cancel
def test_stream_delivers_the_full_list_in_deepening_steps() -> None:
    env = random_environment(8, 3)
    anchors = _corners(env)
    limit = 1.2 * 4 * env.width
    reports = list(stream_workspaces(env, anchors, limit, levels=4, interval=0.0))
    streamed = [b for r in reports for b in r.new]
    full = valid_boundaries(env, anchors, limit)
    assert sorted(_key(streamed), key=str) == sorted(_key(full), key=str) and len(full) > 10
    assert reports[-1].complete and reports[-1].found == len(full)
    found = [r.found for r in reports]
    assert found == sorted(found)
    # after each step every workspace no longer than its length has been streamed
    for k, r in enumerate(reports):
        so_far = {b.words for q in reports[: k + 1] for b in q.new}
        assert {b.words for b in full if b.length <= r.length} <= so_far


def test_budget_stops_with_a_partial_valid_list() -> None:
    env = random_environment(10, 0)
    anchors = _corners(env)
    limit = 1.3 * 4 * env.width
    calls = itertools.count()
    run = enumerate_workspaces(env, anchors, limit, cancelled=lambda: next(calls) > 3)
    assert not run.complete and run.progress.stopped == "cancelled"
    full = {b.words for b in valid_boundaries(env, anchors, limit)}
    assert {b.words for b in run.workspaces} <= full
    # cancel once the first deepening step is done: everything up to its length is there
    stop = [False]
    got = []
    for report in stream_workspaces(env, anchors, limit, cancelled=lambda: stop[0], interval=0.0):
        got += report.new
        stop[0] = report.length > 0
    assert report.stopped == "cancelled" and 0 < report.length < limit
    assert {b.words for b in valid_boundaries(env, anchors, report.length)} <= {b.words for b in got} < full
    timed = enumerate_workspaces(env, anchors, limit, budget=Budget(seconds=1e-6))
    assert not timed.complete and timed.progress.stopped == "budget"
    assert str(timed.progress).startswith(f"stopped at budget: {len(timed.workspaces)} found, not complete")


def test_memory_budget_and_bad_budgets() -> None:
    env = random_environment(3, 1, size=100)
    run = enumerate_workspaces(env, _corners(env), 1.1 * 400, budget=Budget(megabytes=500))
    assert run.complete
    with pytest.raises(WorkspaceError, match="seconds must be positive"):
        Budget(seconds=0)
    with pytest.raises(WorkspaceError, match="parallel"):
        valid_boundaries(env, _corners(env), 500, parallel=True)


# ------------------------------------------------------------------ the command line
def test_cli_json_says_complete_and_the_budget_marks_a_partial_list(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from cablebot.sandbox.cli import main

    assert main(["workspaces", "paper-fig7", "--json"]) == 0
    full = json.loads(capsys.readouterr().out)
    assert full["complete"] is True and len(full["workspaces"]) > 0
    assert main(["workspaces", "paper-fig7", "--limit", "1600", "--budget", "1e-6", "--json"]) == 0
    out = capsys.readouterr()
    partial = json.loads(out.out)
    assert partial["complete"] is False
    assert "stopped at the time budget:" in out.err and "not complete" in out.err and "--budget / --memory" in out.err
    assert main(["expect", "paper-fig11", "--limit", "1300", "--budget", "1e-6", "--json"]) == 0
    out = capsys.readouterr()
    assert json.loads(out.out)["complete"] is False and "cablebot expect: stopped at the time budget" in out.err
    assert main(["expect", "paper-fig11", "--limit", "1300", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["complete"] is True


def test_cli_rejects_a_bad_budget(capsys: pytest.CaptureFixture[str]) -> None:
    from cablebot.sandbox.cli import main

    with pytest.raises(SystemExit) as exc:
        main(["workspaces", "paper-fig7", "--budget", "-1"])
    assert exc.value.code == 2 and "--budget: must be 0 (no limit) or a positive number" in capsys.readouterr().err


def test_join_in_slices_and_too_large_a_join(monkeypatch: pytest.MonkeyPatch) -> None:
    import cablebot.core.join as join

    codes = [[(), ()]] * 4  # every choice closes: 16 candidates from 4 x 4 half choices
    lengths = [[1.0, 2.0]] * 4
    monkeypatch.setattr(join, "MAX_ROWS", 4)  # halves fit, the 16 candidates come in slices
    got = list(matches(lengths, codes, 100.0))
    assert len(got) == 16 and set(got) == set(itertools.product(range(2), repeat=4))
    monkeypatch.setattr(join, "MAX_ROWS", 3)
    with pytest.raises(join.JoinTooLarge, match="smaller length limit"):
        list(matches(lengths, codes, 100.0))


@given(st.integers(0, 10_000), st.integers(0, 7))
@settings(max_examples=20)
def test_shortest_in_class_with_graph_distances_equals_the_euclidean_search(seed: int, k: int) -> None:
    from cablebot.core.search import graph_distances, shortest_in_class

    env = random_environment(5, seed, size=120)
    anchors = _corners(env)
    g = VisibilityGraph(env, anchors)
    s, t = g.n_corners, g.n_corners + 2
    target = list(itertools.islice(successive_classes(g, s, t), k + 1))[-1]
    plain = shortest_in_class(g, s, t, target.word)
    bounded = shortest_in_class(g, s, t, target.word, bound=graph_distances(g, t))
    assert bounded.word == plain.word and math.isclose(bounded.length, plain.length, rel_tol=1e-12)
    with pytest.raises(ValueError, match="vertex ids"):
        shortest_in_class(g, anchors[0], t, target.word, bound=graph_distances(g, t))
