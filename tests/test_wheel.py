"""The wheel stands alone: built from the sources, installed (not editable) into a fresh virtual
environment outside the checkout, and used from another folder as a new user would.

To stay fast the fresh environment gets no copies of the dependencies: a ``.pth`` file points it
at this interpreter's site-packages (``.pth`` files found there, such as the editable install's
import hook, are not run, so ``cablebot`` can only come from the wheel; the test checks that).
"""

from __future__ import annotations

import json
import os
import shutil
import site
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

from cablebot.core.level import load_level
from cablebot.core.workspace import level_workspaces

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ("core", "sandbox", "levels", "pyproject.toml", "README.md")
PURE_TOP_LEVEL = {"core", "sandbox", "levels"}  # the repository's folders: never top-level modules


def _run(argv: list[str], cwd: Path, code: int = 0) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "PYTHONSTARTUP")}
    env.update(SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    r = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == code, f"{argv} exited {r.returncode}\n{r.stdout}\n{r.stderr}"
    return r


class Installed:
    def __init__(self, root: Path) -> None:
        self.root = root
        self.wheel = self._build()
        self.venv = root / "venv"
        self.elsewhere = root / "elsewhere"
        self.elsewhere.mkdir()
        self._install()

    def _build(self) -> Path:
        src = self.root / "src"  # a clean copy: no stale build/ folder from the checkout in the wheel
        for name in SOURCES:
            s = ROOT / name
            if s.is_dir():
                shutil.copytree(s, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
            else:
                src.mkdir(exist_ok=True)
                shutil.copy2(s, src / name)
        dist = self.root / "dist"
        _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", str(dist),
              str(src)], self.root)
        (wheel,) = dist.glob("cablebot-*.whl")
        return wheel

    def _install(self) -> None:
        _run([sys.executable, "-m", "venv", "--without-pip", str(self.venv)], self.root)
        self.python = self.venv / "bin" / "python"
        self.site = Path(_run([str(self.python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                              self.root).stdout.strip())
        deps = [*site.getsitepackages(), sysconfig.get_path("purelib"), sysconfig.get_path("platlib")]
        if site.ENABLE_USER_SITE:
            deps.append(site.getusersitepackages())
        (self.site / "_cablebot_test_deps.pth").write_text("\n".join(dict.fromkeys(deps)) + "\n")
        _run([sys.executable, "-m", "pip", "--python", str(self.python), "install", "-q", "--no-deps",
              str(self.wheel)], self.root)
        self.cablebot = self.venv / "bin" / "cablebot"

    def files(self) -> set[str]:
        return {str(p.relative_to(self.site)) for p in self.site.rglob("*")
                if "__pycache__" not in p.parts}

    def run(self, *args: str, code: int = 0) -> subprocess.CompletedProcess[str]:
        return _run([str(self.cablebot), *args], self.elsewhere, code)


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Installed:
    return Installed(tmp_path_factory.mktemp("wheel"))


def test_the_wheel_installs_only_under_cablebot(installed):
    with zipfile.ZipFile(installed.wheel) as z:
        names = z.namelist()
        record = next(n for n in names if n.endswith(".dist-info/RECORD"))
        recorded = [line.split(",")[0] for line in z.read(record).decode().splitlines() if line]
    dist_info = record.split("/")[0]
    assert {n.split("/")[0] for n in names} == {"cablebot", dist_info}
    assert {n.split("/")[0] for n in recorded} == {"cablebot", dist_info}
    assert not {n.split("/")[0] for n in names} & PURE_TOP_LEVEL
    levels = {n.removeprefix("cablebot/levels/") for n in names if n.startswith("cablebot/levels/")}
    assert {p.name for p in (ROOT / "levels").glob("*.json")} <= levels
    shipped = {f"cablebot/sandbox/examples/{p.name}" for p in (ROOT / "sandbox" / "examples").glob("*.ipynb")}
    assert len(shipped) == 7 and shipped <= set(names)
    fonts = {f"cablebot/sandbox/render/fonts/{n}"
             for n in ("DejaVuSansCondensed.ttf", "DejaVuSansCondensed-Bold.ttf", "LICENSE")}
    assert fonts <= set(names)  # the typeface and its licence travel with the wheel
    assert {p.split("/")[0] for p in installed.files()} == {"cablebot", dist_info, "_cablebot_test_deps.pth"}


def test_cablebot_is_imported_from_the_wheel_not_the_checkout(installed):
    code = ("import importlib.util, sys, cablebot, cablebot.core, cablebot.core.level as lv; "
            "print(list(cablebot.__path__)); print(lv.LEVELS_DIR); "
            "print([m for m in ('core', 'sandbox', 'levels') if importlib.util.find_spec(m)]); "
            "print(sorted({'pygame', 'pymunk', 'ipywidgets'} & set(sys.modules)))")
    out = _run([str(installed.python), "-c", code], installed.elsewhere).stdout
    paths, levels_dir, top, front_ends = out.splitlines()
    assert paths == str([str(installed.site / "cablebot")])
    assert Path(levels_dir) == installed.site / "cablebot" / "levels"
    assert top == "[]"
    assert front_ends == "[]"  # the planner stays pure when installed from the wheel too


def test_workspaces_from_another_folder(installed):
    out = json.loads(installed.run("workspaces", "paper-fig7", "--json").stdout)
    expected = level_workspaces(load_level("paper-fig7"))
    assert [w["words"] for w in out["workspaces"]] == [[str(x) for x in b.words] for b in expected]
    assert [w["area"] for w in out["workspaces"]] == pytest.approx([b.area for b in expected])
    assert len(expected) > 1


def test_notebook_widget_from_the_wheel(installed):
    code = ("from cablebot.sandbox.notebook import CablebotWidget; w = CablebotWidget('paper-fig7', size=200); "
            "print(w.png()[:8] == b'\\x89PNG\\r\\n\\x1a\\n', len(w.workspaces))")
    assert _run([str(installed.python), "-c", code], installed.elsewhere).stdout.split() == ["True", "5"]


def test_version(installed):
    import importlib.metadata

    assert installed.run("--version").stdout.strip() == f"cablebot {importlib.metadata.version('cablebot')}"


def test_files_are_written_here_never_into_site_packages(installed):
    before = installed.files()
    r = installed.run("render", "paper-fig7")
    assert r.stderr.splitlines() == ["wrote cablebot-out/paper-fig7.png"]
    assert (installed.elsewhere / "cablebot-out" / "paper-fig7.png").read_bytes().startswith(b"\x89PNG")
    r = installed.run("screenshots", "--only", "one-square")
    assert r.stderr.splitlines() == ["wrote screenshots/one-square.png"]
    assert (installed.elsewhere / "screenshots" / "one-square.png").stat().st_size > 1000
    r = installed.run("notebook", "--no-open")
    assert r.stderr.splitlines()[0] == "wrote cablebot-notebooks/00-first-steps.ipynb"
    assert len(r.stderr.splitlines()) == 7
    assert json.loads((installed.elsewhere / "cablebot-notebooks" / "00-first-steps.ipynb").read_text())["cells"]
    assert installed.files() == before


def test_bench_from_a_wheel_says_it_needs_the_checkout(installed):
    r = installed.run("bench", "tour", code=2)
    assert r.stderr.startswith("cablebot bench: error: the benchmarks live in the source checkout")
