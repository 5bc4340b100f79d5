"""The step-planner interface: what a planner is given each step and what it returns.

The mission loop (:mod:`uavcover.mission`) asks a planner for a ``Decision`` every
``step_s`` seconds from where the vehicle really is, flies its command for one step on the
executor, and ends the mission once a decision has said it is homing and the vehicle is
within the capture radius of the exit. Nothing else of a planner is used.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..coverage import CoverageMap
from ..kinematics import TurnModel
from ..objective import Outcome
from ..params import Pose, Scenario


@dataclass(frozen=True)
class Decision:
    """The outcome of one planning step: the turn rate to fly and what the 3-DOF predicts.

    Attributes
    ----------
    omega_rad_s : the commanded turn rate for the next ``step_s`` [rad/s].
    cost : the planner's cost of the command (J of eq. (7) for rhc; 0 for a survey) [-].
    priority : S of eqs. (9)-(10) (1 while surveying, 0 homing for a survey) [-].
    evaluations : candidate commands evaluated to choose it [-].
    outcome : the predicted outcome of the step (``objective.Outcome``).
    plan_x_m, plan_y_m, plan_psi_rad : the reference the planner predicts for the step,
        sampled at t = dt, ..., step_s (the executor tracks it; trajectory.csv keeps it).
    homing : the planner has turned home: the mission ends within the capture radius of
        the exit from this step on.
    """

    omega_rad_s: float
    cost: float
    priority: float
    evaluations: int
    outcome: Outcome
    plan_x_m: np.ndarray
    plan_y_m: np.ndarray
    plan_psi_rad: np.ndarray
    homing: bool = False


class StepPlanner(Protocol):
    """A step planner, built by ``registry.make_planner(scenario, coverage, turn_model)``.

    ``decide`` is called once a step with the vehicle's state (its ``Pose``, turn rate
    included), the battery energy left [J] and the mission time [s]; it may read the shared
    ``CoverageMap`` it was built with (the mission loop updates it after each step).
    """

    step_s: float
    """How long each decision's command is flown [s]."""

    def decide(self, state: Pose, energy_j: float, time_s: float) -> Decision: ...

    def reference_xy(self) -> np.ndarray | None:
        """The path the planner laid out in advance, (n, 2) [m], for the exports and plots
        (mission.plan's waypoints); None for a planner that has none (the flown path is
        exported then)."""
        ...


def _name_only(summary: dict) -> str:
    return str(summary["planner"])


@dataclass(frozen=True)
class PlannerSpec:
    """One entry of the registry: a module of this package that defines ``PLANNER =
    PlannerSpec(...)`` is the planner ``planner=<name>`` (with ``conf/planner/<name>.yaml``).

    Attributes
    ----------
    name : the ``planner=`` option.
    build : ``build(scenario, coverage, turn_model) -> StepPlanner``; ``turn_model`` is the
        executor's (the planner predicts with it), None for the plain 3-DOF.
    settings : the planner's own settings, a frozen dataclass whose defaults are the
        defaults, with ``from_conf(node: dict)`` building it from the ``planner`` group's
        keys (``ParameterError`` on bad values) and ``STEP_KEY`` / ``step_s`` for the step
        (``params.StepSettings``); None for a planner with none (it steps every tau).
    label : the planner's part of the mission plot's title, from the summary.
    unread : keys of ``settings`` the planner does not read (a pattern that shares its
        settings with another); with no ``settings``, every key of the ``planner`` group
        but ``kind`` and ``wind_aware`` is unread. The command warns of one set away from
        its default (``config.unread_planner_keys``).
    """

    name: str
    build: Callable[[Scenario, CoverageMap, TurnModel | None], StepPlanner]
    settings: Any = None
    label: Callable[[dict], str] = _name_only
    unread: tuple[str, ...] = ()


__all__ = ["Decision", "PlannerSpec", "StepPlanner"]
