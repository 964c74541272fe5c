"""The level-file corruptor: every hostile file loads or fails with one clean line (issue 11, item 8).

Default run: 1,000 seeded files through :func:`load_level` in this process, and a seeded sample
through ``cablebot render`` in a subprocess (exit 2, one line, no traceback, nothing written,
bounded time and memory).  ``pytest -m fuzz``: every file that loads is also rendered, and a
larger sample of the refused ones goes through the command line.
"""

from __future__ import annotations

import random

import pytest

from cablebot.core.errors import InvalidLevelError
from cablebot.core.level import load_level
from tests.fuzzing import run_cli
from tests.level_corruptor import corrupt_levels

COUNT = 1000


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    folder = tmp_path_factory.mktemp("corpus")
    files = []
    for name, data in corrupt_levels(COUNT, seed=11):
        (folder / name).write_bytes(data)
        files.append(folder / name)
    return files


def _load(path):
    """``None`` when the level loads, else the one-line reason."""
    try:
        load_level(path)
    except InvalidLevelError as exc:
        text = str(exc)
        assert "\n" not in text and len(text) < 600, (path.name, text[:300])
        return text
    return None


def test_every_corrupted_file_loads_or_is_refused_cleanly(corpus) -> None:
    refused = [p for p in corpus if _load(p) is not None]
    assert len(corpus) == COUNT and len(refused) > COUNT // 2  # most corruptions must be caught


def test_the_families_are_refused_for_their_own_reason(tmp_path) -> None:
    cases = {
        b'{"format": 1, "name": "x", "obstacles": [], "anchors": [], "bounds": [1' + b"0" * 5000 + b', 1]}':
            "bounds[0]: must be a number, got an integer with 5001 digits",
        b'{"format": 1, "name": "x", "obstacles": [], "anchors": [], "bounds": [1e300, 100]}':
            "bounds[0]: 1e+300 is outside the sizes",
        b"[" * 5000 + b"]" * 5000: "nests lists or objects too deeply",
        b'{"format": 1, "name": "x", "title": "\\ud800", "bounds": [9, 9], "obstacles": [], "anchors": []}':
            "title: holds a lone surrogate",
        b'{"format": 1,\n "format": 1}': "appears twice in one object (lines 1, 2)",
    }
    for i, (data, reason) in enumerate(cases.items()):
        f = tmp_path / f"{i}.json"
        f.write_bytes(data)
        assert reason in _load(f), data[:60]


def test_unbounded_work_is_refused_with_the_limit(tmp_path) -> None:
    import json
    import math

    ring = [[100 + 50 * math.cos(2 * math.pi * k / 3000), 100 + 50 * math.sin(2 * math.pi * k / 3000)]
            for k in range(3000)]
    level = {"format": 1, "name": "many", "bounds": [200, 200], "anchors": [[0, 0], [0, 200]],
             "obstacles": [{"id": "a", "points": ring}]}
    (tmp_path / "many.json").write_text(json.dumps(level))
    assert "3000 corners in all is more than the 2500" in _load(tmp_path / "many.json")
    with open(tmp_path / "big.json", "wb") as f:
        f.truncate(17 * 2**20)
    assert "more than the 16777216 a level file may have" in _load(tmp_path / "big.json")


def test_overlap_tolerance_does_not_grow_with_the_room(tmp_path) -> None:
    level = ('{"format": 1, "name": "big", "bounds": [1000000, 1000000], "anchors": [[0, 0], [0, 1000000]],'
             ' "obstacles": [{"id": "a", "points": [[10, 10], [100, 10], [100, 100], [10, 100]]},'
             ' {"id": "b", "points": [[70, 70], [170, 70], [170, 170], [70, 170]]}]}')
    (tmp_path / "big.json").write_text(level)
    assert "overlaps obstacle a" in _load(tmp_path / "big.json")


def _render(path, tmp_path):
    return run_cli(("render", str(path), "-o", "out.png"), tmp_path)


@pytest.mark.parametrize("k", range(4))
def test_sample_through_the_command_line(corpus, tmp_path, k) -> None:
    path = random.Random(k).choice(corpus)
    refused = _load(path) is not None
    outcome = _render(path, tmp_path)
    assert outcome.kind == "clean", (path.name, outcome.code, outcome.err[-500:])
    assert (outcome.code == 2) == refused and (outcome.written == []) == refused


@pytest.mark.fuzz
def test_full_corpus_through_the_command_line(corpus, tmp_path) -> None:
    loads = [p for p in corpus if _load(p) is None]
    refused = random.Random(0).sample([p for p in corpus if p not in loads], 60)
    kinds = {}
    for p in loads + refused:
        for f in tmp_path.iterdir():
            f.unlink()
        outcome = _render(p, tmp_path)
        kinds.setdefault(outcome.kind, []).append(p.name)
    print({k: len(v) for k, v in kinds.items()})
    assert set(kinds) == {"clean"}, {k: v[:5] for k, v in kinds.items() if k != "clean"}
