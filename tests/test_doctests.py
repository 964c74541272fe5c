"""Every public example in core's docstrings runs."""

import doctest
import importlib
import pkgutil

import pytest

import cablebot.core as core

MODULES = ["cablebot.core"] + sorted(f"cablebot.core.{m.name}" for m in pkgutil.iter_modules(core.__path__))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
