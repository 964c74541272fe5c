"""The import layers of docs/design.md §2, enforced: import-linter's contracts and two rules it cannot say.

``lint-imports`` reads the contracts in pyproject.toml (``[tool.importlinter]``): the sandbox's
layers (commands -> app | notebook -> controller -> render -> model -> physics), a pure core,
a model that draws nothing, and no cycle among siblings.  grimp, its graph, sees every import
statement, those inside functions too.  The AST checks below add what a contract cannot express:
the sandbox reaches the planner only through the ``cablebot.core`` facade, and outside the command
modules (which import lazily so that ``cablebot --help`` stays fast) a function-level import of a
cablebot module is only the physics (pymunk, loaded when physics is switched on).
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SANDBOX = ROOT / "sandbox"


def _lint(*args: str) -> subprocess.CompletedProcess[str]:
    exe = shutil.which("lint-imports") or str(Path(sys.executable).with_name("lint-imports"))
    return subprocess.run([exe, "--no-cache", *args], cwd=ROOT, capture_output=True, text=True, timeout=120,
                          check=False)


def test_the_layer_contracts_are_kept() -> None:
    out = _lint()
    assert out.returncode == 0, out.stdout + out.stderr
    assert "4 kept, 0 broken" in out.stdout, out.stdout


def test_a_broken_contract_fails(tmp_path: Path) -> None:
    """The contracts are not vacuous: grimp sees a lazy import inside a function (the command
    ``play`` opens the window only when asked) and a contract against it breaks."""
    config = tmp_path / "contracts.toml"
    config.write_text("""
[tool.importlinter]
root_packages = ["cablebot.core", "cablebot.sandbox"]

[[tool.importlinter.contracts]]
name = "commands never open a window (false on purpose)"
type = "forbidden"
source_modules = ["cablebot.sandbox.commands.play"]
forbidden_modules = ["cablebot.sandbox.app.window"]
""")
    out = _lint("--config", str(config))
    assert out.returncode == 1, out.stdout + out.stderr
    assert "0 kept, 1 broken" in out.stdout, out.stdout
    assert "cablebot.sandbox.commands.play -> cablebot.sandbox.app.window" in out.stdout


def _imports(path: Path) -> list[tuple[ast.ImportFrom | ast.Import, bool]]:
    """Every import statement of a module, with whether it sits at the module's top level."""
    tree = ast.parse(path.read_text())
    top = {id(n) for n in tree.body}
    return [(n, id(n) in top) for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))]


def _absolute(node: ast.ImportFrom, path: Path) -> str:
    if not node.level:
        return node.module or ""
    parts = ["cablebot", *path.relative_to(ROOT).with_suffix("").parts][:-node.level]
    return ".".join(parts + ([node.module] if node.module else []))


SANDBOX_FILES = sorted(SANDBOX.rglob("*.py"))


@pytest.mark.parametrize("path", SANDBOX_FILES, ids=lambda p: str(p.relative_to(SANDBOX)))
def test_the_sandbox_imports_the_planner_through_its_facade(path: Path) -> None:
    deep = [f"line {n.lineno}: {n.module}" for n, _ in _imports(path)
            if isinstance(n, ast.ImportFrom) and n.module and n.module.startswith("cablebot.core.")]
    deep += [f"line {n.lineno}: {a.name}" for n, _ in _imports(path) if isinstance(n, ast.Import)
             for a in n.names if a.name.startswith("cablebot.core.")]
    assert not deep, "import these names from cablebot.core (extend core/__init__.py): " + ", ".join(deep)


@pytest.mark.parametrize("path", [p for p in SANDBOX_FILES if "commands" not in p.parts],
                         ids=lambda p: str(p.relative_to(SANDBOX)))
def test_no_lazy_import_of_the_package_outside_the_commands(path: Path) -> None:
    lazy = [f"line {n.lineno}: {_absolute(n, path)}" for n, at_top in _imports(path)
            if isinstance(n, ast.ImportFrom) and not at_top
            and _absolute(n, path).startswith("cablebot.")
            and not _absolute(n, path).startswith("cablebot.sandbox.physics")]
    assert not lazy, "import at the top of the module (a cycle is a layering bug): " + ", ".join(lazy)


def test_the_checks_see_a_deep_and_a_lazy_import(tmp_path: Path) -> None:
    """The two AST checks flag what they are for (not vacuous)."""
    bad = tmp_path / "bad.py"
    bad.write_text("from cablebot.core.level import Level\n\ndef f():\n    from cablebot.sandbox.render import scene\n")
    nodes = _imports(bad)
    assert [n.module for n, _ in nodes if isinstance(n, ast.ImportFrom)] == [
        "cablebot.core.level", "cablebot.sandbox.render"]
    assert [top for _, top in nodes] == [True, False]
