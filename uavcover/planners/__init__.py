"""The step planners: one interface (:mod:`.base`), one module per planner, a registry.

- :mod:`.base`: ``Decision``, the ``StepPlanner`` protocol and ``PlannerSpec``;
- :mod:`.rhc`: the paper's receding horizon;
- :mod:`.survey` (settings, reference path, budget, leg assembly) and :mod:`.follower`
  (the tracking follower): what the survey patterns share; :mod:`.lanes` (the boustrophedon's
  layout), :mod:`.boustrophedon`, :mod:`.spiral`;
- :mod:`.registry`: name -> planner, ``make_planner``.

Planners depend only on the core modules (params, coverage, airspace, dubins, energy,
kinematics, objective); the mission loop (:mod:`uavcover.mission`) depends on them.
docs/planners.md shows how to add one.
"""

from .base import Decision, PlannerSpec, StepPlanner
from .registry import get, make_planner, names

__all__ = ["Decision", "PlannerSpec", "StepPlanner", "get", "make_planner", "names"]
