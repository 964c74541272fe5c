"""The README's promises about the command line and the import line stay true."""

import re
from pathlib import Path

import pytest

from cablebot.sandbox.cli import build_parser

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
SUBCOMMANDS = build_parser()._subparsers._group_actions[0].choices  # type: ignore[union-attr]
ROWS = {m.group(1): m.group(0) for m in re.finditer(r"^\| `cablebot (\w+)(?:[^|\\\n]|\\.)*\|", README, re.M)}


@pytest.mark.parametrize("name", sorted(SUBCOMMANDS))
def test_command_table_lists_every_option(name):
    assert name in ROWS, f"README's command table has no row for `cablebot {name}`"
    row = ROWS[name]
    missing = []
    for action in SUBCOMMANDS[name]._actions:
        if not action.option_strings or action.dest in ("help", "quiet"):
            continue
        if not any(re.search(rf"(?<![\w-]){re.escape(o)}(?![\w-])", row) for o in action.option_strings):
            missing.append("/".join(action.option_strings))
    assert not missing, f"README's row for `cablebot {name}` omits {', '.join(missing)}"


def test_import_lines_work():
    block = re.search(r"```python\n(.*?)```", README[README.index("## Install and import"):], re.S)
    assert block and "from cablebot.core import" in block.group(1)
    exec(compile(block.group(1), "README.md", "exec"), {})
