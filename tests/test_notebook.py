"""The notebook front end: the widget's behaviour, and the example notebook run by a real kernel."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from cablebot.core.level import load_level

pytest.importorskip("ipywidgets")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "sandbox" / "examples" / "cablebot.ipynb"
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture
def widget():
    from cablebot.sandbox.notebook import CablebotWidget

    return CablebotWidget("paper-fig10", size=320)


def test_widget_shows_the_level(widget):
    assert bytes(widget.image.value).startswith(PNG)
    assert widget.obstacle.options == ("a", "b", "g")
    n = len(widget.model.workspaces)
    assert n > 0 and len(widget.workspace.options) == n
    assert f"{n} valid workspaces" in widget.status.value


def test_widget_controls_drive_the_model(widget):
    png0 = widget.image.value
    widget.workspace.value = (widget.model.selected + 1) % len(widget.model.workspaces)
    assert widget.image.value != png0
    k = len(widget.model.workspaces)
    widget.limit.value = 900.0  # a shorter cable budget: fewer valid workspaces
    assert widget.model.limit == 900.0 and len(widget.model.workspaces) <= k
    widget.obstacle.value = "a"
    widget.nudge.value = 10
    rep = widget.model.env.obstacle("a").rep
    widget.arrows[2].click()  # up
    assert widget.model.env.obstacle("a").rep == (rep[0], rep[1] + 10)


def test_widget_tasks_and_tour(widget):
    widget.task_x.value, widget.task_y.value = 60.0, 40.0
    widget.add_task_button.click()
    assert widget.model.tasks[-1] == (60.0, 40.0)
    widget.plan_button.click()
    pb = widget.playback
    assert pb is not None and widget.scrub.max == len(pb.samples) - 1
    widget.scrub.value = widget.scrub.max
    assert pb.t == pb.samples[-1].t and pb.tasks_done() == frozenset({0})
    widget.remove_task_button.click()
    assert widget.model.tasks == [] and widget.playback is None


def test_widget_errors_go_to_the_status_line(widget):
    widget.task_x.value, widget.task_y.value = 35.0, 125.0  # inside obstacle a
    widget.add_task_button.click()
    assert "not in free space" in widget.status.value and widget.model.tasks == []


def test_example_notebook_runs_on_a_real_kernel(tmp_path):
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(NOTEBOOK, as_version=4)
    env_before = os.environ.get("SDL_VIDEODRIVER")
    os.environ["SDL_VIDEODRIVER"] = "dummy"
    try:
        NotebookClient(nb, kernel_name="python3", timeout=300,
                       resources={"metadata": {"path": str(ROOT)}}).execute()
    finally:
        if env_before is None:
            os.environ.pop("SDL_VIDEODRIVER", None)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    widget_views = [o for o in outputs if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert widget_views, "the first code cell displays the widget"
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    from cablebot.sandbox.app_model import Model

    n = len(Model(load_level("paper-fig7")).workspaces)
    table = "".join(o.get("text", "") for o in nb.cells[3].outputs)
    assert n > 0 and len([ln for ln in table.splitlines() if ln.strip()[:1].isdigit()]) == n
    before = next(line for line in text.splitlines() if line.startswith("cable words before"))
    after = next(line for line in text.splitlines() if line.startswith("cable words after"))
    assert before.split(":", 1)[1] != after.split(":", 1)[1]
    assert "tour through tasks" in text
    pngs = [o for o in outputs if "image/png" in o.get("data", {})]
    assert pngs, "the last cell shows the tour picture"
