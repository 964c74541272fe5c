"""``cablebot statics`` and ``cablebot tour --csv`` (issue 25): JSON keys, physics of the numbers, errors."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from cablebot.sandbox.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def directions(doc):
    p = np.asarray(doc["point"])
    out = []
    for c in doc["cables"]:
        q = np.asarray(c["free_segment"][1]) - p
        out.append(q / np.hypot(*q))
    return np.array(out)


def test_statics_json_balances_the_load_within_the_limits(capsys):
    code, out, _ = run(capsys, "statics", "paper-fig7", "--mass", "10", "--tension-min", "1", "--tension-max", "100",
                       "--mu", "0.3", "--json")
    assert code == 0
    doc = json.loads(out)
    assert {"point", "feasible", "tensions", "capacity_margin", "cables"} <= set(doc)
    assert doc["point"] == [60.0, 60.0] and doc["feasible"] is True and doc["capacity_margin"] > 0
    t = np.asarray(doc["tensions"])
    assert directions(doc).T @ t + np.asarray(doc["force"]) == pytest.approx([0, 0], abs=1e-7)
    for c, ti in zip(doc["cables"], t):
        assert {"word", "wraps", "wrap_angle", "winch_tension"} <= set(c)
        k = 0.3 * c["wrap_angle"]
        assert c["winch_tension"]["haul"] == pytest.approx(ti * math.exp(k))
        assert c["winch_tension"]["hold"] == pytest.approx([ti * math.exp(-k), ti * math.exp(k)])
        assert math.exp(k) * 1 - 1e-9 <= ti <= 100 * math.exp(-k) + 1e-9  # move: haul and pay out
    assert [w["obstacle"] for w in doc["cables"][2]["wraps"]] == ["b", "b"]
    assert sum(w["angle"] for w in doc["cables"][2]["wraps"]) == pytest.approx(doc["cables"][2]["wrap_angle"])


def test_statics_not_held_says_why(capsys):
    code, out, _ = run(capsys, "statics", "paper-fig7", "--at", "100,150", "--mass", "10", "--tension-max", "100")
    assert code == 0
    assert "held: no: b2 would need 109.7 > 100; b3 would need 109.7 > 100" in out
    code, out, _ = run(capsys, "statics", "paper-fig7", "--at", "100,150", "--mass", "10", "--tension-max", "100",
                       "--json")
    doc = json.loads(out)
    assert doc["feasible"] is False and doc["tensions"] is None and doc["capacity_margin"] < 0


def test_statics_map_json_and_text(capsys):
    code, out, _ = run(capsys, "statics", "paper-fig7", "--map", "--mass", "10", "--tension-min", "1",
                       "--tension-max", "100", "--step", "4", "--json")
    doc = json.loads(out)
    assert code == 0 and doc["workspace"] is None and doc["area"] == 16200.0
    assert 0.2 * doc["area"] < doc["feasible_area"] < 0.8 * doc["area"] and doc["error"] < 0.1 * doc["area"]
    code, out, _ = run(capsys, "statics", "paper-fig7", "--map", "--workspace", "1", "--step", "4")
    assert out.startswith("workspace #1: area 22,662; wrench-feasible 22,662 (100 %)")


def test_workspaces_with_a_load_print_each_wrench_feasible_area(capsys):
    """``workspaces LEVEL --mass ...``: one ``workspace #k: area A; wrench-feasible F (P %) +- E`` line per
    workspace (issue 25, Deliver 3), the same figures as ``statics --map --workspace k``, in JSON too."""
    load = ["--mass", "10", "--tension-min", "1", "--tension-max", "100", "--step", "4"]
    code, out, _ = run(capsys, "workspaces", "paper-fig7", *load)
    assert code == 0
    lines = [x for x in out.splitlines() if x.startswith("workspace #")]
    assert len(lines) == 5 and "  load (0, -98.1); winch tensions in [1, 100]; mu 0; winches haul and pay out" in out
    assert "4-unit cells refined 2 times along the edge of the feasible part" in out
    code, js, _ = run(capsys, "workspaces", "paper-fig7", *load, "--json")
    doc = json.loads(js)
    assert doc["load"] == {"force": [0.0, pytest.approx(-98.1)], "tension_min": 1.0, "tension_max": 100.0, "mu": 0.0,
                           "mode": "move"}
    for k, (line, w) in enumerate(zip(lines, doc["workspaces"]), 1):
        m = w["wrench"]
        assert m["area"] == pytest.approx(w["area"]) and 0 < m["feasible_area"] < m["area"]
        assert line == (f"workspace #{k}: area {m['area']:,.0f}; wrench-feasible {m['feasible_area']:,.0f} "
                        f"({100 * m['fraction']:.0f} %) +- {m['error']:,.0f}")
        if k in (1, 5):
            _, single, _ = run(capsys, "statics", "paper-fig7", "--map", "--workspace", str(k), *load, "--json")
            assert json.loads(single)["feasible_area"] == pytest.approx(m["feasible_area"], rel=1e-12)
    _, rough, _ = run(capsys, "workspaces", "paper-fig7", *load, "--mu", "0.3", "--json")
    assert all(r["wrench"]["feasible_area"] < w["wrench"]["feasible_area"]  # friction only takes away
               for r, w in zip(json.loads(rough)["workspaces"], doc["workspaces"]))
    code, plain, _ = run(capsys, "workspaces", "paper-fig7", "--json")
    assert code == 0 and "load" not in json.loads(plain) and "wrench" not in json.loads(plain)["workspaces"][0]
    code, _, err = run(capsys, "workspaces", "paper-fig7", "--mass", "1", "--stream")
    assert code == 2 and "leave out --stream" in err


@pytest.mark.parametrize(("argv", "message"), [
    (["--tension-min", "5", "--tension-max", "1"], "--tension-max 1 is below --tension-min 5"),
    (["--mu", "z=0.2"], "--mu names no obstacle of the level: z"),
    (["-o", "x.png"], "-o writes the heat map of --map"),
    (["--at", "190,150"], "--at (190, 150) is outside the workspace"),
    (["--workspace", "9", "--map"], "--workspace 9: the level has 5 valid workspaces"),
])
def test_statics_errors(capsys, argv, message):
    code, _, err = run(capsys, "statics", "paper-fig7", *argv)
    assert code == 2 and message in err


def test_statics_bad_mu_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["statics", "paper-fig7", "--mu", "-1"])
    assert exc.value.code == 2 and "expected a coefficient in [0, 10]" in capsys.readouterr().err


def test_tour_csv_rows_match_the_samples_and_lengths_differentiate_to_speeds(capsys, tmp_path):
    out_csv = tmp_path / "tour.csv"
    code, out, _ = run(capsys, "tour", "two-obstacles", "--mass", "8", "--tension-max", "100", "--csv", str(out_csv),
                       "--json")
    assert code == 0
    doc = json.loads(out)
    rows = list(csv.DictReader(out_csv.open()))
    assert len(rows) == len(doc["samples"]) > 50
    for r, s in zip(rows, doc["samples"]):
        assert float(r["t"]) == s["t"] and [float(r["x"]), float(r["y"])] == s["robot"]
        for i, c in enumerate(s["cables"], 1):
            assert float(r[f"b{i}_length"]) == c["length"] and float(r[f"b{i}_speed"]) == -c["velocity"]
            assert (r[f"b{i}_tension"] == "") == (c["tension"] is None)
        assert int(r["held"]) == s["held"]
    t = np.array([float(r["t"]) for r in rows])
    for i in (1, 2, 3, 4):
        length = np.array([float(r[f"b{i}_length"]) for r in rows])
        speed = np.array([float(r[f"b{i}_speed"]) for r in rows])
        mid = np.diff(length) / np.diff(t)  # the motion is piecewise straight: compare where speeds agree
        ok = np.abs(speed[1:] - speed[:-1]) < 0.5
        assert np.abs(mid[ok] - 0.5 * (speed[1:] + speed[:-1])[ok]).max() < 0.5
    held = [s["held"] for s in doc["samples"]]
    assert 0 < sum(held) < len(held)


def test_tour_text_lists_where_and_why_the_load_is_not_held(capsys):
    code, out, _ = run(capsys, "tour", "two-obstacles", "--mass", "8", "--tension-max", "100")
    assert code == 0
    line = [x for x in out.splitlines() if x.startswith("not held")]
    assert line == ["not held t 1.50-2.00 s on legs start -> t2, t2 -> t1, (100.0,160.0) -> (100.0,160.0): "
                    "b2 would need 128.8 > 100; b3 would need 128.8 > 100 (worst, at (100.0,168.0))"]
    code, out, _ = run(capsys, "tour", "two-obstacles")
    assert "statics   held along the whole tour, no cables cross" in out


def test_tour_json_names_the_legs_that_leave_the_feasible_part(capsys):
    """Each stretch's legs join tasks consecutive in the tour's order, and the robot passes the leg's
    end task after the stretch starts (the leg's start task before it ends)."""
    from cablebot.core import load_level

    tasks = load_level("paper-fig15").tasks
    code, out, _ = run(capsys, "tour", "paper-fig15", "--mass", "5", "--tension-max", "120", "--json")
    doc = json.loads(out)
    names = ["start", *[f"t{k + 1}" for k in doc["order"]], "end"]
    assert code == 0 and len(doc["not_held"]) >= 2
    samples = doc["samples"]
    for st in doc["not_held"]:
        assert st["held"] is False and "would need" in st["reason"]
        inside = [s for s in samples if st["t"][0] - 1e-9 <= s["t"] <= st["t"][1] + 1e-9]
        assert all(not s["held"] for s in inside) and inside[0]["robot"] == pytest.approx(st["from"])
        for leg in st["legs"]:
            a, b = leg.split(" -> ")
            assert names.index(b) == names.index(a) + 1
            if b != "end":
                tb = min(samples, key=lambda s: math.dist(s["robot"], tasks[int(b[1:]) - 1]))["t"]
                assert tb >= st["t"][0] - 1e-9
            if a != "start":
                ta = min(samples, key=lambda s: math.dist(s["robot"], tasks[int(a[1:]) - 1]))["t"]
                assert ta <= st["t"][1] + 1e-9


def own_wraps(env_obstacles, points):
    """``[(obstacle, corner, angle)]`` at each bend of ``points``, found apart from ``core.wraps``: the
    obstacle whose corner is the bend, the angle by arccos of the two segments' unit vectors."""
    out = []
    for a, b, c in zip(points, points[1:], points[2:]):
        u, v = np.subtract(b, a), np.subtract(c, b)
        ang = math.acos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1.0, 1.0))
        hit = [(o.id, k) for o in env_obstacles for k, q in enumerate(o.points) if math.dist(q, b) < 1e-6]
        out.append((*hit[0], ang) if len(hit) == 1 else (None, -1, ang))
    return out


