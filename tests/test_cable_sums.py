"""The two "max cable length" totals of §IV-C-4, against the paper's own figures (Figs. 10, 11)."""

from __future__ import annotations

import json
import re

import pytest

from cablebot.core.level import load_level
from cablebot.core.reconfigure import Configuration, Expectation, level_expectations
from cablebot.sandbox.cli import main
from cablebot.sandbox.model.scenarios import cable_length_sums

# The paper's sub-captions give each configuration's "max cable length sum"; the figure caption
# gives one "max cable length sum" for the whole figure (transcribed from the paper's text).
PAPER = {
    "Fig. 10": ({"current": 1138.39, "P1": 2155.56, "P2": 1241.1, "P3": 1364.59}, 2155.56),
    "Fig. 11": ({"current": 1435.66, "P1": 1488.13, "P2": 1374.21, "P3": 1283.95}, 1488.13),
}


def _with_sums(sums: dict[str, float], split: dict[str, tuple[float, ...]]) -> Expectation:
    """An expectation whose configurations have the given cable lengths (geometry unused)."""
    base = level_expectations(load_level("paper-fig10"))[0][0].current
    confs = [Configuration(n, None if n == "current" else 0.25, base.environment, (), (),
                           base.boundary, split[n]) for n in sums]
    return Expectation(confs[0], tuple(confs[1:]))


@pytest.mark.parametrize("fig", sorted(PAPER))
def test_the_paper_figure_is_the_largest_configuration_sum(fig: str) -> None:
    """The caption's figure is reproduced by the largest per-configuration sum; when the cables
    peak in different configurations the sum of each cable's maximum is larger (another figure)."""
    sums, caption = PAPER[fig]
    names = list(sums)
    # four cables per configuration adding up to the paper's sum, each peaking elsewhere
    split = {n: tuple(sums[n] * w for w in ((0.4, 0.2, 0.2, 0.2), (0.2, 0.4, 0.2, 0.2),
                                             (0.2, 0.2, 0.4, 0.2), (0.2, 0.2, 0.2, 0.4))[k])
             for k, n in enumerate(names)}
    s = cable_length_sums(_with_sums(sums, split))
    assert s.largest_configuration_sum == pytest.approx(caption)
    assert s.largest_configuration == "P1"
    maxima = [max(split[n][i] for n in names) for i in range(4)]
    assert s.sum_of_cable_maxima == pytest.approx(sum(maxima))
    assert s.sum_of_cable_maxima > caption + 1


def test_expect_reports_both_totals_labelled(capsys) -> None:
    assert main(["expect", "paper-fig10"]) == 0
    out = capsys.readouterr().out
    per = {m[0]: float(m[1]) for m in re.findall(r"^  (current|P\d)\b.*\(sum ([\d.]+)\)$", out, re.M)}
    assert set(per) == {"current", "P1", "P2", "P3"}
    top = max(per, key=per.__getitem__)
    assert top == "P1"  # as in the paper's Fig. 10, configuration 1 needs the most cable
    line = next(x for x in out.splitlines() if "largest configuration's cable length sum" in x)
    assert "the paper's \"max cable length sum\"" in line
    assert line.endswith(f"{per[top]:.2f} (P1)")
    cables = next(x for x in out.splitlines() if "each cable's max over all configurations" in x)
    maxima = [float(v) for v in cables.split(": ")[1].split(" (")[0].split()]
    assert cables.endswith(f"(sum of cable maxima {sum(maxima):.2f})")
    assert sum(maxima) > per[top] + 1  # different figures: neither may pass for the other


def test_expect_json_names_both_totals(capsys) -> None:
    assert main(["expect", "paper-fig10", "--json"]) == 0
    [b] = json.loads(capsys.readouterr().out)["boundaries"]
    s = b["cable_length_sums"]
    confs = [b["current"], *b["scenarios"]]
    assert s["per_configuration"] == {c["name"]: pytest.approx(sum(c["cable_lengths"])) for c in confs}
    assert s["largest_configuration"] == "P1"
    assert s["largest_configuration_sum"] == pytest.approx(max(s["per_configuration"].values()))
    assert s["sum_of_cable_maxima"] == pytest.approx(sum(b["max_cable_lengths"]))
