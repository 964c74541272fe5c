"""``cablebot bench``: run the benchmark scripts of ``tests/benchmarks`` (a source checkout).

Each script prints its tables; only ``--write`` records them in ``tests/benchmarks/RESULTS.md``.
A script that compares against peers lists them in a module-level ``PEERS`` list of requirements.
Those peers pin their own dependencies (extremitypathfinder wants numpy < 2), so such a script
runs in a virtual environment of its own, made once under the user's cache folder and reused
while the checkout's ``pyproject.toml`` and the requirements stay the same: the environment
``cablebot`` itself runs in is never changed.  Scripts without peers run in this interpreter.
"""

from __future__ import annotations

import argparse
import ast
import hashlib
import json
import os
import subprocess
import sys
import venv
from pathlib import Path

from ..progress import wrote
from ._common import UsageError, output_folder, source_checkout

STAMP = "cablebot-bench.json"
WRITE_ENV = "CABLEBOT_BENCH_WRITE"  # read by tests/benchmarks/_results.py


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("bench", help="run benchmarks and print their tables (peers in their own venv)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("names", nargs="*", metavar="NAME", help="benchmarks to run (default: all); --list shows them")
    p.add_argument("--list", action="store_true", help="list the benchmarks and the peers each one needs")
    p.add_argument("--write", action="store_true", help="also record the tables in tests/benchmarks/RESULTS.md")
    p.add_argument("--peers-env", type=output_folder, metavar="DIR",
                   help=f"the peers' virtual environment [{default_peers_env()}]")
    p.set_defaults(run=run)


def default_peers_env() -> Path:
    """``<user cache>/cablebot/bench-pyXY``: one per Python version, outside any project."""
    if sys.platform == "win32":
        cache = Path(os.environ.get("LOCALAPPDATA") or Path.home() / "AppData" / "Local")
    elif sys.platform == "darwin":
        cache = Path.home() / "Library" / "Caches"
    else:
        cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return cache / "cablebot" / f"bench-py{sys.version_info.major}{sys.version_info.minor}"


def bench_dir() -> Path:
    root = source_checkout()
    if root is None or not (root / "tests" / "benchmarks").is_dir():
        raise UsageError("the benchmarks live in the source checkout (tests/benchmarks): clone the repository, "
                         "run `pip install -e .` in it, then `cablebot bench` from there")
    return root / "tests" / "benchmarks"


def available(folder: Path) -> dict[str, list[str]]:
    """Benchmark name -> the peers' requirements its script declares (``PEERS``; read, not imported)."""
    return {p.stem.removeprefix("bench_"): declared_peers(p) for p in sorted(folder.glob("bench_*.py"))}


def declared_peers(script: Path) -> list[str]:
    for node in ast.parse(script.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "PEERS" for t in node.targets):
            return [str(r) for r in ast.literal_eval(node.value)]
    return []


def _python(env: Path) -> Path:
    return env / ("Scripts/python.exe" if sys.platform == "win32" else "bin/python")


def peers_python(env: Path, requirements: list[str], root: Path) -> Path:
    """The peers' interpreter: ``env`` with the checkout (editable) and ``requirements`` installed."""
    want = {"requirements": sorted(requirements), "checkout": str(root),
            "pyproject": hashlib.sha256((root / "pyproject.toml").read_bytes()).hexdigest()}
    stamp = env / STAMP
    if _python(env).exists() and stamp.exists() and json.loads(stamp.read_text()) == want:
        return _python(env)
    by_hand = (f"python -m venv {env} && {_python(env)} -m pip install -e {root} "
               + " ".join(f"'{r}'" for r in requirements))
    print(f"setting up the peers' environment in {env} (once; later runs reuse it):\n  {by_hand}",
          file=sys.stderr, flush=True)
    try:
        if not _python(env).exists():
            venv.create(env, with_pip=True)
    except (OSError, subprocess.CalledProcessError) as exc:
        raise UsageError(f"cannot create a virtual environment in {env} ({exc}); "
                         f"install the venv module (e.g. apt install python3-venv), or by hand: {by_hand}") from None
    code = _pip_install(_python(env), ["-e", str(root), *requirements])
    if code != 0:
        raise UsageError(f"installing the peers into {env} failed (pip exited {code}); by hand: {by_hand}")
    stamp.write_text(json.dumps(want, indent=1) + "\n")
    wrote(stamp)
    return _python(env)


def _pip_install(python: Path, args: list[str]) -> int:
    return subprocess.call([str(python), "-m", "pip", "install", "-q", *args])


def run(args: argparse.Namespace) -> int:
    folder = bench_dir()
    root = folder.parents[1]
    benches = available(folder)
    if args.list:
        for name, peers in benches.items():
            print(f"{name:<14} {'peers: ' + ', '.join(peers) + ' (own environment)' if peers else '-'}")
        return 0
    unknown = sorted(set(args.names) - set(benches))
    if unknown:
        raise UsageError(f"unknown benchmark {', '.join(unknown)}; available: {', '.join(benches)}")
    env = {**os.environ, WRITE_ENV: "1" if args.write else "0"}
    all_peers = sorted({r for peers in benches.values() for r in peers})  # one environment serves every script
    code = 0
    for name in args.names or list(benches):
        peers = benches[name]
        python = peers_python(args.peers_env or default_peers_env(), all_peers, root) if peers else Path(sys.executable)
        print(f"== bench {name}" + (f" (in {python.parents[1]})" if peers else ""), file=sys.stderr, flush=True)
        code |= subprocess.call([str(python), "-m", f"tests.benchmarks.bench_{name}"], cwd=root, env=env)
    return code
