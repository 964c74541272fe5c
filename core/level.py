"""Levels: one JSON scene a file (DESIGN §6), validated on load, never half-loaded.

(Skeleton: data types and a minimal loader; full validation lives here too.)
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .environment import Environment, Obstacle
from .errors import InvalidLevelError
from .geometry import Point, as_point

__all__ = ["Scenario", "Level", "parse_level", "load_level", "level_path", "builtin_levels", "LEVELS_DIR"]

LEVELS_DIR = Path(__file__).resolve().parent.parent / "levels"


@dataclass(frozen=True)
class Scenario:
    """A potential obstacle configuration (§IV-C): each moved obstacle follows waypoint offsets."""

    name: str
    probability: float
    moves: Mapping[str, tuple[Point, ...]]


@dataclass(frozen=True)
class Level:
    name: str
    title: str
    description: str
    environment: Environment
    anchors: tuple[Point, ...]
    robot: Point | None = None
    cables: tuple[tuple[Point, ...], ...] = ()
    tasks: tuple[Point, ...] = ()
    limit: float | None = None
    scenarios: tuple[Scenario, ...] = ()
    expect: Mapping[str, Any] = field(default_factory=dict)
    format: int = 1

    def to_dict(self) -> dict[str, Any]:
        env = self.environment
        d: dict[str, Any] = {
            "format": self.format,
            "name": self.name,
            "title": self.title,
            "description": self.description,
            "bounds": [env.width, env.height],
            "obstacles": [
                {"id": o.id, "points": [list(p) for p in o.points], "rep": list(o.rep)}
                for o in env.obstacles
            ],
            "anchors": [list(a) for a in self.anchors],
        }
        if self.robot is not None:
            d["robot"] = list(self.robot)
        if self.cables:
            d["cables"] = [[list(p) for p in c] for c in self.cables]
        if self.tasks:
            d["tasks"] = [list(t) for t in self.tasks]
        if self.limit is not None:
            d["limit"] = self.limit
        if self.scenarios:
            d["scenarios"] = [
                {"name": s.name, "probability": s.probability,
                 "moves": {k: [list(p) for p in v] for k, v in s.moves.items()}}
                for s in self.scenarios
            ]
        if self.expect:
            d["expect"] = dict(self.expect)
        return d


def parse_level(data: Mapping[str, Any], *, source: str = "level") -> Level:
    """Build a :class:`Level` from decoded JSON, or raise :class:`InvalidLevelError`."""
    # Minimal version; the validating version replaces this.
    obstacles = []
    for o in data.get("obstacles", []):
        poly = o["points"]
        rep = o.get("rep")
        if rep is None:
            from shapely.geometry import Polygon
            rp = Polygon(poly).representative_point()
            rep = (rp.x, rp.y)
        obstacles.append(Obstacle.make(o["id"], poly, rep))
    w, h = data["bounds"]
    env = Environment(float(w), float(h), tuple(obstacles))
    return Level(
        name=data.get("name", "level"),
        title=data.get("title", ""),
        description=data.get("description", ""),
        environment=env,
        anchors=tuple(as_point(a) for a in data.get("anchors", [])),
        robot=as_point(data["robot"]) if data.get("robot") is not None else None,
        cables=tuple(tuple(as_point(p) for p in c) for c in data.get("cables", [])),
        tasks=tuple(as_point(t) for t in data.get("tasks", [])),
        limit=float(data["limit"]) if data.get("limit") is not None else None,
        scenarios=tuple(
            Scenario(s["name"], float(s["probability"]),
                     {k: tuple(as_point(p) for p in v) for k, v in s.get("moves", {}).items()})
            for s in data.get("scenarios", [])
        ),
        expect=dict(data.get("expect", {})),
        format=int(data.get("format", 1)),
    )


def level_path(name_or_path: str | Path) -> Path:
    """A file path, or the name of a built-in level in ``levels/`` (with or without ``.json``)."""
    p = Path(name_or_path)
    if p.is_file():
        return p
    for cand in (LEVELS_DIR / p.name, LEVELS_DIR / f"{p.name}.json"):
        if cand.is_file():
            return cand
    raise InvalidLevelError("", f"no level file or built-in level named {str(name_or_path)!r}")


def builtin_levels() -> list[Path]:
    """Paths of the built-in levels, sorted by name."""
    return sorted(LEVELS_DIR.glob("*.json"))


def load_level(name_or_path: str | Path) -> Level:
    """Read, decode and validate a level file (or built-in level name)."""
    path = level_path(name_or_path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise InvalidLevelError("", f"{path.name} is not valid JSON: {exc}") from None
    return parse_level(data, source=path.name)
