"""`cablebot.core` is the pure planner: importing it (and every submodule) loads no front-end library."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import cablebot.core as core

FRONT_ENDS = ("pygame", "pymunk", "ipywidgets")

PROBE = """
import importlib, pkgutil, sys
import cablebot.core as core
names = sorted(m.name for m in pkgutil.iter_modules(core.__path__, "cablebot.core."))
for name in names:
    importlib.import_module(name)
loaded = sorted(m for m in sys.modules if m.split(".")[0] in {front_ends!r})
print(len(names), ",".join(loaded))
"""


def test_core_imports_without_front_ends() -> None:
    root = Path(core.__file__).resolve().parent
    out = subprocess.run(
        [sys.executable, "-c", PROBE.format(front_ends=set(FRONT_ENDS))],
        cwd=root, capture_output=True, text=True, timeout=120, check=False,
    )
    assert out.returncode == 0, out.stderr
    count, loaded = out.stdout.strip().split(" ", 1) if " " in out.stdout.strip() else (out.stdout.strip(), "")
    expected = len([p for p in root.glob("*.py") if p.stem != "__init__"])
    assert int(count) == expected  # every submodule was imported
    assert loaded == "", f"core loaded front-end modules: {loaded}"


def test_probe_detects_a_front_end() -> None:
    """The probe is not vacuous: importing pygame in it is reported."""
    code = "import pygame\n" + PROBE.format(front_ends=set(FRONT_ENDS))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                         check=False, env={"PYGAME_HIDE_SUPPORT_PROMPT": "1", "SDL_VIDEODRIVER": "dummy"},
                         cwd=Path(core.__file__).resolve().parent)
    assert out.returncode == 0, out.stderr
    assert "pygame" in out.stdout
