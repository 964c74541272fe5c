"""The widget's layout (docs/design.md §5, issue 22): the canvas and, beside it, one tab per mode.

The tabs follow the window's modes (:data:`cablebot.sandbox.model.modes.MODES`); a lesson's tab
comes first and holds only the controls its steps name.  Every row wraps and every control keeps
the width of its text, so no label is cut on a narrow page (tests/test_browser.py measures it).
"""

from __future__ import annotations

from typing import Any

from cablebot.sandbox.model.modes import MODES

__all__ = ["TABS_MIN_WIDTH", "widget_box", "refresh_tabs", "tab_rows", "lesson_rows"]

TABS_MIN_WIDTH = 560
"""Pixels the tab bar needs for its seven titles (lesson, explore, edit, sketch, tour, scenarios, design)."""


def widget_box(widget: Any) -> Any:
    """The canvas and, beside it, one tab per mode (a lesson first, with only the controls
    its steps use); every row wraps, so no label is cut in a narrow page."""
    w = widget.w
    if getattr(widget, "_tabs", None) is None:
        # wide enough for every tab's title; a narrow page puts the tabs under the canvas
        widget._tabs = w.Tab(layout=w.Layout(min_width=f"{TABS_MIN_WIDTH}px", flex="1 1 auto"))
        widget._tabs.add_class("cablebot-tabs")
        refresh_tabs(widget)
    # flex basis 0: the detail's long lines wrap in the space left, never push the column under the canvas
    side = w.VBox([widget._tabs, widget.detail],
                  layout=w.Layout(min_width=f"{TABS_MIN_WIDTH}px", flex="1 1 0%"))
    return w.VBox([w.HBox([widget.canvas, side], layout=w.Layout(align_items="flex-start", flex_flow="row wrap")),
                   widget.words_html, widget.status])


def refresh_tabs(widget: Any) -> None:
    """The tabs for the level now open (a lesson's tab follows the lesson)."""
    tabs = getattr(widget, "_tabs", None)
    if tabs is None:
        return
    rows = tab_rows(widget)
    tabs.children = [_fit(widget.w, _rows(widget.w, *r)) for r in rows.values()]
    for i, name in enumerate(rows):
        tabs.set_title(i, name)
    tabs.selected_index = 0


def _rows(w: Any, *rows: Any) -> Any:
    return w.VBox([w.HBox(list(r), layout=w.Layout(flex_flow="row wrap")) if isinstance(r, (list, tuple))
                   else r for r in rows])


def tab_rows(widget: Any) -> dict[str, list[Any]]:
    """Each tab's rows of controls: the modes of the window (modes.MODES), a lesson's first."""
    explore = [[widget.level_picker], [widget.limit], [widget.workspace], [widget.prev_button, widget.next_button],
               [widget.tool], [widget.layer_picker], widget.table]
    tabs = {"explore": explore, "edit": [widget._edit_box()], "sketch": [widget._sketch_box()],
            "tour": [widget._tour_box()], "scenarios": [widget._scenario_box()], "design": [widget._design_box()]}
    assert list(tabs) == list(MODES)
    lesson = widget.model.lesson if hasattr(widget, "controller") else None
    if lesson is not None:
        tabs = {"lesson": lesson_rows(widget, lesson.lesson.actions()), **tabs}
    return tabs


def lesson_rows(widget: Any, actions: set[str]) -> list[Any]:
    """Only the controls a lesson's steps name (and the description and the next lesson)."""
    controls = {"sketch": [widget.sketch_toggle], "pull_taut": [widget.taut_button],
                "compare": [widget.compare_button], "clear_sketches": [widget.clear_sketch_button],
                "next_workspace": [widget.next_button], "lower_limit": [widget.lower_button],
                "raise_limit": [widget.raise_button], "predict": [widget.prediction, widget.predict_button],
                "play_tour": [widget.plan_button, widget.play_button], "next_lesson": [widget.next_lesson_button]}
    used = [c for a, cs in controls.items() if a in actions for c in cs]
    return [used, [widget.about_button], widget.about]


def _fit(w: Any, box: Any) -> Any:
    """Let every row wrap and every control keep the width of its text (nothing cut)."""
    stack = [box]
    while stack:
        x = stack.pop()
        if isinstance(x, w.HBox):
            x.layout.flex_flow = "row wrap"
        if isinstance(x, (w.Button, w.ToggleButton)):
            x.layout.width, x.layout.flex = "auto", "0 0 auto"
        elif isinstance(x, (w.Checkbox, w.Dropdown, w.FloatSlider, w.Text, w.FloatText, w.SelectMultiple,
                            w.ToggleButtons)) and x.description:
            x.style.description_width = "initial"
        if isinstance(x, w.ToggleButtons):
            x.style.button_width = "auto"
        stack.extend(getattr(x, "children", ()))
    return box
