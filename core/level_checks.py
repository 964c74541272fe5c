"""Validation helpers for level files (docs/design.md §6): typed readers and geometric rules.

Every reader takes the decoded JSON value and the *field path* it came from
(``obstacles[1] (b).points``) and either returns a clean Python value or raises one
:class:`~cablebot.core.errors.InvalidLevelError` whose message names that field and says, in words a
newcomer editing a level by hand understands, what is wrong and how to fix it.

>>> read_point([3, 4.5], "robot")
(3.0, 4.5)
>>> read_point([3, "4"], "robot")
Traceback (most recent call last):
    ...
cablebot.core.errors.InvalidLevelError: robot[1]: must be a number, got a string ('4')
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Collection, Iterator, Mapping, Sequence
from typing import Any

import shapely
from shapely.geometry import LineString, Polygon
from shapely.validation import explain_validity

from .errors import InvalidLevelError
from .geometry import Point
from .perimeter import perimeter_parameter

__all__ = [
    "AREA_TOLERANCE", "HugeInteger", "parse_int", "describe", "fmt_num", "fmt_point", "read_object", "check_keys",
    "read_number", "read_string", "read_point", "read_points", "read_list", "read_identifier",
    "polygon_problem", "interiors_overlap", "perimeter_parameter", "cyclic_order_problem",
    "default_rep", "segment_enters", "swept_pieces", "sweep_hits", "first_contact", "boxes_overlap",
]

AREA_TOLERANCE = 1e-9
"""Overlaps smaller than this fraction of the environment's area are float noise, not overlaps."""

_IDENTIFIER = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


class HugeInteger(str):
    """An integer literal too long to convert (``json`` refuses > 4300 digits): kept as its text."""


def parse_int(text: str) -> int | HugeInteger:
    """``json.loads(parse_int=...)``: integers of more than 400 digits stay text (no float holds them)."""
    return HugeInteger(text) if len(text) > 400 else int(text)


def describe(value: Any) -> str:
    """A short human description of a JSON value, for error messages."""
    if isinstance(value, HugeInteger):
        return f"an integer with {len(value.lstrip('-'))} digits"
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**300:
        return f"an integer with {len(str(abs(value))) if abs(value) < 10**4000 else 'thousands of'} digits"
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        shown = value if len(value) <= 20 else value[:17] + "..."
        return f"a string ({shown!r})"
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, (int, float)):
        return f"the number {fmt_num(value)}"
    if isinstance(value, Mapping):
        return "an object"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    return type(value).__name__


def fmt_num(x: float) -> str:
    """A number as a person would write it: ``200`` rather than ``200.0``."""
    return f"{x:.10g}"


def fmt_point(p: Sequence[float]) -> str:
    """``(x, y)`` with compact numbers."""
    return f"({fmt_num(p[0])}, {fmt_num(p[1])})"


def read_object(value: Any, field: str) -> Mapping[str, Any]:
    """A JSON object (``{...}``)."""
    if not isinstance(value, Mapping):
        raise InvalidLevelError(field, f"must be a JSON object {{...}}, got {describe(value)}")
    return value


