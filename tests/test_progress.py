"""The CLI's habits (sandbox/progress.py, cli.py): quiet progress, announced files, plurals, --version."""

import importlib.metadata
import io
import sys

import pytest

from cablebot.sandbox import progress
from cablebot.sandbox.cli import main


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


@pytest.fixture(autouse=True)
def _loud():
    progress.set_quiet(False)
    yield
    progress.set_quiet(False)


def test_progress_is_silent_when_stderr_is_not_a_terminal(capsys):
    assert list(progress.progress(range(5), desc="work")) == [0, 1, 2, 3, 4]
    assert capsys.readouterr().err == ""


def test_progress_draws_a_bar_on_a_terminal(monkeypatch):
    err = _Tty()
    monkeypatch.setattr(sys, "stderr", err)
    assert list(progress.progress(range(3), desc="work", total=3)) == [0, 1, 2]
    assert "work:" in err.getvalue() and "0/3" in err.getvalue()  # drawn, then cleared (leave=False)


def test_quiet_silences_bars_and_announcements(monkeypatch, tmp_path):
    err = _Tty()
    monkeypatch.setattr(sys, "stderr", err)
    progress.set_quiet(True)
    assert list(progress.progress(range(3), total=3)) == [0, 1, 2]
    assert progress.wrote(tmp_path / "a.png") == tmp_path / "a.png"
    assert err.getvalue() == ""


def test_wrote_names_the_path_on_stderr(capsys, tmp_path):
    progress.wrote(tmp_path / "x.png")
    captured = capsys.readouterr()
    assert captured.err == f"wrote {tmp_path / 'x.png'}\n" and captured.out == ""


@pytest.mark.parametrize("n, text", [(0, "0 tasks"), (1, "1 task"), (2, "2 tasks")])
def test_count(n, text):
    assert progress.count(n, "task") == text


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"cablebot {importlib.metadata.version('cablebot')}"


@pytest.mark.parametrize("where", ["before", "after"])
def test_quiet_flag_either_side_of_the_command(where, tmp_path, capsys):
    out = tmp_path / "fig.png"
    argv = ["render", "paper-fig7", "-o", str(out)]
    argv = ["--quiet", *argv] if where == "before" else [*argv, "--quiet"]
    assert main(argv) == 0
    assert out.exists() and "wrote" not in capsys.readouterr().err
    assert progress.is_quiet()


def test_docstring_examples():
    import doctest

    assert doctest.testmod(progress).failed == 0
