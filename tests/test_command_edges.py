"""Consistent commands at their edges (issue 23, items 3 and 4).

Every file a command writes is refused before any work when it cannot be written; one rule for a
level without a limit; every error names its command; help is plain text; ``cablebot levels``.
"""

from __future__ import annotations

import json
import os

import pytest

from cablebot.core.level import builtin_levels, load_level
from cablebot.sandbox.cli import build_parser, main
from cablebot.sandbox.commands import _common

# (command line before the output flag, the flag, the file's suffix)
OUTPUTS = [
    (["tour", "paper-fig15"], "--gif", ".gif"),
    (["expect", "paper-fig10"], "--gif", ".gif"),
    (["render", "paper-fig7"], "-o", ".png"),
    (["play", "paper-fig7", "--headless"], "-o", ".png"),
    (["play", "paper-fig7", "--headless"], "--save", ".json"),
]
FOLDERS = [(["screenshots", "--only", "one-square"], "--out"), (["notebook", "--no-open"], "-o")]


def run(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as exc:  # argparse's usage errors
        return int(exc.code or 0)


@pytest.fixture
def no_work(monkeypatch):
    """Loading a level counts as work: a refused output must come first."""
    def refuse(*_a, **_k):
        raise AssertionError("the command started working before checking its output")
    monkeypatch.setattr(_common, "load_level", refuse)


def one_error_line(capsys, command: str) -> str:
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"cablebot {command}: error: "), captured.err
    assert captured.out == ""
    return lines[0]


def bad_files(tmp_path, suffix: str) -> dict[str, str]:
    (tmp_path / f"afolder{suffix}").mkdir()
    return {"/proc": f"/proc/x{suffix}", "missing folder": str(tmp_path / "missing" / f"x{suffix}"),
            "a folder": str(tmp_path / f"afolder{suffix}"), "/sys": f"/sys/x{suffix}",
            "too long": str(tmp_path / ("x" * 300 + suffix))}


@pytest.mark.parametrize("args, flag, suffix", OUTPUTS, ids=lambda v: v if isinstance(v, str) else v[0])
def test_unwritable_outputs_are_refused_before_any_work(args, flag, suffix, tmp_path, capsys, no_work):
    for what, path in bad_files(tmp_path, suffix).items():
        assert run([*args, flag, path]) == 2, what
        line = one_error_line(capsys, args[0])
        assert "cannot write" in line, (what, line)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"afolder{suffix}"]
    assert not list((tmp_path / f"afolder{suffix}").iterdir())


@pytest.mark.parametrize("args, flag", FOLDERS, ids=lambda v: v if isinstance(v, str) else v[0])
def test_unwritable_output_folders_are_refused(args, flag, tmp_path, capsys, no_work):
    (tmp_path / "afile").write_text("x")
    for path in ("/proc/d", "/sys/d", str(tmp_path / "missing" / "d"), str(tmp_path / "afile")):
        assert run([*args, flag, path]) == 2, path
        assert "cannot write into" in one_error_line(capsys, args[0])


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_no_permission_is_refused(tmp_path, capsys, no_work):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert run(["render", "paper-fig7", "-o", str(ro / "x.png")]) == 2
        assert "takes no new file" in one_error_line(capsys, "render")
    finally:
        ro.chmod(0o755)


def test_a_scripts_outputs_are_checked_before_it_runs(tmp_path, capsys, monkeypatch):
    import cablebot.sandbox.app.window as app

    monkeypatch.setattr(app, "App", lambda *a, **k: pytest.fail("the app started"))
    script = tmp_path / "s.json"
    script.write_text(json.dumps([{"do": "wait", "frames": 1}, {"do": "screenshot", "path": "/proc/x.png"}]))
    assert run(["play", "one-square", "--headless", "--script", str(script)]) == 2
    assert "script step 2 (screenshot): cannot write '/proc/x.png'" in one_error_line(capsys, "play")


def test_helper_tells_why():
    assert _common.unwritable("/proc/x.png").startswith("folder '/proc' takes no new file")
    assert _common.unwritable(".") == "'.' is a folder: name a file in it"
    assert _common.unwritable("/dev/null") == "'/dev/null' is not a regular file"
    assert _common.unwritable("") == "an empty name"
    assert _common.unwritable(os.getcwd(), folder=True) is None


# ---------------------------------------------------------------------------- the limit rule


@pytest.fixture
def no_limit(tmp_path):
    data = json.loads((builtin_levels()[0].parent / "paper-fig7.json").read_text())
    del data["limit"]
    path = tmp_path / "nolimit.json"
    path.write_text(json.dumps(data))
    return str(path)


@pytest.mark.parametrize("args", [["workspaces"], ["tour"], ["design", "--step", "100"], ["render"],
                                  ["play", "--headless"]], ids=lambda a: a[0])
