"""A notebook served by Voila on localhost and driven by headless Chromium (selenium).

Shared by ``tests/test_browser.py`` and ``tests/benchmarks/bench_notebook.py``.  :func:`missing`
says why a browser run cannot happen here (no Chromium, no chromedriver, no Voila or selenium);
:class:`LivePage` starts the server (its own process group, ended by its id), opens the page
and offers real mouse drags on the canvas, its pixels and the cable words printed under it.
"""

from __future__ import annotations

import base64
import importlib.util
import io
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Sequence
from pathlib import Path
from typing import Any

CHROME_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run")
SIZE = 560
"""The widget's canvas size in the served notebook (pixels)."""
INSTRUMENT = """
window.__moves = []; window.__draws = [];
const c = document.querySelector('canvas.cablebot-canvas');
c.addEventListener('mousemove', () => window.__moves.push(performance.now()));
new MutationObserver(() => window.__draws.push(performance.now())).observe(
    document.querySelector('.cablebot-words'), {subtree: true, childList: true, characterData: true});
window.__status = [];
const s = document.querySelector('.cablebot-status');
new MutationObserver(() => window.__status.push([performance.now(), s.textContent])).observe(
    s, {subtree: true, childList: true, characterData: true});
"""
"""Browser-side timestamps of every mouse move on the canvas and every redraw the kernel sends
(the words line under the canvas is rewritten with each frame, right after the canvas batch),
and the status line's texts (which recompute result each frame shows)."""


def chromium() -> tuple[str | None, str | None]:
    return (shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome"),
            shutil.which("chromedriver"))


def missing() -> str | None:
    """Why the browser test cannot run here, or None."""
    browser, driver = chromium()
    if browser is None:
        return "no Chromium (apt-get install chromium chromium-driver; .ci/run does it)"
    if driver is None:
        return "no chromedriver (apt-get install chromium-driver)"
    for module in ("selenium", "voila"):
        if importlib.util.find_spec(module) is None:
            return f"{module} is not installed (pip install -e '.[test]')"
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def write_notebook(folder: Path, level: str, recompute: str = "auto") -> Path:
    cell = ("from cablebot.sandbox.notebook import CablebotWidget\n"
            f"w = CablebotWidget({level!r}, size={SIZE}, recompute={recompute!r})\nw")
    nb = {"cells": [{"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [],
                     "source": cell}],
          "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}},
          "nbformat": 4, "nbformat_minor": 5}
    path = folder / "live.ipynb"
    path.write_text(json.dumps(nb))
    return path


