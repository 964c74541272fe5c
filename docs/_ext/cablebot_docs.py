"""Sphinx extension: the parts of cablebot's documentation that are generated from the code.

* ``builder-inited`` writes one API page per module of :mod:`cablebot.core` into
  ``reference/api/`` (autodoc of its members) and copies the shipped teaching notebooks into
  ``notebooks/``; both folders are build products, ignored by git.
* ``{cablebot-cli}`` walks the parser of ``cablebot.sandbox.cli.build_parser`` (every
  sub-command, its usage, arguments and options), so the reference follows the code.
* ``{level-schema} POINTER`` renders one object of ``levels/level.schema.json`` as a table; the
  build warns (an error under ``-W``) when an object of the schema is rendered nowhere.
* ``{core-exports}`` lists what ``from cablebot.core import ...`` offers, linked to its module;
  ``{core-modules}`` the modules with their first docstring lines.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import pkgutil
import re
import shutil
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from docutils import nodes
from sphinx.addnodes import pending_xref
from sphinx.application import Sphinx
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective

LOG = logging.getLogger(__name__)


# ---------------------------------------------------------------- small docutils helpers


def _literal(text: str) -> nodes.literal:
    return nodes.literal(text, text)


def _para(*parts: Any) -> nodes.paragraph:
    p = nodes.paragraph()
    for part in parts:
        p += nodes.Text(part) if isinstance(part, str) else part
    return p


def _table(header: Sequence[str], rows: Iterable[Sequence[Any]], widths: Sequence[int]) -> nodes.table:
    """A plain docutils table; cells are text, a node, or a list of nodes."""
    table = nodes.table(classes=["cablebot-table"])
    group = nodes.tgroup(cols=len(header))
    table += group
    for w in widths:
        group += nodes.colspec(colwidth=w)
    head = nodes.thead()
    group += head
    body = nodes.tbody()
    group += body
    for target, cells in ((head, [header]), (body, rows)):
        for cells_of_row in cells:
            row = nodes.row()
            for cell in cells_of_row:
                entry = nodes.entry()
                if isinstance(cell, str):
                    entry += _para(cell)
                elif isinstance(cell, list):
                    entry += _para(*cell)
                else:
                    entry += cell if isinstance(cell, nodes.Body) else _para(cell)
                row += entry
            target += row
    return table


def _section(document: nodes.document, title: str, name: str) -> nodes.section:
    section = nodes.section(ids=[nodes.make_id(name)], names=[nodes.fully_normalize_name(name)])
    section += nodes.title(title, "", _literal(title) if title.startswith("cablebot") else nodes.Text(title))
    document.note_implicit_target(section)
    return section


# ---------------------------------------------------------------- the command line


def _option_name(action: argparse.Action) -> str:
    names = ", ".join(action.option_strings) or (action.metavar or action.dest)
    if action.option_strings and action.nargs != 0:
        metavar = action.metavar or action.dest.upper()
        names += f" {' '.join(metavar) if isinstance(metavar, tuple) else metavar}"
    return names


def _option_help(action: argparse.Action) -> str:
    text = (action.help or "").replace("%(default)s", str(action.default)).replace("%%", "%")
    if action.choices and not isinstance(action, argparse._SubParsersAction):
        text += f" (one of: {', '.join(map(str, action.choices))})"
    if action.required and action.option_strings:
        text += " (required)"
    return text


def _actions_table(parser: argparse.ArgumentParser) -> nodes.table | None:
    rows = [[_literal(_option_name(a)), _option_help(a)] for a in parser._actions
            if a.help != argparse.SUPPRESS and not isinstance(a, argparse._SubParsersAction)]
    return _table(["argument", "what it does"], rows, [30, 70]) if rows else None


def _usage(text: str) -> nodes.literal_block:
    block = nodes.literal_block(text, text)
    block["language"] = "text"
    return block


def subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """The sub-command parsers of ``parser``, by name (empty when it has none)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


