"""Expected area of every valid boundary of paper-fig10 over its three scenarios (paper §IV-C).

For each length limit L: the valid boundaries (Alg. 1 + 2, not timed here), then the time to
evaluate all of them -- stages of each motion, Table I revision of every path, shortest paths
in the revised classes in each moved environment, areas, expectation and ranking -- without
and with the maximum cable lengths (§IV-C-4: n (n - 1) more searches per configuration).
Visibility graphs (one per configuration) are built inside the timed call.

Run: ``python -m tests.benchmarks.bench_reconfigure``
"""

from __future__ import annotations

from cablebot.core.level import load_level
from cablebot.core.reconfigure import expectations, motion_stages
from cablebot.core.workspace import valid_boundaries

from ._results import machine, median_time, table, write_section

LIMITS = (1000.0, 1200.0, 1500.0)


def main() -> None:
    level = load_level("paper-fig10")
    env, anchors, scenarios = level.environment, level.anchors, level.scenarios
    stages_t = median_time(lambda: [motion_stages(env, s, anchors) for s in scenarios], repeat=20)
    rows = []
    for limit in LIMITS:
        bs = valid_boundaries(env, anchors, limit)
        plain = median_time(lambda bs=bs: expectations(env, anchors, bs, scenarios, cables=False), repeat=5)
        full = median_time(lambda bs=bs: expectations(env, anchors, bs, scenarios, cables=True), repeat=3)
        best = expectations(env, anchors, bs, scenarios, cables=False)[0]
        rows.append([
            f"{limit:g}", len(bs), f"{plain * 1e3:.1f}", f"{full * 1e3:.1f}",
            f"{plain / len(bs) * 1e3:.2f}", f"{best.expected_area:.2f}",
            "; ".join(str(w) for w in best.current.words),
        ])
    body = "\n".join([
        "## Expected area under moving obstacles (paper-fig10, 3 scenarios)",
        "",
        "`python -m tests.benchmarks.bench_reconfigure` -- " + machine(),
        "",
        f"Stages of the three motions (exact rational crossing times): {stages_t * 1e6:.0f} us.",
        "",
        table(
            ["L", "boundaries", "all, areas (ms)", "all, + cable lengths (ms)", "per boundary (ms)",
             "best E[area]", "best boundary"],
            rows,
        ),
    ])
    write_section("reconfigure", body)


if __name__ == "__main__":
    main()
