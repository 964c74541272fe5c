"""cablebot's planner: pure, exact and fast (numpy, shapely and scipy only).

Implements Wang & Bhattacharya, "A Topological Approach to Workspace and Motion Planning for a
Cable-controlled Robot in Cluttered Environments": visibility graphs (§II-A), h-/H-signatures
(§II-C), the h-augmented search (§II-D), workspaces (§III, §IV-A, §IV-B), moving obstacles
(§IV-C), paths and cable velocities inside a workspace (§V), statics (§III-A..C) and
multi-task tours (§VI).

>>> from cablebot.core import boundary_from_cables, level_workspaces, load_level
>>> lv = load_level("paper-fig7")
>>> b = boundary_from_cables(lv.environment, lv.anchors, lv.robot, lv.cables)
>>> [str(w) for w in b.words], round(b.length, 2), b.area
(['a', 'a^-1 b^-1 g^-1', 'g b g^-1', 'g'], 982.79, 16200.0)
>>> [w.area for w in level_workspaces(lv)]
[22662.5, 22587.5, 18962.5, 17325.0, 16200.0]
"""

from .bays import Bays, bay_sides, corner_rig, simple_boundaries, simple_workspaces
from .best import BestReport, BestResult, Ranked, SearchBudget, best_workspaces, best_workspaces_in, resident_megabytes
from .boundary import Boundary
from .environment import Environment, Obstacle
from .errors import CablebotError, InvalidLevelError, InvalidWordError, NoPathError
from .freegroup import Word
from .geometry import Point
from .homotopy import homology_vector, homotopy_word
from .level import Level, Scenario, builtin_levels, load_level, parse_level, save_level
from .limits import require_limit, shortest_valid_length
from .motion import CableState, CableTracker, OutsideWorkspaceError, Sample, WorkspaceMotion
from .reconfigure import (
    Expectation,
    best_expectation,
    deform,
    expectations,
    level_expectations,
    max_cable_lengths,
    motion_stages,
)
from .rerig import Rerig, TasksOutsideError
from .revision import revise, revise_literal, revised_word, stage_history, sweep_endpoint
from .search import HomotopyPath, SearchStats, shortest_in_class, shortest_path, successive_classes
from .statics import Statics, classify, tension_distribution
from .tour import TourPlan, plan_tour, tour_search
from .visibility import VisibilityGraph
from .workspace import (
    WorkspaceError,
    boundary_from_cables,
    covering,
    level_workspaces,
    pair_classes,
    valid_boundaries,
)

# isort: split
# The names the sandbox uses (docs/design.md §2: the sandbox imports the planner only from here).
from .boundary import loop_crosses, loop_region, make_boundary, self_tangles
from .bounds import free_area
from .design import (
    OBJECTIVES,
    WALLS,
    DesignProblem,
    Evaluation,
    evaluate,
    evaluate_many,
    wall_parameter,
    wall_point,
    winch_positions,
)
from .design_search import DesignResult, design_search
from .enumeration import Budget, Enumeration, enumerate_workspaces, stream_workspaces
from .enumeration import Progress as EnumerationProgress
from .freegroup import EMPTY
from .geometry import polyline_length
from .homotopy import segment_codes
from .lesson import ACTIONS as LESSON_ACTIONS
from .lesson import Lesson, Step, lesson_progress
from .lesson import Progress as LessonProgress
from .level import fitting_level
from .limits import limit_hint
from .motion import sample_motion
from .perimeter import nearest_perimeter_parameter, perimeter_parameter, perimeter_point, snap_to_boundary
from .realizability import FoldedGraph
from .reconfigure import Configuration
from .rerig import describe_rerig, workspace_rerig
from .revision import Crossing, Stage
from .rig import anchor_ids, check_anchors, rig_graph
from .search import SearchBudgetError, graph_distances
from .tour import DEFAULT_DT, DEFAULT_SPEED

# isort: split
# Mechanics through the wraps (issue 25): wraps, tension limits and loads, the wrench-feasible map.
from .feasible import FeasibleMap, MarginField, wrench_feasible_map
from .statics import CableHold, Holding, hold
from .wraps import MAX_MU, CableWraps, Wrap, cable_wraps, cables_cross
from .wrench import HOLD, MOVE, Limits, capacity_margin, load_force, min_norm_tensions

__all__ = [
    "Bays", "BestReport", "BestResult", "Boundary", "CableState", "CableTracker", "CablebotError", "Environment",
    "Expectation", "HomotopyPath", "InvalidLevelError", "InvalidWordError", "Level", "NoPathError",
    "Obstacle", "OutsideWorkspaceError", "Point", "Ranked", "Rerig", "Sample", "Scenario", "SearchBudget",
    "SearchStats", "Statics", "TasksOutsideError", "TourPlan", "VisibilityGraph", "Word", "WorkspaceError",
    "WorkspaceMotion", "bay_sides", "best_expectation", "best_workspaces", "best_workspaces_in",
    "boundary_from_cables", "builtin_levels", "classify", "corner_rig", "covering", "deform", "expectations",
    "homology_vector", "homotopy_word",
    "level_expectations", "level_workspaces", "load_level", "max_cable_lengths", "motion_stages",
    "pair_classes", "parse_level", "plan_tour", "require_limit", "resident_megabytes", "revise",
    "revise_literal", "revised_word", "save_level", "shortest_in_class", "shortest_path",
    "shortest_valid_length", "simple_boundaries", "simple_workspaces", "stage_history", "successive_classes",
    "sweep_endpoint", "tension_distribution",
    "tour_search", "valid_boundaries",
]
__all__ += [  # the sandbox's names
    "loop_crosses", "loop_region", "make_boundary", "self_tangles", "free_area", "OBJECTIVES", "WALLS",
    "DesignProblem", "DesignResult", "Evaluation", "design_search", "evaluate", "evaluate_many",
    "wall_parameter", "wall_point", "winch_positions", "Budget", "Enumeration",
    "enumerate_workspaces", "stream_workspaces", "EnumerationProgress", "EMPTY", "polyline_length",
    "segment_codes", "Lesson", "Step", "lesson_progress", "LessonProgress", "fitting_level",
    "sample_motion", "FoldedGraph", "Configuration", "Crossing", "Stage", "anchor_ids",
    "check_anchors", "rig_graph", "SearchBudgetError", "graph_distances", "DEFAULT_DT",
    "DEFAULT_SPEED", "nearest_perimeter_parameter", "perimeter_parameter", "perimeter_point",
    "snap_to_boundary", "describe_rerig", "limit_hint", "workspace_rerig", "LESSON_ACTIONS",
]
__all__ += [  # mechanics (issue 25)
    "FeasibleMap", "MarginField", "wrench_feasible_map", "CableHold", "Holding", "hold", "CableWraps", "Wrap",
    "cable_wraps", "cables_cross", "MAX_MU", "HOLD", "MOVE", "Limits", "capacity_margin", "load_force",
    "min_norm_tensions",
]
