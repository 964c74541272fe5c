"""h- and H-signatures (docs/design.md §3): additivity, reversal, independent shapely oracle."""

from hypothesis import given, settings
from hypothesis import strategies as st

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.freegroup import Word
from cablebot.core.homotopy import homology_vector, homotopy_word
from tests.oracles import crossing_word


def env3() -> Environment:
    # reps at integer x so that grid paths hit the rays' lines exactly (the half-open rule)
    return Environment(20, 20, (
        Obstacle.make("a", [(3, 3), (5, 3), (5, 5), (3, 5)], (4, 4)),
        Obstacle.make("b", [(9, 9), (11, 9), (11, 11), (9, 11)], (10, 10)),
        Obstacle.make("g", [(14, 2), (17, 2), (17, 4), (14, 4)], (15, 3)),
    ))


grid = st.tuples(st.integers(0, 20), st.integers(0, 20)).map(lambda p: (float(p[0]), float(p[1])))
polylines = st.lists(grid, min_size=2, max_size=8)


@given(polylines)
def test_reversal_inverts_the_word(pl):
    env = env3()
    assert homotopy_word(pl[::-1], env) == homotopy_word(pl, env).inverse()


@given(polylines, polylines)
def test_concatenation_multiplies_words(p, q):
    env = env3()
    q = [p[-1], *q]  # share the junction point
    assert homotopy_word(p + q[1:], env) == homotopy_word(p, env) * homotopy_word(q, env)


@given(polylines)
def test_subdividing_a_segment_on_a_ray_line_changes_nothing(pl):
    env = env3()
    # insert the point where each segment meets x = 10 (b's ray line), exactly on the line
    out = [pl[0]]
    for a, b in zip(pl, pl[1:]):
        if (a[0] - 10) * (b[0] - 10) < 0:
            t = (10 - a[0]) / (b[0] - a[0])
            out.append((10.0, a[1] + t * (b[1] - a[1])))
        out.append(b)
    assert homotopy_word(out, env) == homotopy_word(pl, env)


@given(polylines)
def test_word_matches_shapely_ray_intersections(pl):
    env = env3()
    assert homotopy_word(pl, env) == Word(crossing_word(env, pl))


@given(polylines)
def test_homology_is_the_abelianised_word(pl):
    env = env3()
    assert homology_vector(pl, env).tolist() == homotopy_word(pl, env).exponent_sums(env.ids)


def test_signs_follow_the_paper():
    env = env3()
    assert str(homotopy_word([(12, 15), (8, 15)], env)) == "b"  # right to left: +1
    assert str(homotopy_word([(8, 15), (12, 15)], env)) == "b^-1"
    assert str(homotopy_word([(8, 5), (12, 5)], env)) == "(empty)"  # below the representative point
    assert str(homotopy_word([(0, 20), (20, 20)], env)) == "a^-1 b^-1 g^-1"  # the top edge counts


def test_vertex_on_the_ray_line_counts_once():
    env = env3()
    # a path that touches x = 10 at a vertex and turns back crosses nothing
    assert str(homotopy_word([(12, 15), (10, 16), (12, 17)], env)) == "(empty)"
    # from the left, touching the line and going back left: x = 10 counts as right, so it crosses and returns
    assert str(homotopy_word([(8, 15), (10, 16), (8, 17)], env)) == "(empty)"
    assert str(homotopy_word([(8, 15), (10, 16), (12, 17)], env)) == "b^-1"


def test_task_points_as_extra_representatives():
    loop = [(1, 1), (19, 1), (19, 19), (1, 19), (1, 1)]  # counter-clockwise
    assert homology_vector(loop, [(6, 6), (30, 6)]).tolist() == [1, 0]
    assert homology_vector(loop[::-1], [(6, 6)]).tolist() == [-1]


@settings(deadline=None)
@given(st.integers(0, 10**6), st.integers(1, 40), st.integers(1, 60), st.booleans())
def test_segments_codes_equals_one_segment_at_a_time(seed, n_reps, m, shared_x):
    """The batched ray crossings (sorted rays, binary search) against :func:`segment_codes`, on a grid;
    the words walked back are the inverses.  ``shared_x``: rays may share a line (ties)."""
    import numpy as np

    from cablebot.core.freegroup import invert_codes
    from cablebot.core.homotopy import segment_codes, segments_codes, segments_codes_both

    rng = np.random.default_rng(seed)
    xs = rng.integers(0, 8, n_reps) if shared_x else rng.permutation(41)[:n_reps] * 0.5
    reps = np.column_stack([xs, rng.integers(0, 20, n_reps)]).astype(float)
    P, Q = rng.integers(0, 21, (m, 2)).astype(float), rng.integers(0, 21, (m, 2)).astype(float)
    one = [segment_codes(tuple(p), tuple(q), reps) for p, q in zip(P, Q, strict=True)]
    assert segments_codes(P, Q, reps) == one
    fwd, back = segments_codes_both(P, Q, reps)
    assert fwd == one and back == [invert_codes(c) for c in one]
