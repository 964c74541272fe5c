"""Group laws of reduced words (docs/design.md §3) and their text forms."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cablebot.core.errors import InvalidWordError
from cablebot.core.freegroup import Word, invert_codes, multiply_codes, reduce_codes

letters = st.tuples(st.sampled_from(["a", "b", "g", "d_2"]), st.sampled_from([1, -1]))
words = st.lists(letters, max_size=12).map(Word)


def is_reduced(w: Word) -> bool:
    return all(x != (y[0], -y[1]) for x, y in zip(w.letters, w.letters[1:]))


@given(words, words, words)
def test_product_is_associative_and_reduced(x, y, z):
    assert (x * y) * z == x * (y * z)
    assert is_reduced(x * y)


@given(words)
def test_identity_and_inverse(w):
    e = Word()
    assert w * e == w == e * w
    assert w * w.inverse() == e == w.inverse() * w
    assert w.inverse().inverse() == w


@given(words, words)
def test_inverse_of_product(x, y):
    assert (x * y).inverse() == y.inverse() * x.inverse()


@given(words)
def test_text_forms_round_trip(w):
    assert Word.parse(str(w)) == w
    assert eval(repr(w), {"Word": Word}) == w
    assert hash(Word.parse(str(w))) == hash(w)


@given(st.lists(st.integers(-4, 4).filter(bool), max_size=14), st.lists(st.integers(-4, 4).filter(bool), max_size=14))
def test_code_words_agree_with_word(a, b):
    ids = ["a", "b", "c", "d"]
    ra, rb = reduce_codes(a), reduce_codes(b)
    prod = Word.from_codes(ra, ids) * Word.from_codes(rb, ids)
    assert Word.from_codes(multiply_codes(ra, rb), ids) == prod
    assert Word.from_codes(invert_codes(ra), ids) == Word.from_codes(ra, ids).inverse()
    assert prod.codes({n: i for i, n in enumerate(ids)}) == multiply_codes(ra, rb)


def test_parse_forms():
    assert str(Word.parse("a b^-1 g")) == "a b^-1 g"
    assert Word.parse("a^2 b^{-1}") == Word([("a", 1), ("a", 1), ("b", -1)])
    assert Word.parse("a^+1 a^-1") == Word() == Word.parse("") == Word.parse("(empty)")
    assert str(Word()) == "(empty)" and not Word()
    assert Word.parse("g b g^-1").exponent_sums(["a", "b", "g"]) == [0, 1, 0]


@pytest.mark.parametrize("text, fragment", [
    ("a^0", "exponent 0"), ("a^x", "cannot read"), ("1a", "cannot read"), ("a-1", "cannot read"),
])
def test_parse_errors_name_the_token(text, fragment):
    with pytest.raises(InvalidWordError, match=fragment):
        Word.parse(text)


def test_unknown_letter_is_reported():
    with pytest.raises(InvalidWordError, match="unknown obstacle 'z'"):
        Word.parse("a z").codes({"a": 0})
