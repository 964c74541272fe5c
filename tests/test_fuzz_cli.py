"""The command-line corruptor: hostile arguments end with exit 2 and one line, never a traceback,
a hang, a memory blow-up or a file written (issue 11, items 4 and 8).

The default run plays a seeded sample; ``pytest -m fuzz`` plays every case and the generated
corpus.
"""

from __future__ import annotations

import itertools
import json
import random

import pytest

from tests.fuzzing import run_cli

L = "paper-fig8"
PQ = ("--start", "10,10", "--goal", "190,190")

# (arguments, a piece of the one-line error): the cases the issue lists, then more of each kind.
CASES: list[tuple[tuple[str, ...], str]] = [
    (("path", L, *PQ, "--classes", "10^30"), "invalid int"),
    (("path", L, *PQ, "--classes", "1" + "0" * 30), "more than the 1000"),
    (("path", L, *PQ, "--classes", "9" * 5000), "invalid int"),
    (("path", L, *PQ, "--word", "a^99999999999999999999"), "more than 10000 letters"),
    (("path", "paper-fig7", *PQ, "--word", "a b a b a b a"), "gave up after"),
    (("path", L, *PQ, "--word", "a " * 20000), "more than 10000 letters"),
    (("path", L, "--start", "-5,10", "--goal", "1,1"), "outside the rectangle"),
    (("path", L, "--start", "nan,1", "--goal", "1,1"), "finite"),
    (("path", L, "--start", "1e999,1", "--goal", "1,1"), "finite"),
    (("path", L, "--start", "1,1,1", "--goal", "1,1"), "expected X,Y"),
    (("path", L, *PQ, "--word", "e^"), "cannot read"),
    (("tour", L, "--speed", "1e-6"), "samples"),
    (("tour", L, "--dt", "1e-7"), "samples"),
    (("tour", L, "--dt", "inf"), "positive finite"),
    (("tour", L, "--speed", "inf"), "positive finite"),
    (("tour", L, "--speed", "nan"), "--speed must be positive"),
    (("tour", L, "--speed", "-3"), "--speed must be positive"),
    (("tour", L, "--gif", "missing/tour.gif"), "does not exist"),
    (("tour", L, "--limit", "inf"), "outside"),
    (("tour", L, "--goal", "-5,-5"), "in no workspace"),
    (("render", L, "-o", "missing/x.png"), "does not exist"),
    (("render", L, "-o", "x.txt"), "must be a .png"),
    (("render", L, "--size", "0x0"), "out of range"),
    (("play", L, "--headless", "--zoom", "0"), "outside"),
    (("play", L, "--headless", "--zoom", "nan"), "outside"),
    (("play", L, "--headless", "-o", "missing/a.png"), "does not exist"),
    (("play", L, "--headless", "--save", "missing/a.json"), "does not exist"),
    (("play", L, "--headless", "--script", "latin1.json"), "not UTF-8"),
    (("play", L, "--headless", "--script", "nan.json"), "finite numbers"),
    (("play", L, "--headless", "--script", "wait.json"), "'frames' must be an integer"),
    (("play", L, "--headless", "--script", "drag.json"), "'steps' must be an integer"),
    (("play", L, "--headless", "--script", "dump.json"), "existing folder"),
    (("play", L, "--headless", "--script", "deep.json"), "cannot read script"),
    (("play", L, "--headless", "--script", "."), "cannot read script"),
    (("simulate", L, "--seconds", "3600"), "--seconds must be in"),
    (("simulate", L, "--seconds", "nan"), "--seconds must be in"),
    (("expect", L, "--limit", "1e300"), "outside"),
    (("expect", L, "--top", "-1"), ""),
    (("workspaces", L, "--limit", "nan"), "positive"),
    (("workspaces", "missing/" + "x" * 5000 + ".json"), "level"),
    (("workspaces", "/nonexistent/dir/paper-fig7.json"), "no level file"),
    (("nonsense",), "invalid choice"),
    (("design", "three-winches", "--step", "1e-9"), "more than 4000"),
    (("design", "three-winches", "--coarse", "1e-300"), "more than 4000"),
    (("design", "three-winches", "--workers", "100000"), "4 per CPU"),
    (("design", "three-winches", "--anchors", "99999999999999999999"), "grid points"),
]

SCRIPTS = {
    "latin1.json": json.dumps([{"do": "wait", "frames": 1, "note": "café"}], ensure_ascii=False).encode("latin-1"),
    "nan.json": b'[{"do": "mouse_down", "world": [NaN, 1]}]',
    "wait.json": b'[{"do": "wait", "frames": 1000000000}]',
    "drag.json": b'[{"do": "drag", "from": [1, 1], "to": [2, 2], "steps": 1e12}]',
    "dump.json": b'[{"do": "dump", "path": "missing/state.json"}]',
    "deep.json": b"[" * 100_000 + b"]" * 100_000,
}


@pytest.fixture
def workdir(tmp_path):
    for name, data in SCRIPTS.items():
        (tmp_path / name).write_bytes(data)
    return tmp_path


def _check(outcome, fragment: str, workdir) -> None:
    assert outcome.kind == "clean" and outcome.code == 2, (outcome.args[:6], outcome.code, outcome.err[-600:])
    assert fragment in outcome.err, (outcome.args[:6], outcome.err)
    assert not (workdir / "missing").exists()


_SAMPLE = random.Random(11).sample(range(len(CASES)), 6)


@pytest.mark.parametrize("case", [CASES[i] for i in _SAMPLE], ids=lambda c: " ".join(c[0][:1] + c[0][-2:])[:40])
def test_hostile_command_lines_sample(case, workdir) -> None:
    args, fragment = case
    _check(run_cli(args, workdir), fragment, workdir)


@pytest.mark.fuzz
@pytest.mark.parametrize("case", CASES, ids=lambda c: " ".join(c[0][:1] + c[0][-2:])[:40])
def test_hostile_command_lines_all(case, workdir) -> None:
    args, fragment = case
    _check(run_cli(args, workdir), fragment, workdir)


HOSTILE_TEXT = ["nan", "inf", "-inf", "1e-300", "1e300", "0", "-1", "9" * 5000, "", "x", "1,2,3", "-5,10",
                "\udcff", "1e999,1", "10^30"]
OPTIONS = [("path", ("--start", "--goal", "--classes", "--word"), PQ), ("tour", ("--speed", "--dt", "--goal",
           "--workspace", "--limit"), ()), ("render", ("--size", "--workspace"), ()),
           ("simulate", ("--seconds",), ()), ("expect", ("--limit", "--top"), ())]


def generated_cases() -> list[tuple[str, ...]]:
    out = []
    for (cmd, options, base), value in itertools.product(OPTIONS, HOSTILE_TEXT):
        for opt in options:
            extra = tuple(a for a in base if a != opt) if opt in base else base
            if opt in base:
                i = base.index(opt)
                extra = base[:i] + base[i + 2:]
            out.append((cmd, L, *extra, opt, value))
    return out


@pytest.mark.fuzz
@pytest.mark.parametrize("args", generated_cases(), ids=lambda a: " ".join(a[-2:])[:30])
def test_generated_command_lines(args, workdir) -> None:
    outcome = run_cli(args, workdir)
    assert outcome.kind == "clean", (args, outcome.code, outcome.err[-600:])
