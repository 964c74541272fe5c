"""The command-line corruptor: hostile arguments end with exit 2 and one line, never a traceback,
a hang, a memory blow-up or a file written (issue 11, items 4 and 8).

The default run plays a seeded sample; ``pytest -m fuzz`` plays every case and the generated
corpus.
"""

from __future__ import annotations

import json
import os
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
    (("render", L, "-o", "x.txt"), "must end in .png"),
    (("render", L, "--size", "0x0"), "out of range"),
    (("play", L, "--headless", "--zoom", "0"), "outside"),
    (("play", L, "--headless", "--zoom", "nan"), "outside"),
    (("play", L, "--headless", "-o", "missing/a.png"), "does not exist"),
    (("play", L, "--headless", "--save", "missing/a.json"), "does not exist"),
    (("play", L, "--headless", "--script", "latin1.json"), "not UTF-8"),
    (("play", L, "--headless", "--script", "nan.json"), "finite numbers"),
    (("play", L, "--headless", "--script", "wait.json"), "'frames' must be an integer"),
    (("play", L, "--headless", "--script", "drag.json"), "'steps' must be an integer"),
    (("play", L, "--headless", "--script", "dump.json"), "does not exist"),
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
    (("design", "three-winches", "--budget", "1e300"), "--budget 0 means no time limit"),
    (("tour", L, "--gif", "/proc/x.gif"), "takes no new file"),
    (("expect", L, "--gif", "/proc/x.gif"), "takes no new file"),
    (("render", L, "-o", "/proc/x.png"), "takes no new file"),
    (("render", L, "--nonsense"), "cablebot render: error: unrecognized arguments"),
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
HOSTILE_FILES = ["/proc/x.{ext}", "/sys/x.{ext}", "/proc", "/", ".", "missing/x.{ext}", "x" * 5000 + ".{ext}",
                 "/dev/null", "ro/x.{ext}", "afolder", "afile.txt/x.{ext}", "", "x.txt", "\udcff.{ext}"]
"""Outputs that cannot be written (``ro/`` is read-only, which only a non-root user feels;
``afolder`` is a folder, ``afile.txt`` a file): each must be refused before any work."""
HOSTILE_FOLDERS = ["/proc/d", "/sys/d", "missing/deeper/d", "afile.txt", "", "x" * 5000]

KINDS: dict[str, list[str]] = {"text": HOSTILE_TEXT, "folder": HOSTILE_FOLDERS}
for _ext in ("png", "gif", "json", "csv"):
    KINDS[f"file.{_ext}"] = [v.format(ext=_ext) for v in HOSTILE_FILES]

# (command, option, kind of value, other arguments): one line per flag; a new flag is one more line
FLAGS: list[tuple[str, str, str, tuple[str, ...]]] = [
    ("path", "--start", "text", PQ), ("path", "--goal", "text", PQ),
    ("path", "--classes", "text", PQ), ("path", "--word", "text", PQ),
    ("tour", "--speed", "text", ()), ("tour", "--dt", "text", ()), ("tour", "--goal", "text", ()),
    ("tour", "--workspace", "text", ()), ("tour", "--limit", "text", ()), ("tour", "--gif", "file.gif", ()),
    ("render", "--size", "text", ()), ("render", "--workspace", "text", ()), ("render", "-o", "file.png", ()),
    ("render", "--limit", "text", ()),
    ("simulate", "--seconds", "text", ()),
    ("expect", "--limit", "text", ()), ("expect", "--top", "text", ()), ("expect", "--gif", "file.gif", ()),
    ("expect", "--budget", "text", ()), ("expect", "--memory", "text", ()),
    ("workspaces", "--limit", "text", ()), ("workspaces", "--budget", "text", ()),
    ("workspaces", "--memory", "text", ()),
    ("design", "--budget", "text", ("three-winches",)),
    ("play", "-o", "file.png", ("--headless",)), ("play", "--save", "file.json", ("--headless",)),
    ("screenshots", "--out", "folder", ("--only", "one-square")), ("notebook", "-o", "folder", ("--no-open",)),
    ("bench", "--peers-env", "folder", ("--list",)),
]


def generated_cases() -> list[tuple[str, ...]]:
    """Every flag of :data:`FLAGS` with every hostile value of its kind (the level is ``L``
    unless the other arguments name one; commands without a level take none)."""
    out = []
    for cmd, opt, kind, base in FLAGS:
        level = () if cmd in ("screenshots", "notebook", "bench") or (base and not base[0].startswith("-")) else (L,)
        if opt in base:
            i = base.index(opt)
            base = base[:i] + base[i + 2:]
        out.extend((cmd, *level, *base, opt, value) for value in KINDS[kind])
    return out


@pytest.fixture
def hostile_dir(workdir):
    """The fixture folder plus what :data:`HOSTILE_FILES` points into."""
    (workdir / "ro").mkdir()
    (workdir / "ro").chmod(0o555)
    (workdir / "afolder").mkdir()
    (workdir / "afile.txt").write_text("not a folder")
    yield workdir
    (workdir / "ro").chmod(0o755)


@pytest.mark.fuzz
@pytest.mark.parametrize("args", generated_cases(), ids=lambda a: " ".join(a[-2:])[:30])
def test_generated_command_lines(args, hostile_dir) -> None:
    outcome = run_cli(args, hostile_dir)
    assert outcome.kind == "clean", (args, outcome.code, outcome.err[-600:])
    for name in ("ro", "afolder") if os.geteuid() else ("afolder",):  # root may write into ro/
        assert not list((hostile_dir / name).iterdir()), (args, name)
    assert (hostile_dir / "afile.txt").read_text() == "not a folder"