class CliDirective(SphinxDirective):
    """One section per ``cablebot`` sub-command, from the parser the command itself uses."""

    def run(self) -> list[nodes.Node]:
        from cablebot.sandbox.cli import build_parser

        parser = build_parser()
        out: list[nodes.Node] = [_usage(parser.format_usage().strip()),
                                 _para(parser.description or "")]
        table = _actions_table(parser)
        if table is not None:
            out.append(table)
        for name, sub in sorted(subcommands(parser).items()):
            section = _section(self.state.document, f"cablebot {name}", f"cli-{name}")
            section += _usage(sub.format_usage().strip().removeprefix("usage: "))
            if sub.description:
                for chunk in sub.description.split("\n\n"):
                    section += _para(" ".join(chunk.split()))
            table = _actions_table(sub)
            if table is not None:
                section += table
            if sub.epilog:
                section += _para(" ".join(sub.epilog.split()))
            out.append(section)
        return out


# ---------------------------------------------------------------- the level schema


def _schema(app: Sphinx | None = None) -> dict[str, Any]:
    from cablebot.core.level import SCHEMA_PATH

    return json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))


def _resolve(schema: dict[str, Any], pointer: str) -> dict[str, Any]:
    node: Any = schema
    for part in pointer.removeprefix("#").strip("/").split("/"):
        if part:
            node = node[part]
    return node


def _defs_anchor(ref: str) -> str:
    return f"level-{ref.rsplit('/', 1)[-1]}"


def _type_cell(prop: dict[str, Any]) -> list[nodes.Node]:
    """A short type, with links to the objects of ``$defs`` it refers to."""
    parts: list[nodes.Node] = []
    if "$ref" in prop:
        name = prop["$ref"].rsplit("/", 1)[-1]
        ref = nodes.reference("", "", internal=True, refuri=f"#{_defs_anchor(prop['$ref'])}")
        ref += _literal(name)
        parts.append(ref)
    elif "const" in prop:
        parts.append(nodes.Text(f"always {json.dumps(prop['const'])}"))
    elif "oneOf" in prop or "anyOf" in prop:  # alternatives, each with its own type (a level's mu)
        for i, alt in enumerate(prop.get("oneOf") or prop["anyOf"]):
            if i:
                parts.append(nodes.Text(", or "))
            parts.extend(_type_cell(alt))
    elif prop.get("type") == "object" and isinstance(prop.get("additionalProperties"), dict):
        parts.append(nodes.Text("object from obstacle id to "))
        parts.extend(_type_cell(prop["additionalProperties"]))
    elif prop.get("type") == "array":
        items = prop.get("items", {})
        parts.append(nodes.Text("list of "))
        parts.extend(_type_cell(items) if items else [nodes.Text("anything")])
    elif "type" in prop:
        parts.append(nodes.Text(str(prop["type"])))
    else:
        parts.append(nodes.Text("any JSON value"))
    return parts


_LIMITS = [
    ("minItems", "at least {} items"), ("maxItems", "at most {} items"), ("uniqueItems", "no repeats"),
    ("minimum", ">= {}"), ("exclusiveMinimum", "> {}"), ("maximum", "<= {}"), ("minLength", "at least {} character"),
    ("pattern", "matches {}"),
]


def _number(value: Any) -> str:
    """A limit as a reader writes it: 1e-06 as 1e-6, 1e+09 as 1e9, 10.0 as 10."""
    if isinstance(value, float):
        text = f"{value:g}"
        return text.replace("e-0", "e-").replace("e+0", "e").replace("e+", "e")
    return str(value)


def _limits_of(prop: dict[str, Any]) -> list[str]:
    said = []
    for alt in prop.get("oneOf") or prop.get("anyOf") or ():
        alt_said = _limits_of(alt) + [f"each value {t}" for t in _limits_of(alt.get("additionalProperties") or {})
                                      if isinstance(alt.get("additionalProperties"), dict)]
        if alt_said:
            said.append(f"{alt.get('type', 'value')}: {', '.join(alt_said)}")
    if prop.get("minItems") is not None and prop.get("minItems") == prop.get("maxItems"):
        prop = {k: v for k, v in prop.items() if k not in ("minItems", "maxItems")} | {"exactly": prop["minItems"]}
        said.append(f"exactly {prop['exactly']} items")
    for key, text in _LIMITS:
        if key in prop and prop[key] is not False:
            value = prop[key]
            if key in ("minItems", "maxItems") and value == 1:
                text = text.replace("items", "item")
            said.append(text.format(_number(value)))
    return said


