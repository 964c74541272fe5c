"""``cablebot notebook``: the teaching notebooks, copied out (never edited in place) and opened.

The notebooks ship inside the wheel (package data of ``cablebot.sandbox``, found through
``importlib.resources``): first steps; rays and words; homotopy vs homology; workspaces and
Proposition 1; moving obstacles and revision; tours; building scenes.  They are copied to a
folder (``./cablebot-notebooks`` or ``-o``) so that saving them never writes into
site-packages, then the first is opened with JupyterLab (or the classic Notebook) of the same
environment, whose kernel imports ``cablebot``.  ``--execute`` is the maintainers' command: it
re-runs the shipped notebooks of a checkout on a kernel and stores their outputs, the live
widget kept as its picture so that a stored notebook reads well without a kernel.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path
from typing import Any

from ..progress import wrote
from ._common import UsageError

EXAMPLES = "examples"
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("notebook", help="copy the teaching notebooks here and open them in Jupyter",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-o", "--output", type=Path, default=Path("cablebot-notebooks"), metavar="DIR",
                   help="folder to copy the notebooks to [./cablebot-notebooks]; existing files are kept")
    p.add_argument("--force", action="store_true", help="replace existing copies with the shipped notebooks")
    p.add_argument("--no-open", action="store_true", help="only copy the notebooks, do not start Jupyter")
    p.add_argument("--execute", action="store_true",
                   help="re-run the shipped notebooks and store their outputs (maintainers, in a checkout)")
    p.set_defaults(run=run)


def examples() -> list[Traversable]:
    """The shipped notebooks, in reading order (their names start with 00, 01, ...)."""
    folder = resources.files("cablebot.sandbox").joinpath(EXAMPLES)
    return sorted((f for f in folder.iterdir() if f.name.endswith(".ipynb")), key=lambda f: f.name)


def example_text(name: str) -> str:
    """One shipped notebook's text (the working tree's file in a checkout)."""
    return resources.files("cablebot.sandbox").joinpath(EXAMPLES, name).read_text(encoding="utf-8")


def jupyter_command() -> list[str] | None:
    """JupyterLab, else the classic Notebook, preferring the running environment's own scripts."""
    here = str(Path(sys.executable).parent)
    for script in ("jupyter-lab", "jupyter-notebook"):
        found = shutil.which(script, path=here) or shutil.which(script)
        if found:
            return [found]
    return None


def execute(path: Path, timeout: int = 600) -> Any:
    """Run one notebook on a fresh kernel in its folder; widget outputs keep their picture only."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)  # type: ignore[no-untyped-call]
    NotebookClient(nb, kernel_name="python3", timeout=timeout, store_widget_state=False,
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if WIDGET_VIEW in data:
                del data[WIDGET_VIEW]
                data["text/plain"] = "(the live canvas: run the cell to drag on it)"
        cell.get("metadata", {}).pop("execution", None)
    nb.metadata.pop("widgets", None)
    return nb


def _execute_all() -> int:
    import nbformat

    folder = Path(str(resources.files("cablebot.sandbox").joinpath(EXAMPLES)))
    if not (folder.parents[1] / "pyproject.toml").exists():
        raise UsageError("--execute rewrites the checkout's sandbox/examples: run it from an editable install")
    for p in sorted(folder.glob("*.ipynb")):
        nbformat.write(execute(p), p)  # type: ignore[no-untyped-call]
        wrote(p)
    return 0


def run(args: argparse.Namespace) -> int:
    if args.execute:
        return _execute_all()
    out: Path = args.output
    if out.suffix == ".ipynb":
        raise UsageError(f"-o {out}: give a folder; the notebooks are several files")
    notebooks = examples()
    if not notebooks:
        raise UsageError("no notebooks in the installed package")
    out.mkdir(parents=True, exist_ok=True)
    kept = []
    for nb in notebooks:
        target = out / nb.name
        if target.exists() and not args.force:
            kept.append(target.name)
            continue
        target.write_text(nb.read_text(encoding="utf-8"), encoding="utf-8")
        wrote(target)
    if kept:
        print(f"{out}: kept your copies of {', '.join(kept)} (--force replaces them)", file=sys.stderr)
    first = out / notebooks[0].name
    if args.no_open:
        return 0
    command = jupyter_command()
    if command is None:
        raise UsageError(f"Jupyter is not installed: pip install jupyterlab, then: jupyter lab {first}")
    return subprocess.call([*command, str(first)])
