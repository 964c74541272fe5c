"""Shared test configuration: hypothesis profiles, headless SDL, the app and notebook-widget fixtures."""

import os

import pytest
from hypothesis import HealthCheck, settings

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

settings.register_profile(
    "default", deadline=None, max_examples=60,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
settings.register_profile("thorough", parent=settings.get_profile("default"), max_examples=500)
# CI runs the same examples every time (a failure there is reproducible, never a roll of the dice).
settings.register_profile("ci", parent=settings.get_profile("default"), derandomize=True, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "default"))


@pytest.fixture
def make_widget():
    """Notebook widgets (``make_widget(level, size=400)``), closed after the test."""
    from cablebot.sandbox.notebook.widget import CablebotWidget

    made = []

    def make(level, **kw):
        w = CablebotWidget(level, size=kw.pop("size", 400), **kw)
        made.append(w)
        return w

    yield make
    for w in made:
        w.whatif.close()
        w.model.close()


@pytest.fixture
def make_app():
    """Headless apps (``make_app(level, **kw)``: sync recompute, physics off), closed after the test."""
    from cablebot.sandbox.app.window import App

    apps = []

    def make(level, **kw):
        kw.setdefault("recompute", "sync")
        kw.setdefault("physics", False)
        app = App(level, headless=True, size=(600, 600), **kw)
        apps.append(app)
        return app

    yield make
    for app in apps:
        app.close()