def check_keys(
    obj: Mapping[str, Any], field: str, required: Collection[str], optional: Collection[str]
) -> None:
    """Missing required keys and unknown keys (with a "did you mean" hint for typos)."""
    where = field or "the level"
    for key in required:
        if key not in obj:
            raise InvalidLevelError(field, f"{where} is missing the required key {key!r}")
    known = [*required, *optional]
    for key in obj:
        if key not in known:
            text = str(key)
            close = [k for k in known if text and (k.startswith(text) or text.startswith(k))]
            close = close or difflib.get_close_matches(text, known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; allowed keys: {', '.join(known)}"
            raise InvalidLevelError(field, f"unknown key {key!r} in {where}{hint}")


def read_number(value: Any, field: str, *, positive: bool = False) -> float:
    """A finite JSON number (not a bool, not a string, not NaN or infinity)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidLevelError(field, f"must be a number, got {describe(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise InvalidLevelError(field, f"must be a finite number, got {describe(value)}") from None
    if not math.isfinite(x):
        raise InvalidLevelError(field, f"must be a finite number, got {describe(value)}")
    if positive and x <= 0:
        raise InvalidLevelError(field, f"must be a positive number, got {fmt_num(x)}")
    return x


def read_string(value: Any, field: str, *, nonempty: bool = False) -> str:
    """A JSON string."""
    if not isinstance(value, str) or isinstance(value, HugeInteger):
        raise InvalidLevelError(field, f"must be a string, got {describe(value)}")
    try:
        value.encode("utf-8")
    except UnicodeEncodeError as exc:
        bad = value[exc.start]
        raise InvalidLevelError(
            field, f"holds a lone surrogate {bad!r} at character {exc.start}: not text that can be "
            "printed or saved; write the character itself, or a valid \\u pair") from None
    if nonempty and not value.strip():
        raise InvalidLevelError(field, "must not be empty")
    return value


def read_list(value: Any, field: str, *, min_len: int = 0, what: str = "item") -> Sequence[Any]:
    """A JSON list with at least ``min_len`` items."""
    if not isinstance(value, (list, tuple)):
        raise InvalidLevelError(field, f"must be a list [...], got {describe(value)}")
    if len(value) < min_len:
        plural = "" if min_len == 1 else "s"
        raise InvalidLevelError(field, f"needs at least {min_len} {what}{plural}, got {len(value)}")
    return value


def read_point(value: Any, field: str) -> Point:
    """An ``[x, y]`` pair of finite numbers."""
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise InvalidLevelError(field, f"must be a point [x, y], got {describe(value)}")
    return (read_number(value[0], f"{field}[0]"), read_number(value[1], f"{field}[1]"))


def read_points(value: Any, field: str, *, min_len: int = 0) -> tuple[Point, ...]:
    """A list of ``[x, y]`` points."""
    items = read_list(value, field, min_len=min_len, what="point")
    return tuple(read_point(p, f"{field}[{i}]") for i, p in enumerate(items))


def read_identifier(value: Any, field: str) -> str:
    """An obstacle id: a letter, then letters, digits or ``_`` (the letters of words)."""
    text = read_string(value, field)
    if not _IDENTIFIER.match(text):
        raise InvalidLevelError(
            field,
            f"{text!r} is not a valid obstacle id: use a letter followed by letters, digits or _ "
            "(for example 'a', 'beta', 'wall_2')",
        )
    return text


def polygon_problem(points: Sequence[Point]) -> str | None:
    """Why ``points`` is not a simple polygon with non-zero area (None when it is one)."""
    if len(points) < 3:
        return f"a polygon needs at least 3 corners, got {len(points)}"
    seen: dict[Point, int] = {}
    for i, p in enumerate(points):
        if p in seen:
            hint = " (do not repeat the first corner at the end)" if i == len(points) - 1 else ""
            return f"points[{i}] {fmt_point(p)} repeats points[{seen[p]}]{hint}"
        seen[p] = i
    if shapely.MultiPoint(points).convex_hull.area == 0.0:
        return "the corners all lie on one line, so the polygon has no area"
    poly = Polygon(points)
    if not poly.is_valid:
        return _validity_reason(explain_validity(poly))
    if poly.area == 0.0:
        return "the polygon has no area"
    return None


def _validity_reason(text: str) -> str:
    """GEOS's explanation turned into advice."""
    m = re.search(r"\[([-\d.e+]+) ([-\d.e+]+)\]", text)
    where = f" at ({fmt_num(float(m.group(1)))}, {fmt_num(float(m.group(2)))})" if m else ""
    if "Self-intersection" in text:
        return (f"the outline crosses or touches itself{where}: the polygon must be simple; "
                "list the corners in order around it")
    return f"not a simple polygon ({text})"


def interiors_overlap(a: shapely.Geometry, b: shapely.Geometry, *, area_scale: float) -> bool:
    """True when the interiors of two polygons meet (touching along edges or at points is fine).

    Overlaps below ``AREA_TOLERANCE * area_scale`` are float noise; pass the smaller polygon's
    area, so that the test does not loosen as the room grows.
    """
    if not a.intersects(b) or a.touches(b):
        return False
    return bool(a.intersection(b).area > AREA_TOLERANCE * area_scale)


def cyclic_order_problem(params: Sequence[float]) -> str | None:
    """Why distinct perimeter parameters are not cyclically monotone (None when they are)."""
    n = len(params)
    if n < 3:
        return None
    descents = sum(params[(i + 1) % n] < params[i] for i in range(n))
    if descents in (1, n - 1):
        return None
    order = sorted(range(n), key=lambda i: params[i])
    return ("anchors must be listed in order along the boundary (either direction), but walking "
            "anticlockwise from (0, 0) they come as anchors"
            f"[{', '.join(str(i) for i in order)}]")


def default_rep(poly: Polygon, taken: Collection[float], *, min_gap: float) -> Point | None:
    """A deterministic point strictly inside ``poly`` whose x keeps ``min_gap`` from ``taken``.

    Starts from shapely's representative point; if its x clashes (docs/design.md §3: no two rays on one
    vertical line) it tries vertical lines stepping outwards from it and takes the middle of the
    longest piece of the line inside the polygon.
    """
    rp = poly.representative_point()
    if _x_free(rp.x, taken, min_gap):
        return (rp.x, rp.y)
    minx, miny, maxx, maxy = poly.bounds
    step = (maxx - minx) / 64
    for k in range(1, 64):
        for x in (rp.x + k * step, rp.x - k * step):
            if not (minx < x < maxx) or not _x_free(x, taken, min_gap):
                continue
            cut = poly.intersection(LineString([(x, miny - 1), (x, maxy + 1)]))
            pieces = [g for g in getattr(cut, "geoms", [cut]) if g.geom_type == "LineString"]
            if not pieces:
                continue
            longest = max(pieces, key=lambda g: g.length)
            mid = longest.interpolate(0.5, normalized=True)
            if longest.length > 0 and poly.contains(mid):
                return (x, mid.y)
    return None


def _x_free(x: float, taken: Collection[float], min_gap: float) -> bool:
    return all(abs(x - t) > min_gap for t in taken)


def segment_enters(p: Point, q: Point, solid: shapely.Geometry) -> bool:
    """True when the segment ``pq`` passes through the interior of ``solid`` (touching is fine)."""
    if solid.is_empty:
        return False
    seg = shapely.Point(p) if p == q else LineString([p, q])
    return bool(seg.relate_pattern(solid, "T********"))


def swept_pieces(points: Sequence[Point], v: Point) -> Iterator[Polygon]:
    """Closed pieces whose union is the polygon swept along the translation ``v`` (§IV-C).

    The Minkowski sum of a simple polygon with the segment ``[0, v]`` is the polygon, its
    translate, and every edge swept into a parallelogram.  Interiors of the union meet another
    polygon's interior exactly when some piece's interior does (each piece is the closure of its
    interior), so the pieces are tested one by one and no union (with its float noise) is built.
    """
    vx, vy = v
    yield Polygon(points)
    if vx == 0 and vy == 0:
        return
    yield Polygon([(x + vx, y + vy) for x, y in points])
    n = len(points)
    for i in range(n):
        (px, py), (qx, qy) = points[i], points[(i + 1) % n]
        if (qx - px) * vy - (qy - py) * vx != 0:
            yield Polygon([(px, py), (qx, qy), (qx + vx, qy + vy), (px + vx, py + vy)])


def sweep_hits(points: Sequence[Point], v: Point, other: Polygon, *, area_scale: float) -> bool:
    """True when the polygon ``points``, translated along ``v``, ever overlaps ``other``'s interior."""
    xs, ys = [x for x, _ in points], [y for _, y in points]
    box = (min(xs) + min(v[0], 0), min(ys) + min(v[1], 0), max(xs) + max(v[0], 0), max(ys) + max(v[1], 0))
    if not boxes_overlap(box, other.bounds):
        return False
    return any(
        interiors_overlap(piece, other, area_scale=area_scale) for piece in swept_pieces(points, v)
    )


def boxes_overlap(a: Sequence[float], b: Sequence[float]) -> bool:
    """Whether two ``(minx, miny, maxx, maxy)`` boxes share interior points (a cheap pre-filter)."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def first_contact(points: Sequence[Point], v: Point, other: Polygon, *, area_scale: float) -> float:
    """The fraction ``s`` of ``v`` at which the sweep starts to overlap ``other`` (bisection).

    Only meaningful when :func:`sweep_hits` is true; the swept set grows with ``s``, so the
    predicate is monotone and bisection converges to the first overlap.
    """
    lo, hi = 0.0, 1.0
    for _ in range(30):
        mid = (lo + hi) / 2
        if sweep_hits(points, (v[0] * mid, v[1] * mid), other, area_scale=area_scale):
            hi = mid
        else:
            lo = mid
    return hi
