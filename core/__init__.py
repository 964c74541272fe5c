"""cablebot's planner: pure, exact and fast (numpy + shapely only).

Implements Wang & Bhattacharya, "A Topological Approach to Workspace and Motion Planning for a
Cable-controlled Robot in Cluttered Environments": visibility graphs (§II-A), h-/H-signatures
(§II-C), the h-augmented search (§II-D), workspaces (§III, §IV), moving obstacles (§IV-C),
paths and cable velocities inside a workspace (§V) and multi-task tours (§VI).
"""

from .environment import Environment, Obstacle
from .errors import CablebotError, InvalidLevelError, InvalidWordError, NoPathError
from .freegroup import Word
from .geometry import Point
from .homotopy import homology_vector, homotopy_word
from .level import Level, Scenario, load_level, parse_level, save_level
from .search import HomotopyPath, SearchStats, shortest_in_class, shortest_path, successive_classes
from .visibility import VisibilityGraph

__all__ = [
    "CablebotError", "Environment", "HomotopyPath", "InvalidLevelError", "InvalidWordError",
    "Level", "NoPathError", "Obstacle", "Point", "Scenario", "SearchStats", "VisibilityGraph",
    "Word", "homology_vector", "homotopy_word", "load_level", "parse_level",
    "save_level", "shortest_in_class", "shortest_path", "successive_classes",
]
