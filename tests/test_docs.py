"""The documentation site builds with warnings as errors, offline, and says what the code does (issue 26).

One ``sphinx-build -W`` of ``docs/`` into a temporary folder (intersphinx is not used; any
attempt to reach the network would go to a closed local port), then checks on what it wrote:
the generated references follow the code (every command and option of the parser, every key of
the level schema, every module of ``cablebot.core``), the notebooks show their stored outputs,
and the tutorials' code and levels are the real ones.
"""

from __future__ import annotations

import doctest
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from cablebot.core import level_workspaces, load_level
from cablebot.core.level import SCHEMA_PATH
from cablebot.sandbox.cli import build_parser

pytest.importorskip("sphinx")
pytest.importorskip("myst_nb")

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
sys.path.insert(0, str(DOCS / "_ext"))
from cablebot_docs import core_modules, shipped_notebooks, subcommands  # noqa: E402


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    env = {**os.environ, "http_proxy": "http://127.0.0.1:9", "https_proxy": "http://127.0.0.1:9",
           "HTTP_PROXY": "http://127.0.0.1:9", "HTTPS_PROXY": "http://127.0.0.1:9", "no_proxy": ""}
    run = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-E", "-b", "html",
         "-d", str(out / ".doctrees"), str(DOCS), str(out / "html")],
        capture_output=True, text=True, env=env, timeout=600)
    assert run.returncode == 0, f"sphinx-build -W failed:\n{run.stderr[-4000:]}"
    return out / "html"


def _text(html: Path) -> str:
    """A page's text without tags (entities for < > & decoded), for searching."""
    raw = re.sub(r"<[^>]+>", "", html.read_text(encoding="utf-8"))
    return raw.replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&").replace("&#8212;", "-")


def test_no_intersphinx_and_no_execution() -> None:
    conf = (DOCS / "conf.py").read_text(encoding="utf-8")
    assert "intersphinx" not in conf.replace("intersphinx is off", "")
    assert re.search(r'^nb_execution_mode = "off"', conf, re.M)


def test_every_command_and_option_is_in_the_cli_reference(site: Path) -> None:
    page = _text(site / "reference" / "cli.html")
    missing = []
    for name, parser in subcommands(build_parser()).items():
        if f"cablebot {name}" not in page:
            missing.append(name)
        missing += [f"{name} {o}" for a in parser._actions for o in a.option_strings if o not in page]
    assert not missing, missing


def test_the_level_format_page_has_every_key_of_the_schema(site: Path) -> None:
    page = _text(site / "reference" / "level-format.html")
    schema = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
    objects = [schema, *schema["$defs"].values()]
    keys = {k for o in objects for k in o.get("properties", {})}
    assert keys and not [k for k in keys if k not in page]
    assert "is rendered on no page" not in page


def test_every_core_module_has_an_api_page(site: Path) -> None:
    for module in core_modules():
        page = site / "reference" / "api" / f"{module.removeprefix('cablebot.core.')}.html"
        assert page.is_file(), module
    search = (site / "reference" / "api" / "search.html").read_text(encoding="utf-8")
    assert 'id="cablebot.core.search.shortest_in_class"' in search


def test_the_notebooks_are_pages_with_their_stored_outputs(site: Path) -> None:
    shipped = shipped_notebooks()
    assert len(shipped) >= 7
    for nb in shipped:
        page = site / "notebooks" / f"{nb.stem}.html"
        stored = sum(1 for c in json.loads(nb.read_text(encoding="utf-8"))["cells"]
                     if any("image/png" in o.get("data", {}) for o in c.get("outputs", ())))
        assert stored > 0, f"{nb.name} has no stored picture"
        assert page.read_text(encoding="utf-8").count('<img alt="_images/') + \
            page.read_text(encoding="utf-8").count('src="../_images/') >= stored, nb.name


def test_the_screenshots_are_on_the_pages(site: Path) -> None:
    used = {p.name for p in (site / "_images").iterdir()}
    assert {"paper-fig7.png", "concept-homotopy.png", "notebook-browser.png", "app-tour.png"} <= used


def test_the_planner_tutorial_runs() -> None:
    result = doctest.testfile(str(DOCS / "tutorials" / "planner-from-code.md"), module_relative=False,
                              optionflags=doctest.ELLIPSIS, verbose=False)
    assert result.attempted >= 10 and result.failed == 0, result


def test_the_own_level_tutorial_says_what_its_levels_give() -> None:
    page = (DOCS / "tutorials" / "own-level.md").read_text(encoding="utf-8")
    room, toured = load_level(DOCS / "tutorials" / "my-room.json"), load_level(DOCS / "tutorials" / "my-room-tour.json")
    for w in level_workspaces(room):
        assert re.search(rf"{w.area:.1f} +{w.length:.2f}", page), (w.area, w.length)
    assert room.environment == toured.environment and len(toured.tasks) == 4
