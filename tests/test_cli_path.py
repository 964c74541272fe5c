"""``cablebot path``: JSON schema, table, and clear errors with exit code 2."""

import json
import math

import pytest

from cablebot.core.freegroup import Word
from cablebot.core.homotopy import homotopy_word
from cablebot.core.level import parse_level
from cablebot.sandbox.cli import main

LEVEL = {
    "format": 1, "name": "cli-test", "bounds": [200, 200],
    "obstacles": [
        {"id": "a", "points": [[20, 115], [55, 115], [55, 140], [20, 140]], "rep": [35, 125]},
        {"id": "b", "points": [[65, 100], [125, 100], [125, 135], [85, 135], [85, 110], [65, 110]], "rep": [105, 125]},
        {"id": "g", "points": [[95, 10], [160, 10], [160, 20], [95, 20]], "rep": [125, 15]},
    ],
    "anchors": [[0, 0], [0, 200], [200, 200], [200, 0]],
}


@pytest.fixture
def level_file(tmp_path):
    p = tmp_path / "level.json"
    p.write_text(json.dumps(LEVEL))
    return str(p)


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_lists_classes_in_cost_order(capsys, level_file):
    code, out, _ = run(capsys, "path", level_file, "--start", "0,0", "--goal", "200,200", "--classes", "5", "--json")
    assert code == 0
    paths = json.loads(out)["paths"]
    assert len(paths) == 5
    env = parse_level(LEVEL).environment
    lengths = [p["length"] for p in paths]
    assert lengths == sorted(lengths)
    assert len({p["word"] for p in paths}) == 5
    for p in paths:
        pts = [tuple(q) for q in p["points"]]
        assert pts[0] == (0, 0) and pts[-1] == (200, 200)
        assert str(homotopy_word(pts, env)) == p["word"]
        assert math.isclose(sum(math.dist(a, b) for a, b in zip(pts, pts[1:])), p["length"], rel_tol=1e-6)


def test_word_option_gives_that_class(capsys, level_file):
    args = ["--start", "200,200", "--goal", "200,0", "--word", "g b g^-1", "--json"]
    code, out, _ = run(capsys, "path", level_file, *args)
    assert code == 0
    (p,) = json.loads(out)["paths"]
    assert Word.parse(p["word"]) == Word.parse("g b g^-1")
    assert p["points"] == [[200, 200], [85, 135], [65, 110], [65, 100], [200, 0]]


def test_table_output(capsys, level_file):
    code, out, _ = run(capsys, "path", level_file, "--start", "0,0", "--goal", "0,200", "--classes", "2")
    assert code == 0
    lines = out.strip().splitlines()
    assert lines[0].split()[:3] == ["#", "length", "word"]
    assert len(lines) == 3


@pytest.mark.parametrize("args, message", [
    (["--start", "30,130", "--goal", "200,200"], "(30, 130) is inside obstacle a"),
    (["--start", "0,0", "--goal", "300,0"], "outside the rectangle"),
    (["--start", "0,0", "--goal", "200,200", "--word", "zz"], "unknown obstacle 'zz'"),
    (["--start", "0,0", "--goal", "200,200", "--word", "a^x"], "cannot read"),
    (["--start", "0,0", "--goal", "200,200", "--classes", "0"], "--classes must be at least 1"),
])
def test_bad_requests_exit_2_with_a_message(capsys, level_file, args, message):
    code, out, err = run(capsys, "path", level_file, *args)
    assert code == 2 and out == ""
    assert message in err and "Traceback" not in err


def test_start_equal_to_goal_is_the_empty_path_of_length_0(capsys, level_file):
    code, out, _ = run(capsys, "path", level_file, "--start", "0,0", "--goal", "0,0", "--json")
    assert code == 0
    first = json.loads(out)["paths"][0]
    assert (first["word"], first["length"], first["points"]) == ("(empty)", 0, [[0, 0], [0, 0]])


def test_missing_level_and_bad_point(capsys, tmp_path):
    code, _, err = run(capsys, "path", str(tmp_path / "nope.json"), "--start", "0,0", "--goal", "1,1")
    assert code == 2 and "nope.json" in err
    with pytest.raises(SystemExit) as exc:
        main(["path", str(tmp_path / "x.json"), "--start", "0;0", "--goal", "1,1"])
    assert exc.value.code == 2
    assert "expected X,Y" in capsys.readouterr().err


def test_a_word_that_names_no_path_is_told_at_once(capsys, tmp_path):
    """A square standing on the floor: no path passes under it, so `(empty)` names no class
    from one side to the other (decided by the folded graph, not a search that gives up)."""
    level = tmp_path / "floor.json"
    level.write_text(json.dumps({"format": 1, "name": "floor", "bounds": [100, 100],
                                 "obstacles": [{"id": "a", "points": [[40, 0], [60, 0], [60, 20], [40, 20]]}],
                                 "anchors": [[0, 0], [100, 0], [100, 100], [0, 100]]}))
    args = ["path", str(level), "--start", "10,5", "--goal", "90,5", "--word"]
    assert main([*args, "(empty)"]) == 2
    assert "no path has the word (empty): it passes between obstacles that touch" in capsys.readouterr().err
    assert main([*args, "a^-1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["paths"][0]["word"] == "a^-1"
