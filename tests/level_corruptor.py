"""A seeded level-file corruptor: hostile variants of the built-in levels (issue 11, item 8).

Every variant is the bytes of one file.  Families: wrong types, NaN / infinity / huge numbers
(floats beyond range, integers with thousands of digits), strings for numbers, bad geometry,
encodings (latin-1, UTF-16, a BOM, invalid UTF-8, lone surrogates), nesting 1,000 deep,
duplicate keys, truncation, and size (very long strings and lists).
"""

from __future__ import annotations

import copy
import json
import random
from collections.abc import Iterator
from typing import Any

from cablebot.core.level import builtin_levels

HOSTILE_VALUES: list[Any] = [
    None, True, False, 0, -1, -0.0, 1e-320, 1e308, -1e308, float("nan"), float("inf"), float("-inf"),
    10**400, -(10**400), "12", "1e3", "", "NaN", "\ud800", "a\udfffb", [], {}, [1], [[1, 2]], [1, 2, 3],
    {"x": 1}, "x" * 5000, 2**63, 2**64 + 1, 1.5, 7,
]


def _paths(obj: Any, prefix: tuple = ()) -> Iterator[tuple]:
    """Every path (tuple of keys and indices) to a value inside ``obj``."""
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, (*prefix, i))


def _set(obj: Any, path: tuple, value: Any) -> Any:
    if not path:
        return value
    target = obj
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    return obj


def _dump(obj: Any) -> bytes:
    return json.dumps(obj, ensure_ascii=True).encode("utf-8")


def _huge_int_text(digits: int) -> str:
    return "9" * digits


def _replace_value(rng: random.Random, base: dict) -> bytes:
    obj = copy.deepcopy(base)
    path = rng.choice(list(_paths(obj))[1:])
    value = rng.choice(HOSTILE_VALUES)
    if isinstance(value, int) and abs(value) > 10**300 and rng.random() < 0.5:
        text = _dump(_set(obj, path, "@@HUGE@@")).decode()
        return text.replace('"@@HUGE@@"', _huge_int_text(rng.choice([400, 4301, 5000, 20000]))).encode()
    return _dump(_set(obj, path, value))


def _bad_geometry(rng: random.Random, base: dict) -> bytes:
    obj = copy.deepcopy(base)
    w, h = obj["bounds"]
    kind = rng.randrange(11)
    obstacles = obj.get("obstacles") or [{"id": "a", "points": [[1, 1], [2, 1], [2, 2]]}]
    obj["obstacles"] = obstacles
    o = rng.choice(obstacles)
    if kind == 0:
        o["points"] = [[0, 0], [w, h], [w, 0], [0, h]]  # a bow tie
    elif kind == 1:
        o["points"] = [[1, 1], [1, 1], [1, 1]]
    elif kind == 2:
        o["points"] = [[1, 1], [2, 2], [3, 3]]  # zero area
    elif kind == 3:
        o["points"] = [[-w, -h], [2 * w, -h], [2 * w, 2 * h]]
    elif kind == 4 and len(obstacles) > 1:
        obstacles[1]["points"] = copy.deepcopy(obstacles[0]["points"])
    elif kind == 5:
        obj["anchors"] = list(reversed(obj["anchors"]))[:1]
    elif kind == 6:
        obj["anchors"] = [[w / 2, h / 2], [0, 0]]
    elif kind == 9:  # an obstacle standing on the floor, a winch under it (on the contact)
        xs = [p[0] for p in o["points"]]
        y0 = min(p[1] for p in o["points"])
        o["points"] = [[x, y - y0] for x, y in o["points"]]
        o.pop("rep", None)
        obj["anchors"] = [[0, 0], [(min(xs) + max(xs)) / 2, 0], *obj["anchors"][2:]]
    elif kind == 10 and len(obstacles) > 1:  # two obstacles meeting corner to corner
        (x0, y0), (x1, y1) = obstacles[0]["points"][0], obstacles[1]["points"][0]
        obstacles[1]["points"] = [[x - x1 + x0, y - y1 + y0] for x, y in obstacles[1]["points"]]
        obstacles[1].pop("rep", None)
    elif kind == 7:
        obj["bounds"] = [rng.choice([1e300, 1e-300, 1e12, 3]), rng.choice([1e300, 1e-9, 200])]
    else:
        o["points"] = [[rng.uniform(0, w), rng.uniform(0, h)] for _ in range(rng.randint(3, 40))]
    return _dump(obj)


def _encoding(rng: random.Random, base: dict) -> bytes:
    obj = copy.deepcopy(base)
    obj["title"] = rng.choice(["Café ünïcode", "\ud800 lone", "ok", "\udc80", "日本語"])
    kind = rng.randrange(6)
    text = json.dumps(obj, ensure_ascii=False)
    if kind == 0:
        return text.encode("latin-1", errors="replace")
    if kind == 1:
        return text.encode("utf-16", errors="surrogatepass")
    if kind == 2:
        return b"\xef\xbb\xbf" + text.encode("utf-8", errors="surrogatepass")
    if kind == 3:
        raw = bytearray(text.encode("utf-8", errors="surrogatepass"))
        raw[rng.randrange(len(raw))] = rng.choice([0xFF, 0xC0, 0x80, 0x00])
        return bytes(raw)
    if kind == 4:
        return json.dumps(obj, ensure_ascii=True).encode()  # \ud800 escapes: valid JSON, lone surrogates
    return text.encode("utf-8", errors="surrogatepass")


def _structure(rng: random.Random, base: dict) -> bytes:
    text = _dump(base).decode()
    kind = rng.randrange(8)
    if kind == 0:
        depth = rng.choice([1000, 5000, 100_000])
        return text.replace('"title":', '"title": ' + "[" * depth + "]" * depth + ', "x":', 1).encode()
    if kind == 1:
        return text[: rng.randrange(len(text))].encode()
    if kind == 2:
        return text.replace('"format": 1', '"format": 1, "format": 1', 1).encode()
    if kind == 3:
        return b""
    if kind == 4:
        return bytes(rng.randrange(256) for _ in range(rng.randint(1, 200)))
    if kind == 5:
        obj = copy.deepcopy(base)
        obj["description"] = "d" * rng.choice([10**5, 10**6])
        return _dump(obj)
    if kind == 6:
        obj = copy.deepcopy(base)
        obj["tasks"] = [[1, 1]] * rng.choice([10**4, 10**5])
        return _dump(obj)
    return rng.choice([b"[]", b"null", b"1e999", b'"level"', b"{}", b"[" * 2000, b"NaN"])


FAMILIES = (_replace_value, _replace_value, _replace_value, _bad_geometry, _encoding, _structure)


def corrupt_levels(count: int, seed: int = 0) -> Iterator[tuple[str, bytes]]:
    """``count`` hostile level files as ``(name, bytes)``, reproducible from ``seed``."""
    rng = random.Random(seed)
    bases = [json.loads(p.read_text(encoding="utf-8")) for p in builtin_levels()]
    for i in range(count):
        family = FAMILIES[i % len(FAMILIES)]
        base = rng.choice(bases)
        yield f"{i:05d}-{family.__name__.strip('_')}.json", family(rng, base)