class LivePage:
    """Voila serving a one-cell notebook with the widget on ``level``, open in headless Chromium."""

    def __init__(self, level: str = "paper-fig7", timeout: float = 120.0, recompute: str = "auto") -> None:
        self.level, self.timeout, self.recompute = level, timeout, recompute
        self.folder = Path(tempfile.mkdtemp(prefix="cablebot-browser-"))
        self.server: subprocess.Popen[bytes] | None = None
        self.driver: Any = None

    def __enter__(self) -> LivePage:
        try:
            self._serve()
            self._open()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _serve(self) -> None:
        nb = write_notebook(self.folder, self.level, self.recompute)
        self.port = _free_port()
        env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy",
                   JUPYTER_CONFIG_DIR=str(self.folder / "config"), JUPYTER_RUNTIME_DIR=str(self.folder / "rt"))
        self.log = open(self.folder / "voila.log", "wb")  # noqa: SIM115 (closed in close())
        self.server = subprocess.Popen(
            [sys.executable, "-m", "voila", "--no-browser", f"--port={self.port}", "--Voila.ip=127.0.0.1",
             str(nb)], cwd=self.folder, env=env, stdout=self.log, stderr=subprocess.STDOUT,
            start_new_session=True)
        self.url = f"http://127.0.0.1:{self.port}/"
        deadline = time.monotonic() + self.timeout
        while time.monotonic() < deadline:
            if self.server.poll() is not None:
                raise RuntimeError(f"voila exited: {(self.folder / 'voila.log').read_text()[-2000:]}")
            try:  # any HTTP answer means the server is up (the page itself would start a kernel)
                with urllib.request.urlopen(self.url + "favicon.ico", timeout=2):
                    return
            except urllib.error.HTTPError:
                return
            except OSError:
                time.sleep(0.3)
        raise TimeoutError(f"voila did not answer on {self.url} in {self.timeout:g} s")

    def _open(self) -> None:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service

        browser, driver = chromium()
        opts = webdriver.ChromeOptions()
        for flag in CHROME_FLAGS:
            opts.add_argument(flag)
        opts.add_argument(f"--user-data-dir={self.folder / 'chrome-profile'}")
        opts.add_argument("--window-size=1280,900")
        opts.binary_location = str(browser)
        self.driver = webdriver.Chrome(service=Service(str(driver)), options=opts)
        self.driver.set_script_timeout(30)
        self.driver.get(self.url)
        self.canvas = self.wait(lambda d: d.find_element("css selector", "canvas.cablebot-canvas"))
        self.wait(lambda d: "b1:" in self.words_text() and self.draws() >= 1 and self.painted() > 0.9)
        self.driver.execute_script(INSTRUMENT)

    def wait(self, cond: Any, timeout: float | None = None) -> Any:
        from selenium.common.exceptions import NoSuchElementException
        from selenium.webdriver.support.ui import WebDriverWait

        return WebDriverWait(self.driver, timeout or self.timeout, poll_frequency=0.05,
                             ignored_exceptions=(NoSuchElementException,)).until(cond)

    def _text(self, selector: str) -> str:
        # read in the page in one step: the widget rewrites these elements with every frame
        js = "const e = document.querySelector(arguments[0]); return e ? e.textContent : '';"
        return str(self.driver.execute_script(js, selector))

    def words_text(self) -> str:
        return self._text(".cablebot-words .words")

    def words(self) -> list[str]:
        """The cable words under the canvas, b1 first (``b1: (empty)  b2: a ...``)."""
        import re

        parts = re.split(r"\s*b\d+: ", " " + self.words_text())
        return [p.strip() for p in parts[1:]]

    def draws(self) -> int:
        text = self._text(".cablebot-words .draws")
        return int(text.split()[-1]) if text else 0

    def status(self) -> str:
        return self._text(".cablebot-status")

    def settled(self) -> bool:
        """The status line shows a complete recompute (neither pending nor still listing)."""
        status = self.status()
        return "pending" not in status and "listing" not in status

    def painted(self) -> float:
        """The fraction of the canvas's pixels drawn (not transparent) in the page."""
        js = ("const c = arguments[0]; const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
              "let n = 0, k = 0; for (let i = 3; i < d.length; i += 4 * 101) { k++; if (d[i] > 0) n++; }"
              "return n / k;")
        return float(self.driver.execute_script(js, self.canvas))

    def pixels(self) -> Any:
        """The canvas as the browser shows it, an RGB image (pillow)."""
        from PIL import Image

        url = self.driver.execute_script("return arguments[0].toDataURL('image/png')", self.canvas)
        return Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB")

    def drag(self, pixels: Sequence[tuple[float, float]], pause_ms: int = 16) -> None:
        """Press at the first canvas pixel, move through the others ``pause_ms`` apart, release:
        real mouse events, one per pixel given."""
        from selenium.webdriver.common.action_chains import ActionChains

        x0, y0 = pixels[0]
        chain = ActionChains(self.driver, duration=0)
        # selenium offsets are from the element's centre
        chain.move_to_element_with_offset(self.canvas, round(x0 - SIZE / 2), round(y0 - SIZE / 2))
        chain.click_and_hold()
        last = (round(x0), round(y0))
        for x, y in pixels[1:]:
            p = (round(x), round(y))
            chain.move_by_offset(p[0] - last[0], p[1] - last[1])
            if pause_ms:
                chain.pause(pause_ms / 1000)
            last = p
        chain.release()
        chain.perform()

    def timestamps(self) -> tuple[list[float], list[float]]:
        """Browser times (ms) of the mouse moves and redraws since the page was instrumented."""
        moves, draws = self.driver.execute_script("return [window.__moves, window.__draws]")
        return list(moves), list(draws)

    def statuses(self) -> list[tuple[float, str]]:
        """Browser times (ms) and texts of the status line each time it was rewritten."""
        return [(float(t), str(x)) for t, x in self.driver.execute_script("return window.__status")]

    def screenshot(self, path: Path) -> Path:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.driver.save_screenshot(str(path))
        return path

    def server_cpu(self) -> float:
        """CPU seconds used so far by the server and its descendants (the kernel)."""
        if self.server is None:
            return 0.0
        procs: dict[int, tuple[int, float]] = {}
        tick = os.sysconf("SC_CLK_TCK")
        for stat in Path("/proc").glob("[0-9]*/stat"):
            try:
                fields = stat.read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            procs[int(stat.parent.name)] = (int(fields[1]), (int(fields[11]) + int(fields[12])) / tick)
        tree, total = {self.server.pid}, 0.0
        for _ in range(4):  # a few generations: server -> kernel -> its helpers
            tree |= {pid for pid, (ppid, _) in procs.items() if ppid in tree}
        for pid in tree:
            total += procs.get(pid, (0, 0.0))[1]
        return total

    def close(self) -> None:
        if self.driver is not None:
            try:
                self.driver.quit()
            finally:
                self.driver = None
        if self.server is not None and self.server.poll() is None:
            os.killpg(self.server.pid, signal.SIGTERM)
            try:
                self.server.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(self.server.pid, signal.SIGKILL)
                self.server.wait(10)
        self.server = None
        if hasattr(self, "log"):
            self.log.close()
