"""``--json`` keeps full precision (issue 11, item 4): areas in a 1 x 1 room keep every digit."""

from __future__ import annotations

import json

from cablebot.core.level import load_level
from cablebot.core.search import shortest_path
from cablebot.core.visibility import VisibilityGraph
from cablebot.core.workspace import level_workspaces
from cablebot.sandbox.cli import main

TINY = {"format": 1, "name": "tiny", "bounds": [1, 1],
        "obstacles": [{"id": "a", "points": [[0.4, 0.4], [0.6, 0.4], [0.6, 0.6], [0.4, 0.6]]}],
        "anchors": [[0, 0], [0, 1], [1, 1], [1, 0]], "robot": [0.5, 0.2],
        "cables": [[[0.5, 0.2], [0, 0]], [[0.5, 0.2], [0, 1]], [[0.5, 0.2], [1, 1]], [[0.5, 0.2], [1, 0]]],
        "limit": 10}


def test_workspaces_and_paths_json_are_exact(tmp_path, capsys) -> None:
    f = tmp_path / "tiny.json"
    f.write_text(json.dumps(TINY))
    assert main(["workspaces", str(f), "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    listed = listed["workspaces"] if isinstance(listed, dict) else listed
    exact = level_workspaces(load_level(f))
    assert [w["area"] for w in listed] == [b.area for b in exact]
    assert [w["length"] for w in listed] == [b.length for b in exact]
    assert main(["path", str(f), "--start", "0.1,0.5", "--goal", "0.9,0.5", "--json"]) == 0
    (p,) = json.loads(capsys.readouterr().out)["paths"]
    exact_path = shortest_path(VisibilityGraph(load_level(f).environment), (0.1, 0.5), (0.9, 0.5))
    assert p["length"] == exact_path.length and p["points"] == [list(q) for q in exact_path.points]
    assert any(round(x, 6) != x for q in p["points"] for x in q) or round(p["length"], 6) != p["length"]
