"""``cablebot bench``: peers in their own environment, readable tables, RESULTS.md only with --write."""

from __future__ import annotations

import json
from pathlib import Path

from cablebot.sandbox.cli import main
from cablebot.sandbox.commands import bench
from tests.benchmarks import _results

ROOT = Path(__file__).resolve().parents[1]


def test_list_names_the_peers(capsys):
    assert main(["bench", "--list"]) == 0
    lines = dict(line.split(None, 1) for line in capsys.readouterr().out.splitlines())
    assert {"visibility", "workspace", "tour"} <= set(lines)
    assert "pyvisgraph" in lines["visibility"] and "extremitypathfinder" in lines["visibility"]
    assert lines["tour"].strip() == "-"


def test_peers_are_declared_not_imported(tmp_path):
    script = tmp_path / "bench_x.py"
    script.write_text('import no_such_module\nPEERS = ["a>=1", "b"]\n')
    assert bench.declared_peers(script) == ["a>=1", "b"]
    (tmp_path / "bench_y.py").write_text("x = 1\n")
    assert bench.available(tmp_path) == {"x": ["a>=1", "b"], "y": []}


def test_without_a_checkout_it_says_what_to_do(monkeypatch, capsys):
    monkeypatch.setattr(bench, "source_checkout", lambda: None)
    assert main(["bench", "tour"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install -e ." in err


def test_unknown_benchmark(capsys):
    assert main(["bench", "nosuch"]) == 2
    assert "unknown benchmark nosuch; available:" in capsys.readouterr().err


def _fake_env(monkeypatch, calls, code=0):
    def create(env, with_pip):
        (Path(env) / "bin").mkdir(parents=True)
        (Path(env) / "bin" / "python").write_text("")

    def pip(python, args):
        calls.append(args)
        return code

    monkeypatch.setattr(bench.venv, "create", create)
    monkeypatch.setattr(bench, "_pip_install", pip)


def test_peer_environment_is_made_once_and_reused(tmp_path, monkeypatch, capsys):
    calls: list[list[str]] = []
    _fake_env(monkeypatch, calls)
    env = tmp_path / "peers"
    py = bench.peers_python(env, ["pyvisgraph>=0.2"], ROOT)
    assert py == env / "bin" / "python" and calls == [["-e", str(ROOT), "pyvisgraph>=0.2"]]
    assert f"wrote {env / bench.STAMP}" in capsys.readouterr().err
    assert bench.peers_python(env, ["pyvisgraph>=0.2"], ROOT) == py and len(calls) == 1  # reused
    bench.peers_python(env, ["pyvisgraph>=0.2", "other"], ROOT)  # new requirements: installed again
    assert len(calls) == 2
    assert json.loads((env / bench.STAMP).read_text())["requirements"] == ["other", "pyvisgraph>=0.2"]


def test_a_failed_peer_install_says_how_to_do_it_by_hand(tmp_path, monkeypatch, capsys):
    _fake_env(monkeypatch, [], code=1)
    monkeypatch.setattr(bench, "available", lambda folder: {"visibility": ["pyvisgraph>=0.2"]})
    assert main(["bench", "visibility", "--peers-env", str(tmp_path / "p")]) == 2
    err = capsys.readouterr().err.splitlines()[-1]
    assert "pip exited 1" in err and f"python -m venv {tmp_path / 'p'}" in err and "'pyvisgraph>=0.2'" in err
    assert not (tmp_path / "p" / bench.STAMP).exists()


def test_sections_are_printed_and_recorded_only_when_asked(tmp_path, monkeypatch, capsys):
    results = tmp_path / "RESULTS.md"
    results.write_text("# Benchmark results\n")
    monkeypatch.setattr(_results, "RESULTS", results)
    monkeypatch.delenv(_results.WRITE_ENV, raising=False)
    _results.write_section("demo", "## demo\n\n" + _results.table(["n", "s"], [[1, 0.5]]))
    out = capsys.readouterr()
    assert "| n | s |\n|---|---|\n| 1 | 0.5 |" in out.out and "RESULTS.md unchanged" in out.err
    assert results.read_text() == "# Benchmark results\n"
    monkeypatch.setenv(_results.WRITE_ENV, "1")
    _results.write_section("demo", "## demo v2")
    assert "<!-- bench:demo -->\n## demo v2\n<!-- /bench:demo -->" in results.read_text()


def test_write_flag_reaches_the_script(monkeypatch):
    seen = {}
    monkeypatch.setattr(bench.subprocess, "call", lambda argv, cwd, env: seen.update(env=env, argv=argv) or 0)
    assert main(["bench", "tour", "--write"]) == 0
    assert seen["env"][bench.WRITE_ENV] == "1" and seen["argv"][-1] == "tests.benchmarks.bench_tour"
    assert main(["bench", "tour"]) == 0 and seen["env"][bench.WRITE_ENV] == "0"