def test_a_level_without_a_limit_is_refused_the_same_way_everywhere(args, no_limit, tmp_path, capsys):
    assert run([args[0], no_limit, *args[1:]]) == 2
    line = one_error_line(capsys, args[0])
    assert "sets no length limit: give one with --limit L; the shortest valid workspace is 926.56 long " \
        "(--limit 927)" in line
    assert not (tmp_path / "cablebot-out").exists()


def test_limit_flag_where_workspaces_are_drawn(no_limit, tmp_path, capsys):
    for cmd in ("render", "play"):
        out = tmp_path / f"{cmd}.png"
        extra = ["--headless"] if cmd == "play" else []
        assert run([cmd, no_limit, *extra, "--limit", "930", "-o", str(out)]) == 0, capsys.readouterr().err
        assert out.is_file()


def test_no_workspace_within_the_limit_says_the_length_that_would_do(capsys):
    assert run(["workspaces", "paper-fig7", "--limit", "500"]) == 0
    assert capsys.readouterr().out.strip() == (
        "no valid workspace within L = 500: the shortest valid workspace is 926.56 long (--limit 927)")
    assert run(["tour", "paper-fig15", "--limit", "500"]) == 2
    assert "no valid workspace within L = 500: the shortest valid workspace is 897.84 long" in \
        one_error_line(capsys, "tour")


def test_play_does_not_call_straight_cables_the_levels_own(tmp_path, capsys):
    assert run(["play", "paper-fig15", "--headless", "-o", str(tmp_path / "x.png")]) == 0  # a level without cables
    out = capsys.readouterr().out
    assert "the workspace of straight cables (the level has no cables)" in out
    assert "the workspace the level's cables define" not in out


# ---------------------------------------------------------------------------- errors, help, levels


def commands() -> list[str]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return sorted(sub.choices)


@pytest.mark.parametrize("command", commands())
def test_unknown_arguments_name_the_command(command, capsys):
    level = [] if command in ("screenshots", "notebook", "bench", "levels") else ["paper-fig7"]
    if command == "path":
        level += ["--start", "10,10", "--goal", "20,20"]
    assert run([command, *level, "--no-such-flag"]) == 2
    assert "unrecognized arguments: --no-such-flag" in one_error_line(capsys, command)


@pytest.mark.parametrize("command", commands())
def test_help_is_plain_text(command, capsys):
    assert run([command, "--help"]) == 0
    text = capsys.readouterr().out
    for markup in ("``", ":func:", ":class:", ":mod:", ":meth:", "::\n"):
        assert markup not in text, (command, markup)


def test_levels_lists_every_builtin_level_with_its_title(capsys):
    assert run(["levels"]) == 0
    rows = capsys.readouterr().out.splitlines()
    want = {load_level(p).name: load_level(p).title for p in builtin_levels()}
    assert len(rows) == len(want) >= 13
    for row in rows:
        name, title = row.split(None, 1)
        assert want[name] == title.strip()
    course = ("words", "cancellation", "homology", "loops", "workspaces", "moving", "tour")
    assert {f"lesson-{i}-{t}" for i, t in enumerate(course, 1)} <= set(want)


def test_the_window_says_which_limit_it_chose_for_a_level_without_one(no_limit):
    from cablebot.sandbox.model.model import Model

    m = Model(load_level(no_limit), mode="sync")
    assert m.status_parts()[0] == "L 2000 (the level sets none: 5 (W + H); [ ] change it)"
    m.set_limit(930)
    assert m.status_parts()[0] == "L 930"


def test_the_windows_saves_and_screenshots_refuse_unwritable_files(tmp_path):
    from cablebot.core import CablebotError
    from cablebot.sandbox.app.window import App

    app = App(load_level("one-square"), headless=True, recompute="sync", physics=False,
              save_path="/proc/one-square.json")
    try:
        for path in ("/proc/x.png", str(tmp_path), str(tmp_path / "missing" / "x.png")):
            with pytest.raises(CablebotError, match="no screenshot: cannot write"):
                app.screenshot(path)
        assert "no screenshot" in app.message
        with pytest.raises(CablebotError, match="not saved: cannot write '/proc/one-square.json'"):
            app.save()
        assert app.save_error.startswith("not saved")
        assert app.screenshot(tmp_path / "ok.png").is_file()
    finally:
        app.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.png"]


def test_the_notebooks_save_refuses_unwritable_files(tmp_path):
    from cablebot.core import CablebotError
    from cablebot.sandbox.notebook.widget import CablebotWidget

    w = CablebotWidget("one-square", recompute="sync")
    for path in ("/proc/x.json", str(tmp_path), str(tmp_path / "missing" / "x.json")):
        with pytest.raises(CablebotError, match="not saved: cannot write"):
            w.save(path)
    assert not list(tmp_path.iterdir())
