"""The API says what it takes (issue 23, item 5): every public function of ``cablebot.core``
names its parameters (no ``**kwargs``), has type hints, and a numpydoc docstring with the
sections it needs, valid reStructuredText once napoleon has read it (what Sphinx autodoc shows)."""

from __future__ import annotations

import inspect
import io

import pytest

import cablebot.core as core

FUNCTIONS = sorted(n for n in core.__all__ if inspect.isfunction(getattr(core, n)))


def _raises(fn) -> bool:
    """Does the function's own body raise (then its docstring needs a Raises section)?"""
    return "raise " in inspect.getsource(fn)


@pytest.mark.parametrize("name", FUNCTIONS)
def test_public_functions_name_and_type_their_parameters(name):
    fn = getattr(core, name)
    sig = inspect.signature(fn)
    for p in sig.parameters.values():
        assert p.kind is not p.VAR_KEYWORD, f"{name}(**{p.name}) hides its options"
        assert p.annotation is not p.empty, f"{name}: parameter {p.name} has no type"
    assert sig.return_annotation is not sig.empty, f"{name}: no return type"


@pytest.mark.parametrize("name", FUNCTIONS)
def test_public_functions_have_numpydoc_sections(name):
    fn = getattr(core, name)
    doc = inspect.getdoc(fn) or ""
    params = [p for p in inspect.signature(fn).parameters if p not in ("self", "cls")]
    if params:
        assert "Parameters\n----------" in doc, name
        section = doc.split("Parameters\n----------", 1)[1]
        for p in params:
            assert any(line.split(" : ")[0].strip() == p or p in line.split(" : ")[0].replace(" ", "").split(",")
                       for line in section.splitlines() if line and not line.startswith(" ")), (name, p)
    assert "Returns\n-------" in doc or "Yields\n------" in doc, name
    if _raises(fn):
        assert "Raises\n------" in doc, name


@pytest.mark.parametrize("name", FUNCTIONS)
def test_docstrings_are_valid_restructuredtext_after_napoleon(name):
    pytest.importorskip("sphinx")
    from docutils.core import publish_doctree
    from docutils.utils import Reporter
    from sphinx.ext.napoleon import Config
    from sphinx.ext.napoleon.docstring import NumpyDocstring

    fn = getattr(core, name)
    text = str(NumpyDocstring(inspect.getdoc(fn) or "", Config(napoleon_use_param=True), what="function"))
    text = text.replace(":func:", "").replace(":class:", "").replace(":meth:", "").replace(":mod:", "")
    text = text.replace(":data:", "").replace(":attr:", "").replace(":exc:", "")
    stream = io.StringIO()
    publish_doctree(text, settings_overrides={"warning_stream": stream, "report_level": Reporter.WARNING_LEVEL})
    assert stream.getvalue() == "", (name, stream.getvalue())


CLASSES = sorted(n for n in core.__all__ if inspect.isclass(getattr(core, n)))


@pytest.mark.parametrize("name", CLASSES)
def test_public_classes_document_their_constructor_parameters(name):
    """Issue 26: Parameters on every public name, classes too (their constructor; a dataclass's fields)."""
    cls = getattr(core, name)
    doc = inspect.getdoc(cls) or ""
    try:
        params = [p for p in inspect.signature(cls).parameters]
    except ValueError:  # an exception with BaseException's signature: its message
        params = ["message"]
    assert "Parameters\n----------" in doc, name
    body = doc.split("Parameters\n----------", 1)[1].split("\nExamples\n--------")[0]
    named = {x.strip().lstrip("*") for line in body.splitlines() if line and not line.startswith(" ")
             for x in line.split(" : ")[0].split(",")}
    assert [p for p in params if p.lstrip("*") not in named] == [], name
