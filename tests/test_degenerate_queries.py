"""Degenerate queries and unambiguous words (issue 11, items 2 and 3; docs/design.md §3)."""

from __future__ import annotations

import json

import pytest

from cablebot.core.environment import Environment, Obstacle
from cablebot.core.errors import InvalidWordError
from cablebot.core.freegroup import MAX_LETTERS, Word
from cablebot.core.level import load_level
from cablebot.core.search import shortest_in_class, shortest_path, successive_classes
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import covering, level_workspaces
from cablebot.sandbox.cli import main

SQUARE = Environment(200, 200, (Obstacle.make("a", [(80, 80), (120, 80), (120, 120), (80, 120)], (100, 100)),))


def test_start_equal_to_goal_is_the_length_0_path_in_the_empty_class() -> None:
    g = VisibilityGraph(SQUARE)
    for search in (shortest_path, lambda g, s, t: next(successive_classes(g, s, t)),
                   lambda g, s, t: shortest_in_class(g, s, t, Word())):
        p = search(g, (10, 10), (10, 10))
        assert (p.length, p.word, p.points) == (0, Word(), ((10, 10), (10, 10)))
    loop = shortest_in_class(g, (10, 10), (10, 10), Word.parse("a"))
    assert loop.points[0] == loop.points[-1] == (10, 10) and loop.length > 160
    assert len(g) == g.n_fixed  # the query points were removed again


def test_tasks_on_a_workspace_boundary_count_as_covered() -> None:
    """(0, 100) and (100, 0) both lie on the wall sides of the uncrossed workspace."""
    level = load_level("one-square")
    spaces = level_workspaces(level)
    for task in [(0, 100), (100, 0), (200, 100), (100, 200)]:
        held = covering(spaces, [task])
        assert held == [b for b in spaces if b.contains(task)], task
        assert held, task


def test_the_empty_word_has_one_spelling() -> None:
    assert str(Word()) == "(empty)" and repr(Word()) == "Word.parse('(empty)')"
    assert Word.parse("(empty)") == Word.parse("") == Word.parse("a (empty) a^-1") == Word()
    assert Word.parse("e") == Word([("e", 1)])  # an ordinary letter now
    with pytest.raises(InvalidWordError, match="cannot read '1'"):
        Word.parse("1")


def test_an_obstacle_named_e_is_a_letter_like_any_other(tmp_path, capsys) -> None:
    level = {"format": 1, "name": "e", "bounds": [200, 200],
             "obstacles": [{"id": "e", "points": [[80, 80], [120, 80], [120, 120], [80, 120]]}],
             "anchors": [[0, 0], [0, 200], [200, 200], [200, 0]]}
    f = tmp_path / "e.json"
    f.write_text(json.dumps(level))
    assert main(["path", str(f), "--start", "10,100", "--goal", "190,100", "--word", "e", "--json"]) == 0
    (p,) = json.loads(capsys.readouterr().out)["paths"]
    assert p["word"] == "e" and max(y for _, y in p["points"]) == 120
    assert main(["path", str(f), "--start", "10,100", "--goal", "190,100", "--word", "(empty)", "--json"]) == 0
    (p,) = json.loads(capsys.readouterr().out)["paths"]
    assert p["word"] == "(empty)" and min(y for _, y in p["points"]) == 80


@pytest.mark.parametrize("text", ["a^99999999999999999999", "a^" + "9" * 5000, " ".join(["a"] * (MAX_LETTERS + 1))])
def test_huge_words_are_refused_before_they_are_built(text: str) -> None:
    with pytest.raises(InvalidWordError, match=f"more than {MAX_LETTERS} letters"):
        Word.parse(text)


def test_expect_prints_the_empty_word_like_everything_else(capsys) -> None:
    main(["expect", "paper-fig11", "--top", "1"])
    out = capsys.readouterr().out
    assert "(empty)" in out and " e " not in out and "| e" not in out


def test_tour_json_cable_words_read_in_the_direction_of_their_points(capsys) -> None:
    """docs/design.md §3: a cable runs robot -> anchor, and so does its word (paper-fig8 cable 2 was
    ``a^-1`` in the JSON beside points running the other way)."""
    from cablebot.core.homotopy import homotopy_word

    env = load_level("paper-fig8").environment
    assert main(["tour", "paper-fig8", "--json"]) == 0
    samples = json.loads(capsys.readouterr().out)["samples"]
    assert samples
    for s in samples:
        for c in s["cables"]:
            pts = [tuple(p) for p in c["points"]]
            assert pts[0] == tuple(s["robot"])
            assert c["word"] == str(homotopy_word(pts, env)), c
