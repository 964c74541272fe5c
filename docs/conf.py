"""Sphinx configuration of cablebot's documentation (``sphinx-build -W docs OUT``).

MyST Markdown pages; the teaching notebooks rendered with their stored outputs (MyST-NB, never
executed here); the API of ``cablebot.core`` from its numpy-style docstrings (autodoc + napoleon);
the command line and the level format generated from the argparse parsers and the JSON Schema
(``_ext/cablebot_docs.py``), so neither can drift.  No network: intersphinx is off.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "cablebot"
author = "the cablebot developers"
copyright = "2026, the cablebot developers"
try:
    from importlib.metadata import version as _version

    release = _version("cablebot")
except Exception:  # a checkout that was never installed
    release = "unknown"

extensions = [
    "myst_nb",  # MyST Markdown pages and .ipynb notebooks
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "cablebot_docs",  # the generated API pages, CLI reference, level schema, notebook copies
]

nb_execution_mode = "off"  # the notebooks are stored with their outputs; a docs build never runs them
nb_merge_streams = True
myst_enable_extensions = ["colon_fence", "dollarmath", "deflist"]
myst_heading_anchors = 3
source_suffix = {".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "**.ipynb_checkpoints", "README.md"]
smartquotes = False  # "--tour" in a help text stays two hyphens, not an en dash
suppress_warnings = ["myst.header"]  # the notebooks start at level-2 headings in places

napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_preserve_defaults = True

html_theme = "furo"
html_title = "cablebot"
html_theme_options = {"navigation_with_keys": True}
