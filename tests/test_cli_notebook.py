"""``cablebot notebook``: the packaged teaching notebooks, copied out (never edited in place) and opened."""

import json
from pathlib import Path

from cablebot.sandbox.cli import main
from cablebot.sandbox.commands import notebook

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted((ROOT / "sandbox" / "examples").glob("*.ipynb"))


def test_copies_the_notebooks_here(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["notebook", "--no-open"]) == 0
    folder = tmp_path / "cablebot-notebooks"
    assert [p.name for p in sorted(folder.glob("*.ipynb"))] == [p.name for p in SHIPPED]
    for p in SHIPPED:
        assert (folder / p.name).read_text() == p.read_text()
        assert json.loads((folder / p.name).read_text())["cells"]
    assert capsys.readouterr().err.splitlines() == [f"wrote cablebot-notebooks/{p.name}" for p in SHIPPED]


def test_existing_copies_are_kept_unless_forced(tmp_path, capsys):
    mine = tmp_path / SHIPPED[0].name
    mine.write_text("my edits")
    assert main(["notebook", "--no-open", "-o", str(tmp_path)]) == 0
    assert mine.read_text() == "my edits" and "kept your copies of " + SHIPPED[0].name in capsys.readouterr().err
    assert main(["notebook", "--no-open", "-o", str(tmp_path), "--force"]) == 0
    assert mine.read_text() == notebook.example_text(SHIPPED[0].name)


def test_opens_the_first_with_jupyter(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(notebook, "jupyter_command", lambda: ["jupyter-lab"])
    monkeypatch.setattr(notebook.subprocess, "call", lambda argv: calls.append(argv) or 0)
    assert main(["notebook", "-o", str(tmp_path / "n")]) == 0
    assert calls == [["jupyter-lab", str(tmp_path / "n" / "00-first-steps.ipynb")]]


def test_without_jupyter_it_says_what_to_install(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(notebook, "jupyter_command", lambda: None)
    assert main(["notebook", "-o", str(tmp_path / "n")]) == 2
    err = capsys.readouterr().err.splitlines()[-1]
    assert err == ("cablebot notebook: error: Jupyter is not installed: pip install jupyterlab, "
                   f"then: jupyter lab {tmp_path / 'n' / '00-first-steps.ipynb'}")


def test_refuses_a_notebook_file_name(tmp_path, capsys):
    assert main(["notebook", "--no-open", "-o", str(tmp_path / "n.ipynb")]) == 2
    assert "give a folder" in capsys.readouterr().err
