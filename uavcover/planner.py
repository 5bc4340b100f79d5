"""Compatibility names: the receding-horizon planner, the airspace and the mission loop.

They live in :mod:`uavcover.planners` (``rhc``, ``registry``, ``base``),
:mod:`uavcover.airspace` and :mod:`uavcover.mission`; this module only re-exports them.
"""

from __future__ import annotations

from .airspace import Airspace, build_no_fly, build_region
from .mission import Executor, KinematicExecutor, run_mission
from .planners.base import Decision
from .planners.registry import make_planner
from .planners.rhc import Planner, RecedingHorizonPlanner

__all__ = [
    "Airspace",
    "Decision",
    "Executor",
    "KinematicExecutor",
    "Planner",
    "RecedingHorizonPlanner",
    "build_no_fly",
    "build_region",
    "make_planner",
    "run_mission",
]
