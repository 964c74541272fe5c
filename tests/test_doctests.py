"""Every public example in core's docstrings runs."""

import doctest
import importlib
import pkgutil

import pytest

import core

MODULES = ["core"] + sorted(f"core.{m.name}" for m in pkgutil.iter_modules(core.__path__))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
