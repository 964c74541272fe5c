"""The notebook in a real browser: Voila on localhost, headless Chromium, real mouse events.

Obstacle a of paper-fig7 is dragged on the canvas up over b and right across the rays of b and
g (the paper's scenario P1).  The cable words the page prints must change exactly as the
free-group revision says (:func:`cablebot.core.revision.revise`, point-push of §IV-C), and the
canvas pixels must change where the obstacle left and arrived.  The page's screenshot goes to
pytest's temporary folder; ``CABLEBOT_WRITE_SCREENSHOTS=1`` writes it over the README's
``screenshots/notebook-browser.png`` instead (so a plain run leaves the checkout unmodified).
Skipped, with the reason, where Chromium, chromedriver, Voila or selenium are missing (``.ci/run``
installs Chromium on CI).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from cablebot.core.level import load_level
from cablebot.core.revision import revise
from tests import browser

ROOT = Path(__file__).resolve().parents[1]
SHOT = ROOT / "screenshots" / "notebook-browser.png"

pytestmark = pytest.mark.skipif(browser.missing() is not None, reason=str(browser.missing()))


def _path(view, points, step_px=5.0):
    """Canvas pixels along a polyline of world points, about ``step_px`` apart."""
    import math

    out = [view.to_screen(points[0])]
    for a, b in zip(points, points[1:]):
        pa, pb = view.to_screen(a), view.to_screen(b)
        n = max(1, round(math.dist(pa, pb) / step_px))
        out += [(pa[0] + (pb[0] - pa[0]) * k / n, pa[1] + (pb[1] - pa[1]) * k / n) for k in range(1, n + 1)]
    return out


def _close(px, color, tol=12):
    return all(abs(int(p) - int(c)) <= tol for p, c in zip(px, color))


def _share(image, view, box, color):
    """The fraction of the canvas pixels inside world box (x0, y0, x1, y1) close to ``color``
    (labels, cables and rays may cover parts of an obstacle, never most of it)."""
    (x0, y1), (x1, y0) = view.to_screen(box[:2]), view.to_screen(box[2:])
    pts = [(x, y) for x in range(round(x0), round(x1)) for y in range(round(y0), round(y1))]
    return sum(_close(image.getpixel(p), color) for p in pts) / len(pts)


def screenshot_path(tmp_path: Path) -> Path:
    """Where the page's screenshot goes: the README's picture only when asked to rewrite it."""
    return SHOT if os.environ.get("CABLEBOT_WRITE_SCREENSHOTS") == "1" else tmp_path / SHOT.name


def test_the_screenshot_is_rewritten_only_when_asked(tmp_path, monkeypatch):
    monkeypatch.delenv("CABLEBOT_WRITE_SCREENSHOTS", raising=False)
    assert screenshot_path(tmp_path) == tmp_path / "notebook-browser.png"
    monkeypatch.setenv("CABLEBOT_WRITE_SCREENSHOTS", "1")
    assert screenshot_path(tmp_path) == SHOT


def test_dragging_an_obstacle_on_the_canvas_revises_the_cable_words(tmp_path):
    from cablebot.sandbox.render.palette import OBSTACLE_COLORS, over_white
    from cablebot.sandbox.render.scene import make_view

    level = load_level("paper-fig7")
    view = make_view(level.environment, (browser.SIZE, browser.SIZE))
    fill_a = over_white((*OBSTACLE_COLORS[0][:3], 140))
    with browser.LivePage("paper-fig7") as page:
        before = page.words()
        assert before == ["(empty)", "a", "b^-1 g^-1", "g^-1"]
        shot0 = page.pixels()
        old, new = (22, 117, 53, 138), (132, 142, 163, 163)  # a's box before and after, 2 units in
        assert _share(shot0, view, old, fill_a) > 0.3 and _share(shot0, view, new, fill_a) < 0.05

        page.drag(_path(view, [(35, 125), (35, 150), (145, 150)]))
        want = [before[0], str(revise(revise(before[1], "a", "b^-1"), "a", "g^-1")), *before[2:]]
        assert want[1] == "b^-1 g^-1 a g b"
        page.wait(lambda d: page.words() == want, timeout=60)
        page.wait(lambda d: page.settled(), timeout=60)
        # the kernel may still be applying the last motions (the page is settled in between)
        page.wait(lambda d: _share(page.pixels(), view, new, fill_a) > 0.3 and page.settled(), timeout=60)

        shot1 = page.pixels()
        changed = sum(a != b for a, b in zip(shot0.tobytes(), shot1.tobytes())) / len(shot0.tobytes())
        assert changed > 0.02, f"only {changed:.1%} of the canvas changed"
        assert _share(shot1, view, old, fill_a) < 0.05 and _share(shot1, view, new, fill_a) > 0.3
        moves, draws = page.timestamps()
        assert len(moves) > 20 and draws, "the browser sent mouse moves and received redraws"
        page.screenshot(screenshot_path(tmp_path))


def test_the_scenario_buttons_play_and_step_in_the_page():
    """paper-fig10's scenarios, played from the page's own buttons: the clock runs (the slider's
    echo does not pause it), 'stage ▶' pauses on P1's first stage (the player's first stop)."""
    import re
    import time

    from cablebot.sandbox.model.model import Model

    with browser.LivePage("paper-fig10") as page:
        page.driver.set_window_size(1280, 720)  # a projector's page
        time.sleep(1.0)
        next(t for t in page.driver.find_elements("css selector", ".lm-TabBar-tab") if t.text == "scenarios").click()

        def button(text):
            return next(b for b in page.driver.find_elements("css selector", "button") if b.text.strip() == text)

        def clock():
            found = re.search(r"scenarios (\w+) ([0-9.]+)/", page.status())
            return (found.group(1), float(found.group(2))) if found else (None, 0.0)

        button("▶ play / pause scenarios").click()
        page.wait(lambda d: clock()[0] == "playing" and clock()[1] > 0, timeout=60)
        time.sleep(1.0)
        state, t = clock()
        assert state == "playing" and t > 0.5, page.status()
        # the scenario's lines are beside the room (under the tabs), not over it nor under the fold,
        # also once P1's longest line (its deformed boundary and faces) is shown
        page.wait(lambda d: "faces:" in page._text(".cablebot-detail"), timeout=60)
        canvas, detail = (page.driver.execute_script(
            "const r = document.querySelector(arguments[0]).getBoundingClientRect(); return [r.left, r.top, r.right];",
            sel) for sel in ("canvas.cablebot-canvas", ".cablebot-detail"))
        assert "P1 (p = 0.5)" in page._text(".cablebot-detail"), page._text(".cablebot-detail")
        assert detail[0] >= canvas[2] and detail[1] < canvas[1] + browser.SIZE, (canvas, detail)
        button("stop scenarios").click()
        page.wait(lambda d: clock()[0] is None, timeout=60)
        button("stage ▶").click()  # starts the picked choice (all scenarios) paused on its first stage
        first = Model(load_level("paper-fig10")).play_scenarios().stops()[0]
        page.wait(lambda d: clock()[0] == "paused", timeout=60)
        assert clock()[1] == pytest.approx(first, abs=0.05), page.status()


CUT_LABELS = """
const out = [];
const sel = '.jupyter-button, .widget-label, .widget-label-basic, .widget-toggle-button, ' +
            '.widget-checkbox label, .widget-dropdown > select, .lm-TabBar-tabLabel';
