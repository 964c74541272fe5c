"""Saving never loses data (issue 11, item 5): atomic writes, no silent overwrite, a saved level
always loads again, and failed saves in scripted runs exit non-zero with the reason."""

from __future__ import annotations

import dataclasses
import json
import resource
import subprocess
import sys

import pytest

from cablebot.core.errors import InvalidLevelError
from cablebot.core.level import fitting_level, load_level, parse_level, save_level
from cablebot.sandbox.app.script import run_script
from tests.fuzzing import run_cli
from tests.scenes import SQUARE


@pytest.fixture
def make_app():
    from cablebot.sandbox.app.window import App

    apps = []

    def make(level, **kw):
        app = App(level, headless=True, size=(600, 600), recompute="sync", physics=False, **kw)
        apps.append(app)
        return app

    yield make
    for app in apps:
        app.close()


# The README's drag: obstacle a of paper-fig10 up and over b.
README_DRAG = [{"do": "drag", "from": [35, 125], "to": [35, 150], "steps": 10},
               {"do": "drag", "from": [35, 150], "to": [145, 150], "steps": 40}]


def test_a_write_that_fails_midway_leaves_the_old_file_intact(tmp_path) -> None:
    target = tmp_path / "level.json"
    save_level(load_level("paper-fig10"), target)
    before = target.read_bytes()
    code = ("import sys; from cablebot.core.level import load_level, save_level\n"
            "try:\n    save_level(load_level('paper-fig15'), sys.argv[1])\n"
            "except Exception as exc:\n    print(exc, file=sys.stderr); sys.exit(3)\n")

    def small_files() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (300, 300))

    p = subprocess.run([sys.executable, "-c", code, str(target)], capture_output=True, text=True,
                       preexec_fn=small_files)
    assert p.returncode == 3 and "nothing was changed" in p.stderr, p.stderr
    assert target.read_bytes() == before and load_level(target).name == "paper-fig10"
    assert [f.name for f in tmp_path.iterdir()] == ["level.json"]  # no temporary file left behind


def test_a_level_that_would_not_load_is_not_saved(tmp_path) -> None:
    level = load_level("paper-fig10")
    moved = dataclasses.replace(level, environment=level.environment.moved({"a": (110.0, 25.0)}))
    with pytest.raises(InvalidLevelError, match="not saved: x.json would not load again"):
        save_level(moved, tmp_path / "x.json")
    assert not (tmp_path / "x.json").exists()


def test_fitting_level_says_which_scenario_no_longer_fits() -> None:
    level = load_level("paper-fig10")
    moved = dataclasses.replace(level, environment=level.environment.moved({"a": (110.0, 25.0)}), cables=())
    fitted, notes = fitting_level(moved)
    assert notes and all(n.startswith("scenario ") or "rescaled" in n for n in notes)
    dropped = {n.split()[1] for n in notes if n.startswith("scenario ")}
    assert dropped and dropped.isdisjoint(s.name for s in fitted.scenarios)
    assert sum(s.probability for s in fitted.scenarios) == pytest.approx(1) or not fitted.scenarios
    assert parse_level(fitted.to_dict()) == fitted


def test_the_readme_drag_then_ctrl_s_saves_a_level_that_loads(make_app, tmp_path) -> None:
    out = tmp_path / "fig10.json"
    app = make_app(load_level("paper-fig10"), save_path=out)
    run_script(app, [*README_DRAG, {"do": "key", "key": "s", "mod": "ctrl"}])
    assert app.save_error is None and "no longer fits" in app.message, app.message
    again = load_level(out)
    assert again.environment.obstacle("a").rep != load_level("paper-fig10").environment.obstacle("a").rep


def test_the_app_overwrites_an_existing_file_only_when_asked_twice(make_app, tmp_path) -> None:
    out = tmp_path / "mine.json"
    out.write_text("precious")
    app = make_app(parse_level(SQUARE), save_path=out)
    run_script(app, [{"do": "key", "key": "s", "mod": "ctrl"}])
    assert out.read_text() == "precious" and "exists" in app.message and app.save_error
    run_script(app, [{"do": "key", "key": "s", "mod": "ctrl"}])
    assert load_level(out).name == SQUARE["name"] and app.save_error is None


def test_a_failed_scripted_save_exits_2_with_the_reason(tmp_path) -> None:
    (tmp_path / "taken.json").write_text("precious")
    (tmp_path / "s.json").write_text(json.dumps([{"do": "key", "key": "s", "mod": "ctrl"}]))
    outcome = run_cli(("play", "one-square", "--headless", "--script", "s.json", "--save", "taken.json",
                       "--recompute", "sync"), tmp_path)
    assert outcome.code == 2 and outcome.kind == "clean", outcome.err
    assert "taken.json exists: not overwritten" in outcome.err
    assert (tmp_path / "taken.json").read_text() == "precious"
