"""``cablebot notebooks``: open the teaching notebooks, or re-run them to store their outputs.

The notebooks ship inside the package (``cablebot/sandbox/examples``).  Without options the
command copies them to a folder (``cablebot-notebooks`` by default; existing files are kept, so
a student's edits survive) and starts JupyterLab, or the classic Notebook, or Voila, there.
``--execute`` runs each shipped notebook on a kernel and writes it back with its outputs, the
live widget replaced by its picture so that the stored notebook reads well without a kernel
(the maintainers' command, like ``cablebot screenshots``).
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
SERVERS = (("jupyterlab", ["-m", "jupyterlab"]), ("notebook", ["-m", "notebook"]), ("voila", ["-m", "voila"]))
"""Front ends tried in turn: module to import, arguments after ``python``."""


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("notebooks", help="open the teaching notebooks in Jupyter",
                       description="Copy the teaching notebooks (first steps; rays and words; homotopy "
                       "vs homology; workspaces and Proposition 1; moving obstacles; tours; building "
                       "scenes) to a folder and open them in JupyterLab (or Notebook, or Voila).")
    p.add_argument("--dir", type=Path, default=Path("cablebot-notebooks"),
                   help="where to copy them [cablebot-notebooks]")
    p.add_argument("--no-browser", action="store_true", help="copy only; print how to open them")
    p.add_argument("--execute", action="store_true",
                   help="re-run the shipped notebooks and store their outputs (maintainers)")
    p.set_defaults(run=run)


def notebook_paths() -> list[Path]:
    return sorted(EXAMPLES.glob("*.ipynb"))


def execute(path: Path, timeout: int = 600) -> Any:
    """Run one notebook on a fresh kernel in its folder; the widget outputs keep their PNG only."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(path, as_version=4)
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


def run(args: argparse.Namespace) -> int:
    import nbformat

    from ._common import UsageError

    paths = notebook_paths()
    if not paths:
        raise UsageError(f"no notebooks in {EXAMPLES}")
    if args.execute:
        for p in paths:
            nbformat.write(execute(p), p)
            print(p)
        return 0
    args.dir.mkdir(parents=True, exist_ok=True)
    for p in paths:
        if not (args.dir / p.name).exists():
            shutil.copy(p, args.dir / p.name)
    print(f"{len(paths)} notebooks in {args.dir}/ (start with {paths[0].name})")
    return 0 if args.no_browser else _serve(args.dir, paths[0].name)


def _serve(folder: Path, first: str) -> int:
    import importlib.util

    for module, argv in SERVERS:
        if importlib.util.find_spec(module) is not None:
            target = [first] if module == "voila" else [f"--notebook-dir={folder}", str(folder / first)]
            cmd = [sys.executable, *argv, *target]
            return subprocess.call(cmd, cwd=folder if module == "voila" else None)
    print("no Jupyter front end installed: python3 -m pip install jupyterlab, then run this again",
          file=sys.stderr)
    return 2