for (const e of document.querySelectorAll(sel)) {
  if (!e.offsetParent) continue;  // on a tab not shown
  if (e.scrollWidth > e.clientWidth + 1)
    out.push([(e.textContent || e.value || '').trim(), e.scrollWidth, e.clientWidth]);
}
return out;"""


def test_every_control_fits_its_label_at_1000_px_in_each_tab():
    """Issue 22: at 1000 px no button, label, tab title or dropdown cuts its text (the text's
    scrollWidth fits its box's clientWidth), on every tab; a lesson's tab shows only its controls."""
    import time

    with browser.LivePage("lesson-3-homology") as page:
        d = page.driver
        d.set_window_size(1000, 1000)
        time.sleep(1.5)
        tabs = d.find_elements("css selector", ".lm-TabBar-tab")
        assert [t.text for t in tabs] == ["lesson", "explore", "edit", "sketch", "tour", "scenarios", "design"]
        seen = {}
        for tab in tabs:
            tab.click()
            page.wait(lambda _d, tab=tab: "lm-mod-current" in tab.get_attribute("class"))
            time.sleep(0.3)
            assert d.execute_script(CUT_LABELS) == [], tab.text
            seen[tab.text] = sorted(d.execute_script(
                "return [...document.querySelectorAll('.jupyter-button')].filter(e => e.offsetParent)"
                ".map(e => e.textContent.trim())"))
        # lesson 3 names sketch, compare and pull taut (and the course goes on): nothing else
        assert seen["lesson"] == sorted(["sketch a path", "pull taut", "compare", "next lesson ▶", "about this level"])
        assert len(seen["edit"]) > len(seen["lesson"])
