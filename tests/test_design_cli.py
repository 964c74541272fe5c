"""``cablebot design``: the table, the JSON, fixed winches, the budget, the local pool, errors."""

from __future__ import annotations

import json

import pytest

from cablebot.sandbox.cli import main


def _json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, object]:
    assert main(["design", *args, "--json"]) == 0
    return json.loads(capsys.readouterr().out)  # type: ignore[no-any-return]


def test_table_names_the_best_design_and_the_levels_own(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", "three-winches", "--step", "50", "--workers", "1"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines[0].startswith("3 winches (0 fixed) on bottom, right, top, left; objective: largest workspace")
    assert lines[3].split()[:2] == ["1", "20000.0"]
    assert "the level's own winches: 15000.0  (0, 0) (0, 150) (200, 50)" in out


def test_json_pool_and_one_process_agree(capsys: pytest.CaptureFixture[str]) -> None:
    one = _json(capsys, "three-winches", "--step", "50", "--workers", "1", "--top", "5")
    two = _json(capsys, "three-winches", "--step", "50", "--workers", "2", "--top", "5")
    assert one["executor"] == "this process" and two["executor"] == "2 local processes"
    for key in ("best", "landscape", "stages", "evaluated"):
        assert one[key] == two[key]
    best = one["best"]
    assert isinstance(best, list) and [b["value"] for b in best] == [20000.0] * 5
    assert best[0]["workspace"]["words"] == ["(empty)", "(empty)", "(empty)"]
    assert one["current"]["value"] == 15000.0 and one["complete"] is True


def test_fixed_winches_by_name_and_point(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(capsys, "one-square", "--anchors", "4", "--fixed", "c1", "200,200", "--walls", "left,bottom",
                "--step", "50", "--workers", "1", "--top", "1")
    assert out["fixed"] == [[0, 0], [200, 200]]
    for row in out["landscape"]:  # type: ignore[union-attr]
        assert [0, 0] in row["anchors"] and [200, 200] in row["anchors"]
    assert out["best"][0]["anchors"] == [[0, 0], [0, 200], [200, 200], [200, 0]]  # type: ignore[index]
    assert out["best"][0]["value"] == 25600.0  # type: ignore[index]


def test_other_objectives(capsys: pytest.CaptureFixture[str]) -> None:
    cover = _json(capsys, "one-square", "--objective", "cover-tasks", "--step", "100", "--workers", "1", "--top", "1")
    assert cover["objective"] == "cover-tasks" and cover["best"][0]["value"] > 0  # type: ignore[index]
    cables = _json(capsys, "three-winches", "--objective", "cable-length", "--min-area", "10000", "--step", "100",
                   "--workers", "1", "--top", "1")
    assert cables["sense"] == "min" and cables["best"][0]["workspace"]["area"] >= 10000  # type: ignore[index]


def test_budget_reports_the_best_so_far(capsys: pytest.CaptureFixture[str]) -> None:
    out = _json(capsys, "paper-fig7", "--step", "10", "--budget", "0.5", "--workers", "2")
    assert out["complete"] is False and out["seconds"] < 5


@pytest.mark.parametrize(("args", "message"), [
    (["--fixed", "50,50"], "(50, 50) is not on the boundary"),
    (["--fixed", "c9"], "the level has anchors c1..c4"),
    (["--fixed", "x"], "expected X,Y or cK"),
    (["--objective", "expected-area"], "needs scenarios"),
    (["--anchors", "1"], "at least two anchors"),
])
def test_bad_requests_exit_2_with_one_line(args: list[str], message: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", "one-square", "--workers", "1", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def test_bad_walls_are_an_argparse_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["design", "one-square", "--walls", "floor"])
    assert exc.value.code == 2 and "unknown wall(s) floor" in capsys.readouterr().err


@pytest.mark.parametrize(("args", "message"), [
    (["--step", "5m"], "--step: expected a length, got '5m'"),  # a duration's unit is not a length's
    (["--limit", "-3"], "--limit: must be a positive number, got '-3'"),
    (["--budget", "xs"], "--budget: expected a positive duration (30, 30s, 2m), got 'xs'"),
])
def test_lengths_and_durations_are_told_apart(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["design", "one-square", *args])
    assert exc.value.code == 2 and message in capsys.readouterr().err
