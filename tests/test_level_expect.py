"""Every level's ``expect`` block is a regression test (docs/design.md §6).

Each key of ``expect`` is dispatched to a checker in :data:`CHECKERS`; a key with no checker
fails, so a typo never passes silently.  To add a key, add a function ``check(level, value)``
to the table (or, when another test module already checks it, name that module in
:data:`CHECKED_ELSEWHERE`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from cablebot.core.boundary import Boundary
from cablebot.core.level import Level, builtin_levels, load_level
from cablebot.core.workspace import boundary_from_cables, covering, level_workspaces

TESTS = Path(__file__).resolve().parent


@functools.cache
def _level(name: str) -> Level:
    return load_level(name)


@functools.cache
def _workspaces(name: str) -> list[Boundary]:
    return level_workspaces(_level(name))


def _words(b: Boundary) -> list[str]:
    return [str(w) for w in b.words]


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=0, abs_tol=1e-3)


def check_workspaces(level: Level, value: Any) -> None:
    """``"workspaces": n``: the number of valid boundaries at the level's limit."""
    assert len(_workspaces(level.name)) == value


def check_areas(level: Level, value: Any) -> None:
    """``"areas": [...]``: their areas, largest first."""
    got = [b.area for b in _workspaces(level.name)]
    assert len(got) == len(value) and all(map(_close, got, value)), got


def check_words(level: Level, value: Any) -> None:
    """``"words": [[...], ...]``: their words, pair by pair, in the same order."""
    assert [_words(b) for b in _workspaces(level.name)] == value


def check_from_cables(level: Level, value: Any) -> None:
    """``"from_cables": {"words", "area", "length"}``: the workspace of the level's cables (§IV-A)."""
    assert level.robot is not None
    b = boundary_from_cables(level.environment, level.anchors, level.robot, level.cables)
    assert set(value) <= {"words", "area", "length"}, f"unknown from_cables keys {sorted(value)}"
    if "words" in value:
        assert _words(b) == value["words"]
    if "area" in value:
        assert _close(b.area, value["area"]), b.area
    if "length" in value:
        assert _close(b.length, value["length"]), b.length
    assert b.contains(level.robot)
    assert any(_words(w) == _words(b) for w in _workspaces(level.name)) or b.length > (level.limit or 0)


def check_covering(level: Level, value: Any) -> None:
    """``"covering": {"count", "area", "words"}``: workspaces enclosing every task (§IV-B)."""
    assert set(value) <= {"count", "area", "words"}, f"unknown covering keys {sorted(value)}"
    got = covering(_workspaces(level.name), level.tasks)
    if "count" in value:
        assert len(got) == value["count"]
    if value.get("area") is not None:
        assert got and _close(got[0].area, value["area"])
    if value.get("words") is not None:
        assert got and _words(got[0]) == value["words"]


CHECKERS: dict[str, Callable[[Level, Any], None]] = {
    "workspaces": check_workspaces,
    "areas": check_areas,
    "words": check_words,
    "from_cables": check_from_cables,
    "covering": check_covering,
}

CHECKED_ELSEWHERE: dict[str, str] = {
    "tour_workspace": "test_tour.py",
    "tour_length": "test_tour.py",
    "tour_order": "test_tour.py",
    "expectation": "test_reconfigure.py",
    "design": "test_design.py",
}


def _cases() -> list[tuple[str, str]]:
    cases = []
    for path in builtin_levels():
        level = _level(path.stem)
        cases += [(path.stem, key) for key in level.expect]
    return cases


def check_expectation(level: Level, key: str, value: Any) -> None:
    """Dispatch one ``expect`` entry to its checker; unknown keys fail."""
    if key in CHECKERS:
        CHECKERS[key](level, value)
    elif key in CHECKED_ELSEWHERE:
        module = TESTS / CHECKED_ELSEWHERE[key]
        assert module.is_file() and f'"{key}"' in module.read_text(), f"{module.name} does not check {key!r}"
    else:
        pytest.fail(f"level {level.name}: unknown expect key {key!r}; add a checker to tests/test_level_expect.py")


@pytest.mark.parametrize(("name", "key"), _cases())
def test_level_expectation(name: str, key: str) -> None:
    level = _level(name)
    check_expectation(level, key, level.expect[key])


def test_every_level_loads_and_has_a_description() -> None:
    for path in builtin_levels():
        level = _level(path.stem)
        assert level.title and level.description, path.name


def test_unknown_key_fails() -> None:
    with pytest.raises(pytest.fail.Exception, match="unknown expect key 'workspace'"):
        check_expectation(_level("one-square"), "workspace", 4)


def test_wrong_value_fails() -> None:
    with pytest.raises(AssertionError):
        check_expectation(_level("one-square"), "workspaces", 5)