def proper_cross(p, q):
    """Do polylines ``p`` and ``q`` cross properly somewhere (strict orientation signs, no touching)?"""
    def o(a, b, c):
        return np.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    return any(o(a, b, c) * o(a, b, d) < 0 and o(c, d, a) * o(c, d, b) < 0
               for a, b in zip(p, p[1:]) for c, d in zip(q, q[1:]))


def check_wraps(obstacles, points, wraps, wrap_angle=None):
    want = own_wraps(obstacles, points)
    assert [(w["obstacle"], w["corner"]) for w in wraps] == [(a, b) for a, b, _ in want]
    assert [w["angle"] for w in wraps] == pytest.approx([c for _, _, c in want], abs=1e-9)
    assert np.allclose([w["point"] for w in wraps], points[1:-1]) if wraps else len(points) == 2
    if wrap_angle is not None:
        assert wrap_angle == pytest.approx(sum(c for _, _, c in want), abs=1e-9)


def test_path_json_gives_each_paths_wraps(capsys):
    from cablebot.core import load_level

    obstacles = load_level("paper-fig7").environment.obstacles
    code, out, _ = run(capsys, "path", "paper-fig7", "--start", "60,60", "--goal", "0,200", "--classes", "4", "--json")
    paths = json.loads(out)["paths"]
    assert code == 0 and len(paths) == 4 and sum(len(p["wraps"]) for p in paths) >= 4
    for p in paths:
        check_wraps(obstacles, p["points"], p["wraps"])


