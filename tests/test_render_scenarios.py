"""Pictures of a scenario set (paper Figs. 10, 11): small multiples, playback overlay, GIF, CLI."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

import pygame  # noqa: E402

from cablebot.core.level import load_level  # noqa: E402
from cablebot.core.reconfigure import level_expectations  # noqa: E402
from cablebot.sandbox.cli import main  # noqa: E402
from cablebot.sandbox.controller.scene import level_picture
from cablebot.sandbox.model.scenarios import cable_length_sums  # noqa: E402
from cablebot.sandbox.render.canvas import RecordingCanvas  # noqa: E402
from cablebot.sandbox.render.scenarios import _current_scene, _potential_scene, playback_scene, sheet_player
from cablebot.sandbox.render.scene import Scene, draw_scene, make_view  # noqa: E402

SCREENSHOTS = Path(__file__).resolve().parents[1] / "screenshots"


@pytest.mark.parametrize("name", ["paper-fig10", "paper-fig11"])
def test_golden_scenario_sheet(name: str) -> None:
    from tests.test_render import TOLERANCE, _differing

    golden = SCREENSHOTS / f"{name}.png"
    ratio = _differing(level_picture(load_level(name)), pygame.image.load(str(golden)))
    assert ratio <= TOLERANCE, f"{name}: {ratio:.2%} of pixels differ; run `cablebot screenshots`"


@pytest.mark.parametrize("name", ["paper-fig10", "paper-fig11"])
def test_each_panel_is_one_configuration_with_its_area_probability_and_sum(name: str) -> None:
    """Titles against core's own expectation, computed separately; ghosts only where moved."""
    level = load_level(name)
    player = sheet_player(level)
    e = level_expectations(level)[0][0]  # the cables' boundary, or the best expected one
    sums = dict(cable_length_sums(e).per_configuration)
    cur = _current_scene(level, player, cable_length_sums(e))
    assert cur.title == f"current: area {e.current.area:.2f}, cable length sum {sums['current']:.2f}"
    for k, conf in enumerate(e.scenarios):
        sc = _potential_scene(level, player, k, cable_length_sums(e))
        assert sc.title == (f"{conf.name}, p = {conf.probability:g}: area {conf.area:.2f}, "
                            f"cable length sum {sums[conf.name]:.2f}")
        assert sc.environment == level.environment.moved(level.scenarios[k].final_offsets())
        assert sc.workspaces[0].ring == conf.boundary.ring
        canvas = RecordingCanvas(make_view(level.environment))
        draw_scene(canvas, sc)
        dashed = [c for c in canvas.in_layer("scenario", "polyline") if c.args["dashed"] and c.args["closed"]]
        moved = [o for o in level.environment.obstacles if o.id in level.scenarios[k].moves]
        assert len(dashed) == len(moved)  # one ghost per moved obstacle
        markers = canvas.in_layer("scenario", "circle")
        assert len([m for m in markers if m.args["radius"] == 9]) == len(conf.stages)


def test_fig11_sheet_shows_the_best_expected_boundary() -> None:
    level = load_level("paper-fig11")
    ranked, source = level_expectations(level, cables=False)
    assert source == "limit"
    player = sheet_player(level)
    assert player.words == ranked[0].current.words
    assert player.expectation.expected_area == pytest.approx(ranked[0].expected_area)
    assert all(r.expected_area <= player.expectation.expected_area + 1e-9 for r in ranked)


def test_playback_overlay_draws_the_panel_of_stages() -> None:
    level = load_level("paper-fig10")
    player = sheet_player(level)
    player.step()
    scene = playback_scene(Scene(level.environment, level.anchors, robot=level.robot), player.frame())
    canvas = RecordingCanvas(make_view(level.environment))
    draw_scene(canvas, scene)
    texts = [c.args["text"] for c in canvas.in_layer("scenario", "text")]
    assert "1. at s = 0.818: a crosses b's ray left to right: a -> b^-1 a b" in texts  # x = 105 at s = 1/2 + (70/110)/2
    assert any(t.startswith("words: b^-1 a b | ") for t in texts)
    cables = [c.args["text"] for c in canvas.in_layer("cables", "text")]
    assert "b2: b^-1 a b" in cables


def test_render_command_draws_the_scenario_set_or_the_single_level(tmp_path) -> None:
    out = tmp_path / "f.png"
    assert main(["render", "paper-fig10", "-o", str(out), "--size", "300x300"]) == 0
    w, h = pygame.image.load(str(out)).get_size()
    assert w == 600 and h > 600  # 2 x 2 panels of 300 and the expectation strip
    assert main(["render", "paper-fig10", "-o", str(out), "--single"]) == 0
    assert pygame.image.load(str(out)).get_size() == (800, 800)


def test_expect_gif_plays_the_scenarios(tmp_path, capsys) -> None:
    from PIL import Image

    from cablebot.sandbox.render.scenarios import write_scenario_gif

    path = write_scenario_gif(load_level("paper-fig10"), tmp_path / "s.gif", fps=1, size=(220, 220))
    with Image.open(path) as im:
        assert im.format == "GIF" and im.size == (220, 220) and im.n_frames >= 10
        durations, pictures = [], []
        for k in range(im.n_frames):
            im.seek(k)
            durations.append(im.info["duration"])
            pictures.append(im.convert("RGB").tobytes())
    assert len(set(pictures)) == len(pictures)  # the obstacles move from frame to frame
    assert max(durations) >= 1500  # the stage frames are held to be read
    with pytest.raises(SystemExit) as stop:  # refused while parsing the arguments, before any work
        main(["expect", "paper-fig10", "--gif", str(tmp_path / "x.png")])
    assert stop.value.code == 2
    assert "must end in .gif" in capsys.readouterr().err


def test_pinched_deformed_boundaries_label_each_face() -> None:
    """The face labels add up to the region the loop winds round (an independent winding-number
    oracle), and to the configuration's area."""
    import re

    from tests.test_reconfigure import winding_region

    level = load_level("paper-fig10")
    player = sheet_player(level)
    for k, conf in enumerate(player.expectation.scenarios):
        scene = _potential_scene(level, player, k, None)
        canvas = RecordingCanvas(make_view(level.environment))
        draw_scene(canvas, scene)
        labels = [c.args["text"] for c in canvas.in_layer("scenario", "text")
                  if c.args["text"].startswith("face ")]
        areas = [float(re.match(r"face \d+: ([\d.]+)", t).group(1)) for t in labels]
        region, _ = winding_region(list(conf.boundary.ring))
        assert len(areas) == len(getattr(region, "geoms", [region])) == 2
        assert sum(areas) == pytest.approx(region.area, abs=0.01) == pytest.approx(conf.area, abs=0.01)
