"""``cablebot notebook``: copy the example notebook out of the installed package and open it.

The notebook ships inside the wheel (package data of ``cablebot.sandbox``, found through
``importlib.resources``).  It is copied to the current folder (or ``-o``) so that saving it
never writes into site-packages, then opened with JupyterLab (or the classic Notebook) of the
same environment, whose kernel imports ``cablebot``.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from importlib import resources
from pathlib import Path

from ..progress import wrote
from ._common import UsageError

EXAMPLE = ("examples", "cablebot.ipynb")


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("notebook", help="copy the example notebook here and open it in Jupyter",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-o", "--output", type=Path, default=Path("cablebot.ipynb"), metavar="FILE.ipynb",
                   help="where to copy the notebook [./cablebot.ipynb]; an existing file is opened as is")
    p.add_argument("--force", action="store_true", help="replace an existing FILE with the example")
    p.add_argument("--no-open", action="store_true", help="only copy the notebook, do not start Jupyter")
    p.set_defaults(run=run)


def example_text() -> str:
    """The example notebook as shipped (the working tree's file in a checkout)."""
    return resources.files("cablebot.sandbox").joinpath(*EXAMPLE).read_text(encoding="utf-8")


def jupyter_command() -> list[str] | None:
    """JupyterLab, else the classic Notebook, preferring the running environment's own scripts."""
    here = str(Path(sys.executable).parent)
    for script in ("jupyter-lab", "jupyter-notebook"):
        found = shutil.which(script, path=here) or shutil.which(script)
        if found:
            return [found]
    return None


def run(args: argparse.Namespace) -> int:
    out: Path = args.output
    if out.suffix != ".ipynb":
        raise UsageError(f"-o {out}: the notebook file must end in .ipynb")
    if out.exists() and not args.force:
        print(f"{out} exists: opening it as is (--force replaces it with the example)", file=sys.stderr)
    else:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(example_text(), encoding="utf-8")
        wrote(out)
    if args.no_open:
        return 0
    command = jupyter_command()
    if command is None:
        raise UsageError(f"Jupyter is not installed: pip install jupyterlab, then: jupyter lab {out}")
    return subprocess.call([*command, str(out)])