def test_tour_json_gives_each_samples_wraps_tensions_and_crossings(capsys):
    from cablebot.core import load_level

    obstacles = load_level("paper-fig15").environment.obstacles
    code, out, _ = run(capsys, "tour", "paper-fig15", "--mass", "5", "--tension-max", "120", "--mu", "0.2", "--json")
    samples = json.loads(out)["samples"]
    assert code == 0 and len(samples) > 50
    wrapped = 0
    for s in samples[::7]:
        assert {"held", "capacity_margin", "crossings", "reason"} <= set(s)
        for c in s["cables"]:
            pts = c["points"] if math.dist(c["points"][0], s["robot"]) < 1e-6 else c["points"][::-1]
            check_wraps(obstacles, pts, c["wraps"], c["wrap_angle"])
            wrapped += bool(c["wraps"])
            assert (c["tension"] is None) == (not s["held"])
        pts = [c["points"] for c in s["cables"]]
        want = [[i, j] for i in range(len(pts)) for j in range(i + 1, len(pts)) if proper_cross(pts[i], pts[j])]
        assert s["crossings"] == want
    assert wrapped > 20


def _fig7_with_mu(tmp_path, mu):
    from cablebot.core import load_level

    path = tmp_path / "fig7-mu.json"
    path.write_text(json.dumps(load_level("paper-fig7").to_dict() | {"mu": mu}))
    return path


