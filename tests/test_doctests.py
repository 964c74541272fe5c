"""Every public example in core's docstrings runs, and every public name has one (issue 26: the
API reference shows Parameters / Returns / Raises / Examples on every public name)."""

import doctest
import importlib
import inspect
import pkgutil

import pytest

import cablebot.core as core

MODULES = ["cablebot.core"] + sorted(f"cablebot.core.{m.name}" for m in pkgutil.iter_modules(core.__path__))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
    exported = [n for n in core.__all__ if getattr(getattr(core, n), "__module__", None) == name]
    assert result.attempted > 0 or not exported, f"{name} defines {exported} and runs no example"


PUBLIC = sorted(n for n in core.__all__ if inspect.isfunction(getattr(core, n)) or inspect.isclass(getattr(core, n)))


@pytest.mark.parametrize("name", PUBLIC)
def test_every_public_name_has_an_example(name):
    doc = inspect.getdoc(getattr(core, name)) or ""
    assert "Examples\n--------" in doc and ">>> " in doc.split("Examples\n--------", 1)[1], name
