"""The design sweep on a real engine: a Dask LocalCluster gives the same answer as a local process
pool and as one process (candidates are independent; results come back in candidate order)."""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import pytest

from cablebot.core.design import DesignProblem
from cablebot.core.design_search import DesignResult, design_search
from cablebot.core.level import load_level

distributed = pytest.importorskip("distributed")


def _summary(r: DesignResult) -> tuple[object, ...]:
    return (r.stages, r.complete, [(e.free, e.value, e.note) for e in r.landscape],
            [(e.anchors, e.value, None if e.boundary is None else e.boundary.words) for e in r.best])


def test_local_cluster_matches_the_local_pool_and_one_process() -> None:
    problem = DesignProblem.from_level(load_level("one-square"), n_anchors=3, walls=("bottom", "left", "top"))
    kwargs = {"step": 50.0, "coarse": 100.0, "top": 4, "in_flight": 4, "chunk": 3}
    here = design_search(problem, **kwargs)  # type: ignore[arg-type]
    ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn")
    with ProcessPoolExecutor(2, mp_context=ctx) as pool:
        local = design_search(problem, executor=pool, **kwargs)  # type: ignore[arg-type]
    # processes=False: two workers in this process, started in about a second and reliable under pytest;
    # the benchmark (tests/benchmarks/bench_design.py) runs a 2-process cluster for the speed-up
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None)
    with cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        dask = design_search(problem, executor=client.get_executor(), **kwargs)  # type: ignore[arg-type]
        ran = client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.task_prefixes))
    assert ran >= 1  # the tasks really went through the scheduler
    assert here.complete and len(here.landscape) > 20 and here.best[0].value
    assert _summary(here) == _summary(local) == _summary(dask)


def test_cli_runs_on_a_scheduler_address(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from cablebot.sandbox.cli import main

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None,
                                  scheduler_port=0) as cluster:
        assert main(["design", "three-winches", "--step", "50", "--scheduler", cluster.scheduler_address,
                     "--json"]) == 0
        remote = json.loads(capsys.readouterr().out)
    assert main(["design", "three-winches", "--step", "50", "--workers", "1", "--json"]) == 0
    here = json.loads(capsys.readouterr().out)
    assert remote["executor"].startswith("Dask scheduler") and "2 workers" in remote["executor"]
    assert remote["best"] == here["best"] and remote["landscape"] == here["landscape"]
    assert here["best"][0]["value"] == 20000
