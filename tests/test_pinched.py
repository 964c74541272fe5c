"""Pinched workspaces are reported as such (issue 11, item 6): faces and connectedness in JSON and
tables; tour refusals in the user's terms (#K, t1, c1), never graph points the user never gave."""

from __future__ import annotations

import json

import pytest
import shapely

from cablebot.core.errors import CablebotError
from cablebot.core.level import load_level
from cablebot.core.tour import plan_tour
from cablebot.core.workspace import level_workspaces
from cablebot.sandbox.cli import main


def test_expect_gives_the_faces_of_a_pinched_boundary(capsys) -> None:
    assert main(["expect", "paper-fig10", "--json"]) == 0
    (b,) = json.loads(capsys.readouterr().out)["boundaries"]
    assert b["current"]["connected"] and b["current"]["faces"] == [b["current"]["area"]]
    p1 = next(c for c in b["scenarios"] if c["name"] == "P1")
    assert p1["faces"] == [7675, 3937.5] and not p1["connected"]  # the figures
    ring = p1["ring"]
    shoelace = abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(ring, ring[1:] + ring[:1]))) / 2
    assert not shapely.Polygon(ring).is_valid  # the loop touches itself
    assert sum(p1["faces"]) == pytest.approx(shoelace) == pytest.approx(p1["area"])
    assert main(["expect", "paper-fig10"]) == 0
    assert "pinched: 11612.5 in 2 faces (7675 + 3937.5), not connected" in capsys.readouterr().out


def test_workspaces_json_says_faces_and_connected(capsys) -> None:
    assert main(["workspaces", "paper-fig7", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)["workspaces"]
    assert listed and all(w["connected"] == (len(w["faces"]) == 1) for w in listed)
    assert all(sum(w["faces"]) == pytest.approx(w["area"]) for w in listed)


def test_a_winch_at_a_spike_of_the_boundary_drives_its_cable() -> None:
    """Workspace #3 of Fig. 7 runs out to winch c2 and back: c2 is on it, not outside (it once was)."""
    level = load_level("paper-fig7")
    plan = plan_tour(level, workspace=2, boundaries=level_workspaces(level), dt=1.0)
    c2 = plan.samples[0].cables[1]
    assert c2.points[-2:] == ((55.0, 140.0), (0.0, 200.0))  # along the spike


def test_tour_refusals_name_the_users_own_things() -> None:
    fig15 = load_level("paper-fig15")
    with pytest.raises(CablebotError, match=r"tasks? t\d+ \(.*\) (is|are) outside workspace #2 \(--workspace 2\)"):
        plan_tour(fig15, workspace=1, boundaries=level_workspaces(fig15), dt=1.0)
