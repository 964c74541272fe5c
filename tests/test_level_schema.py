"""The JSON Schema of level files agrees with the loader (issue 26, item 3).

``levels/level.schema.json`` is what editors validate and complete against; the loader
(:func:`cablebot.core.level.parse_level`) is the authority.  The schema checks the shape (keys,
types, counts, ranges) and leaves the geometry to the loader, so it may accept a file the loader
refuses, never the reverse: every built-in level validates, and on the seeded fuzz corpus of
``tests/level_corruptor.py`` every file the schema rejects the loader rejects too.
"""

from __future__ import annotations

import copy
import json
import math
from typing import Any

import jsonschema
import pytest

from cablebot.core.errors import InvalidLevelError
from cablebot.core.level import LEVELS_DIR, SCHEMA_PATH, builtin_levels, load_level, parse_level
from tests.level_corruptor import corrupt_levels

SCHEMA = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)


def _huge_int(text: str) -> float | int:
    """Integers Python refuses to convert (> 4300 digits) as the infinities they compare like."""
    if len(text.lstrip("-")) <= 4000:
        return int(text)
    return -math.inf if text.startswith("-") else math.inf


def schema_errors(data: bytes) -> list[str]:
    """Why a file is not a level by the schema alone: its first error, or [] when it validates.

    The file is read as a JSON editor would: UTF-8 without a byte-order mark, then the document.
    """
    try:
        doc = json.loads(data.decode("utf-8"), parse_int=_huge_int)
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        return [f"not a JSON document: {type(exc).__name__}"]
    first = next(VALIDATOR.iter_errors(doc), None)
    return [] if first is None else [f"{first.json_path}: {first.message[:200]}"]


def loader_refuses(path) -> bool:
    try:
        load_level(path)
    except InvalidLevelError:
        return True
    return False


def test_the_schema_is_a_valid_draft_2020_12_schema() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    assert SCHEMA_PATH.parent == LEVELS_DIR and SCHEMA_PATH not in builtin_levels()


def test_the_schema_names_the_keys_the_loader_reads() -> None:
    # a key added to the loader (core/level.py, core/scenario.py, core/lesson.py) belongs in the schema too
    from cablebot.core import level as loader
    from cablebot.core.lesson import CHECKS

    assert set(SCHEMA["properties"]) == {*loader._REQUIRED, *loader._OPTIONAL}
    assert set(SCHEMA["required"]) == set(loader._REQUIRED)
    assert set(SCHEMA["$defs"]["obstacle"]["properties"]) == {"id", "points", "rep"}
    assert set(SCHEMA["$defs"]["scenario"]["properties"]) == {"name", "probability", "moves"}
    undocumented = set(CHECKS) - set(SCHEMA["$defs"]["check"]["properties"])
    assert not undocumented, f"describe the lesson checks {sorted(undocumented)} in levels/level.schema.json"


@pytest.mark.parametrize("path", builtin_levels(), ids=lambda p: p.stem)
def test_every_builtin_level_validates_and_names_the_schema(path) -> None:
    assert schema_errors(path.read_bytes()) == []
    doc = json.loads(path.read_text(encoding="utf-8"))
    assert (path.parent / doc["$schema"]).resolve() == SCHEMA_PATH.resolve()


def test_the_loader_accepts_schema_and_refuses_a_non_string() -> None:
    base = {"$schema": "level.schema.json", "format": 1, "name": "d", "bounds": [10, 10],
            "obstacles": [], "anchors": [[0, 0], [10, 10]]}
    assert parse_level(base).name == "d"
    with pytest.raises(InvalidLevelError, match=r"^\$schema: must be a string"):
        parse_level({**base, "$schema": 3})


def test_an_id_ending_in_a_newline_is_refused() -> None:
    # The schema's pattern ends in $, which ECMA-262 (editors) reads as the end of the text and
    # Python's re also before a final newline; the loader matches the whole text.
    level = _mutated("obstacles.0.id", "a\n")
    with pytest.raises(InvalidLevelError, match="is not a valid obstacle id"):
        parse_level(level)


def _mutated(path: str, value: Any) -> dict[str, Any]:
    level = copy.deepcopy(json.loads((LEVELS_DIR / "paper-fig10.json").read_text(encoding="utf-8")))
    target = level
    keys = path.split(".")
    for key in keys[:-1]:
        target = target[int(key)] if isinstance(target, list) else target[key]
    last = keys[-1]
    if value is _DELETE:
        del target[last]
    elif isinstance(target, list):
        target[int(last)] = value
    else:
        target[last] = value
    return level


_DELETE = object()
REJECTED = {  # what each shows: a rule the schema states, which the loader holds too
    "unknown key": ("colour", "red"),
    "format 2": ("format", 2),
    "format true": ("format", True),
    "no anchors": ("anchors", _DELETE),
    "one anchor": ("anchors", [[0, 0]]),
    "bounds of three": ("bounds", [1, 2, 3]),
    "bounds too large": ("bounds", [1e10, 200]),
    "id not an identifier": ("obstacles.0.id", "1a"),
    "two corners": ("obstacles.0.points", [[1, 1], [2, 2]]),
    "rep a string": ("obstacles.0.rep", "1,2"),
    "cables without robot": ("robot", _DELETE),
    "probability above 1": ("scenarios.0.probability", 1.5),
    "scenario with a typo": ("scenarios.0.move", {}),
    "negative limit": ("limit", -1),
    "empty name": ("name", ""),
}


@pytest.mark.parametrize("case", sorted(REJECTED))
def test_schema_and_loader_refuse_the_same_shape_errors(case, tmp_path) -> None:
    key, value = REJECTED[case]
    data = json.dumps(_mutated(key, value)).encode()
    (tmp_path / "x.json").write_bytes(data)
    assert schema_errors(data), f"the schema accepts {case}"
    assert loader_refuses(tmp_path / "x.json"), f"the loader accepts {case}"


def _compare_on_corpus(count: int, seed: int, folder) -> tuple[int, int]:
    """Files the schema rejects and files the loader rejects; fails on a schema-only rejection."""
    rejected_by_schema, rejected_by_loader, disagree = 0, 0, []
    for name, data in corrupt_levels(count, seed=seed):
        path = folder / name
        path.write_bytes(data)
        by_schema, by_loader = schema_errors(data), loader_refuses(path)
        rejected_by_schema += bool(by_schema)
        rejected_by_loader += by_loader
        if by_schema and not by_loader:
            disagree.append((name, by_schema))
        path.unlink()
    assert not disagree, disagree[:5]
    return rejected_by_schema, rejected_by_loader


def test_on_the_fuzz_corpus_schema_rejection_implies_loader_rejection(tmp_path) -> None:
    by_schema, by_loader = _compare_on_corpus(600, 26, tmp_path)
    # not vacuous: the schema catches most of what the loader catches (the rest is geometry)
    assert by_schema > 0.6 * by_loader > 100, (by_schema, by_loader)


@pytest.mark.fuzz
def test_on_a_larger_corpus_too(tmp_path) -> None:
    by_schema, by_loader = _compare_on_corpus(5000, 2600, tmp_path)
    print(f"schema rejects {by_schema}, loader rejects {by_loader} of 5000")
    assert by_schema > 0.6 * by_loader