def _limits(prop: dict[str, Any]) -> str:
    said = _limits_of(prop)
    items = prop.get("items", {})
    if "$ref" not in items:
        said += [f"each {text}" for text in _limits_of(items)]
    if "additionalProperties" in prop and isinstance(prop["additionalProperties"], dict):
        said.append("keys are obstacle ids")
    return "; ".join(said)


class LevelSchemaDirective(SphinxDirective):
    """``{level-schema} #/$defs/obstacle``: one object of the schema, its keys in a table."""

    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        pointer = self.arguments[0]
        schema = _schema(self.env.app)
        obj = _resolve(schema, pointer)
        rendered = self.env.__dict__.setdefault("cablebot_schema_rendered", set())
        rendered.add(pointer)
        out: list[nodes.Node] = []
        if obj.get("description") and pointer != "#":
            out.append(_para(obj["description"]))
        out.append(self._keys(obj))
        if obj.get("dependentRequired"):
            deps = "; ".join(f"{k} needs {', '.join(v)}" for k, v in obj["dependentRequired"].items())
            out.append(_para(f"Together: {deps}."))
        if obj.get("additionalProperties") is False:
            out.append(_para("No other keys: a typo is an error that names the closest known key."))
        return out

    def _keys(self, obj: dict[str, Any]) -> nodes.table:
        required = set(obj.get("required", ()))
        rows = []
        for key, prop in obj.get("properties", {}).items():
            target = prop
            if "$ref" in prop and "description" not in prop:
                target = _resolve(_schema(self.env.app), prop["$ref"])
            rows.append([_literal(key), _type_cell(prop),
                         "yes" if key in required else "", _limits(prop),
                         target.get("description", "")])
        return _table(["key", "type", "required", "limits", "meaning"], rows, [14, 16, 8, 16, 46])


def _check_schema_coverage(app: Sphinx, env: Any) -> None:
    rendered = env.__dict__.get("cablebot_schema_rendered", set())
    if not rendered:
        return
    schema = _schema(app)
    wanted = {"#", *(f"#/$defs/{name}" for name, d in schema.get("$defs", {}).items()
                     if "properties" in d)}
    for pointer in sorted(wanted - rendered):
        LOG.warning("levels/level.schema.json: %s is rendered on no page (add a {level-schema} directive)", pointer)


# ---------------------------------------------------------------- the API of cablebot.core


def core_modules() -> list[str]:
    """Every public module of ``cablebot.core``, sorted."""
    import cablebot.core

    return sorted(f"cablebot.core.{m.name}" for m in pkgutil.iter_modules(cablebot.core.__path__)
                  if not m.name.startswith("_"))


def _first_line(obj: Any) -> str:
    doc = (getattr(obj, "__doc__", None) or "").strip()
    return " ".join(doc.split("\n\n", 1)[0].split())


def _api_page(module: str) -> str:
    return (f"# `{module}`\n\n"
            "<!-- written by docs/_ext/cablebot_docs.py at each build; edit the module's docstrings -->\n\n"
            f"```{{eval-rst}}\n.. automodule:: {module}\n"
            "   :members:\n   :ignore-module-all:\n   :show-inheritance:\n```\n")


class CoreModulesDirective(SphinxDirective):
    """The modules of ``cablebot.core``, each linked to its page, with its docstring's first line."""

    def run(self) -> list[nodes.Node]:
        rows = []
        for module in core_modules():
            short = module.removeprefix("cablebot.core.")
            ref = pending_xref("", refdomain="std", reftype="doc", reftarget=f"/reference/api/{short}",
                               refexplicit=True, refwarn=True)
            ref += _literal(short)
            rows.append([ref, _inline(_first_line(importlib.import_module(module)))])
        return [_table(["module", "what it holds"], rows, [18, 82])]