def test_a_levels_mu_is_the_default_friction(capsys, tmp_path):
    # #25 Deliver 2: friction per obstacle or per level; --mu overrides the level's
    args = ("--at", "60,60", "--mass", "10", "--tension-min", "1", "--tension-max", "100", "--json")
    _, out, _ = run(capsys, "statics", "paper-fig7", "--mu", "0.3", *args)
    explicit = json.loads(out)
    _, out, _ = run(capsys, "statics", str(_fig7_with_mu(tmp_path, 0.3)), *args)
    assert json.loads(out)["tensions"] == explicit["tensions"]
    assert json.loads(out)["cables"][2]["winch_tension"] == explicit["cables"][2]["winch_tension"]
    _, out, _ = run(capsys, "statics", str(_fig7_with_mu(tmp_path, {"b": 0.3})), *args)
    per = json.loads(out)  # friction on b's corners only: each cable's capstan factor from them
    for c, t in zip(per["cables"], per["tensions"]):
        on_b = sum(w["angle"] for w in c["wraps"] if w["obstacle"] == "b")
        assert c["winch_tension"]["haul"] == pytest.approx(t * math.exp(0.3 * on_b))
    assert any(w["obstacle"] != "b" for c in per["cables"] for w in c["wraps"])  # not vacuous
    _, out, _ = run(capsys, "statics", str(_fig7_with_mu(tmp_path, 0.3)), "--mu", "0", *args)
    assert json.loads(out)["cables"][2]["winch_tension"]["haul"] == pytest.approx(json.loads(out)["tensions"][2])


@pytest.mark.parametrize("mu, message", [(-0.1, "between 0 and 10"), (11, "between 0 and 10"),
                                         ({"z": 0.3}, "mu.z: no obstacle 'z'"), ("0.3", "must be a number")])
def test_a_bad_level_mu_is_refused_by_name(tmp_path, mu, message):
    from cablebot.core import InvalidLevelError, load_level

    with pytest.raises(InvalidLevelError, match=message):
        load_level(_fig7_with_mu(tmp_path, mu))


def test_a_levels_mu_round_trips(tmp_path):
    from cablebot.core import load_level

    level = load_level(_fig7_with_mu(tmp_path, {"a": 0.2, "b": 0.5}))
    assert level.mu == {"a": 0.2, "b": 0.5}
    assert load_level(_fig7_with_mu(tmp_path, 0.4)).mu == 0.4
    again = tmp_path / "again.json"
    again.write_text(json.dumps(level.to_dict()))
    assert load_level(again).mu == level.mu


def test_the_statics_arrows_show_the_tensions_that_hold_the_load(capsys, make_app):
    """The pink arrows at the robot are the tensions ``cablebot statics`` finds for the load (they
    showed the unloaded balance, b1 longest, while b2 and b3 carry the load), in the picture and
    in the window alike."""
    from cablebot.core import MOVE, Limits, load_force, load_level
    from cablebot.sandbox.controller.scene import level_scene

    code, out, _ = run(capsys, "statics", "paper-fig7", "--mass", "10", "--tension-min", "1",
                       "--tension-max", "100", "--json")
    want = np.array(json.loads(out)["tensions"])
    load = (Limits(1.0, 100.0, load_force(10.0)), 0.0, MOVE)
    picture = level_scene(load_level("paper-fig7"), load=load)
    app = make_app(load_level("paper-fig7"))
    app.controller.set_load(*load)
    window = app.controller.scene()
    for scene in (picture, window):
        lengths = np.array([math.hypot(*vec) for _start, vec in scene.forces])
        assert code == 0 and len(lengths) == len(want) == 4
        assert lengths / lengths.max() == pytest.approx(want / want.max(), rel=1e-6)
        assert scene.statics == "holding the load"
    assert np.argmax(want) in (1, 2)  # the cables above the robot carry the weight


def test_statics_map_without_a_load_is_the_windows_map(capsys):
    """No load named: the map of unit winch limits, as the window and ``render`` draw it (it used
    tensions in [0, inf]: every margin infinite, one flat colour, a legend of 'up to 1')."""
    code, out, _ = run(capsys, "statics", "paper-fig7", "--map", "--step", "4")
    assert code == 0 and "winch tensions in [0, 1]" in out


def test_statics_map_json_says_the_limits_and_friction_it_used(capsys):
    code, out, _ = run(capsys, "statics", "paper-fig7", "--map", "--step", "4", "--json")
    doc = json.loads(out)
    assert code == 0 and (doc["tension_min"], doc["tension_max"], doc["mu"]) == (0.0, 1.0, 0.0)
    code, out, _ = run(capsys, "statics", "paper-fig7", "--map", "--step", "4", "--json", "--mass", "5", "--mu", "0.2")
    doc = json.loads(out)
    assert (doc["tension_min"], doc["tension_max"], doc["mu"]) == (0.0, None, 0.2)  # no upper limit: null


def test_tour_csv_times_carry_no_rounding_noise(capsys, tmp_path):
    out = tmp_path / "t.csv"
    code, _, _ = run(capsys, "tour", "paper-fig15", "--dt", "0.1", "--csv", str(out))
    times = [row["t"] for row in csv.DictReader(out.open())]
    ticks = times[:-1]  # the last sample is the arrival, not a multiple of dt
    assert code == 0 and "0.3" in ticks and all(len(t) < 12 for t in ticks), [t for t in ticks if len(t) >= 12]
