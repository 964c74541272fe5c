"""``cablebot notebook``: the packaged example notebook, copied out (never edited in place) and opened."""

import json
from pathlib import Path

from cablebot.sandbox.cli import main
from cablebot.sandbox.commands import notebook

ROOT = Path(__file__).resolve().parents[1]


def test_copies_the_example_here(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["notebook", "--no-open"]) == 0
    copied = tmp_path / "cablebot.ipynb"
    assert copied.read_text() == (ROOT / "sandbox" / "examples" / "cablebot.ipynb").read_text()
    assert json.loads(copied.read_text())["cells"]
    assert capsys.readouterr().err == "wrote cablebot.ipynb\n"


def test_an_existing_copy_is_kept_unless_forced(tmp_path, capsys):
    out = tmp_path / "mine.ipynb"
    out.write_text("my edits")
    assert main(["notebook", "--no-open", "-o", str(out)]) == 0
    assert out.read_text() == "my edits" and "opening it as is" in capsys.readouterr().err
    assert main(["notebook", "--no-open", "-o", str(out), "--force"]) == 0
    assert out.read_text() == notebook.example_text()


def test_opens_with_jupyter(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(notebook, "jupyter_command", lambda: ["jupyter-lab"])
    monkeypatch.setattr(notebook.subprocess, "call", lambda argv: calls.append(argv) or 0)
    assert main(["notebook", "-o", str(tmp_path / "n.ipynb")]) == 0
    assert calls == [["jupyter-lab", str(tmp_path / "n.ipynb")]]


def test_without_jupyter_it_says_what_to_install(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(notebook, "jupyter_command", lambda: None)
    assert main(["notebook", "-o", str(tmp_path / "n.ipynb")]) == 2
    err = capsys.readouterr().err.splitlines()[-1]
    assert err == ("cablebot notebook: error: Jupyter is not installed: pip install jupyterlab, "
                   f"then: jupyter lab {tmp_path / 'n.ipynb'}")


def test_refuses_a_file_that_is_not_a_notebook(tmp_path, capsys):
    assert main(["notebook", "--no-open", "-o", str(tmp_path / "n.txt")]) == 2
    assert "must end in .ipynb" in capsys.readouterr().err
