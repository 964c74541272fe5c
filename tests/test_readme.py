"""The README stays a newcomer's one screen, and what it promises stays true (issue 26).

Its reference material lives in ``docs/`` now: the command table became the generated CLI
reference (``tests/test_docs.py`` checks every command and option is there), the import lines
live in ``docs/development.md``.
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
TWO_COMMANDS = ("python3 -m pip install -e . && cablebot play paper-fig7\n"
                "python3 -m pip install -e '.[test]' && python3 -m pytest\n")


def test_the_two_commands_come_first() -> None:
    title, rest = README.split("\n", 1)
    assert title == "# cablebot"
    first_block = re.match(r"\s*```bash\n(.*?)```", rest, re.S)
    assert first_block and first_block.group(1) == TWO_COMMANDS


def test_one_screen_one_picture() -> None:
    assert len(README.splitlines()) <= 60
    assert len(re.findall(r"!\[", README)) == 1


def test_every_link_leads_somewhere() -> None:
    links = re.findall(r"\]\(([^)#\s]+)\)", README)
    assert len(links) >= 10
    missing = [link for link in links if not (ROOT / link).exists()]
    assert not missing, missing
    for section in ("tutorials", "howto", "explanation", "reference"):
        assert f"docs/{section}/" in README, section


def test_import_lines_work() -> None:
    page = (ROOT / "docs" / "development.md").read_text(encoding="utf-8")
    block = re.search(r"```python\n(.*?)```", page[page.index("## Install and import"):], re.S)
    assert block and "from cablebot.core import" in block.group(1)
    exec(compile(block.group(1), "docs/development.md", "exec"), {})