def _inline(text: str) -> list[nodes.Node]:
    """A docstring's first line as nodes: ``code`` and roles (``:class:`~x.Y```) as inline code."""
    out: list[nodes.Node] = []
    pattern = re.compile(r":[\w:]+:`~?([^`]+)`|``([^`]+)``")
    at = 0
    for m in pattern.finditer(text):
        out.append(nodes.Text(text[at:m.start()]))
        out.append(_literal(m.group(1).rsplit(".", 1)[-1] if m.group(1) else m.group(2)))
        at = m.end()
    out.append(nodes.Text(text[at:]))
    return out


class CoreExportsDirective(SphinxDirective):
    """The names of ``cablebot.core.__all__``, each linked to the module that defines it."""

    def run(self) -> list[nodes.Node]:
        import cablebot.core

        rows = []
        for name in sorted(cablebot.core.__all__, key=str.lower):
            obj = getattr(cablebot.core, name)
            module = getattr(obj, "__module__", "") or ""
            if not module.startswith("cablebot.core."):
                module = next((m for m in core_modules() if name in getattr(importlib.import_module(m), "__all__", ())),
                              "cablebot.core")
            # a type alias (Point) has no entry of its own: link it, but do not insist
            documented = inspect.isclass(obj) or inspect.isfunction(obj)
            # an alias (EnumerationProgress is enumeration.Progress) links to the real name
            real = getattr(obj, "__qualname__", name) if documented else name
            xref = self._xref(f"{module}.{real}", name, warn=documented)
            rows.append([xref, _literal(module.removeprefix("cablebot.core.")), _inline(_first_line(obj))])
        return [_table(["name", "module", "what it is"], rows, [22, 14, 64])]

    def _xref(self, target: str, text: str, *, warn: bool) -> nodes.Node:
        ref = pending_xref("", refdomain="py", reftype="obj", reftarget=target, refexplicit=True,
                           refwarn=warn)
        ref += _literal(text)
        return ref


# ---------------------------------------------------------------- generated sources


def _write_if_changed(path: Path, text: str) -> None:
    if not path.is_file() or path.read_text(encoding="utf-8") != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def shipped_notebooks() -> list[Path]:
    """The teaching notebooks installed with ``cablebot.sandbox`` (wherever the package keeps them)."""
    import cablebot.sandbox

    root = Path(cablebot.sandbox.__file__).parent
    return sorted(root.glob("**/examples/*.ipynb"))


def _generate(app: Sphinx) -> None:
    src = Path(app.srcdir)
    api = src / "reference" / "api"
    wanted = {f"{m.removeprefix('cablebot.core.')}.md": _api_page(m) for m in core_modules()}
    for stale in api.glob("*.md"):
        if stale.name not in wanted:
            stale.unlink()
    for name, text in wanted.items():
        _write_if_changed(api / name, text)
    notebooks = src / "notebooks"
    shipped = shipped_notebooks()
    if not shipped:
        LOG.warning("no teaching notebooks found under cablebot.sandbox (examples/*.ipynb)")
    for stale in notebooks.glob("*.ipynb"):
        if stale.name not in {p.name for p in shipped}:
            stale.unlink()
    for nb in shipped:
        target = notebooks / nb.name
        if not target.is_file() or target.read_bytes() != nb.read_bytes():
            notebooks.mkdir(exist_ok=True)
            shutil.copyfile(nb, target)


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("builder-inited", _generate)
    app.connect("env-check-consistency", _check_schema_coverage)
    app.add_directive("cablebot-cli", CliDirective)
    app.add_directive("level-schema", LevelSchemaDirective)
    app.add_directive("core-exports", CoreExportsDirective)
    app.add_directive("core-modules", CoreModulesDirective)
    return {"version": "1", "parallel_read_safe": False, "parallel_write_safe": True}
