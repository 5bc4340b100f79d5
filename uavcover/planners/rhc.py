"""The paper's receding-horizon planner (Section 3, Fig. 3), ``planner=rhc``.

Each step k picks the turn rate w for the next tau seconds that minimises J of eq. (7) on
the 3-DOF model; the mission loop applies it to the executor (the same 3-DOF model, or the
6-DOF aircraft) and replans from where the vehicle really is, like python-control's
``compute_mpc``. Its settings are ``params.RhcSettings`` (the top-level keys ``tau``,
``turn_rates``, ``cost``, ``optimizer``, ``exit_reserve``, ...).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize_scalar

from ..airspace import Airspace
from ..coverage import CoverageMap, Window
from ..dubins import to_point_length
from ..energy import PowerModel
from ..kinematics import TurnModel, load_factor
from ..objective import Outcome, area_term, performance_index, priority
from ..params import Pose, Scenario
from .base import Decision, PlannerSpec


class RecedingHorizonPlanner:
    """One receding-horizon step, ``decide(state, ...) -> Decision`` (eqs. 4-15)."""

    def __init__(
        self, scenario: Scenario, coverage: CoverageMap, turn_model: TurnModel | None = None
    ) -> None:
        s = scenario.settings
        r = s.rhc
        self.scenario = scenario
        self.settings = r
        self.turn = turn_model if turn_model is not None else TurnModel(scenario.vehicle.speed_m_s)
        self.coverage = coverage
        self.step_s = r.tau_s
        self.speed = scenario.vehicle.speed_m_s
        self.radius = scenario.sensor.radius_m
        self.tau = r.tau_s
        self.dt = s.dt_s
        self.steps = s.steps_per_tau
        self.exit_xy = scenario.exit_xy
        self.power = PowerModel.build(scenario.vehicle, scenario.battery, s.power_mode, s.power_law)
        self.required_w = float(self.power.power_w(1.0))  # P_required of eq. (13)
        self.cost = performance_index(area_term(r.decision, r.min_new_area_m2, r.flat_cost))
        self.bound = scenario.omega_bound_rad_s
        self.rates = scenario.candidate_rates_rad_s
        self.reach_m = 1.2 * self.speed * self.tau + self.radius
        self.dubins_reserve = r.exit_reserve == "dubins"
        self.turn_m = self.speed / self.bound  # tightest turn the planner may command
        self.airspace = Airspace.build(scenario)

    def reference_xy(self) -> None:
        """No path laid out in advance: the flown path is the plan."""
        return None

    def evaluate(
        self,
        omega: float,
        state: Pose,
        energy_j: float,
        time_s: float,
        window: Window,
        centroid: tuple[float, float] | None,
    ) -> tuple[float, Outcome, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """J of one candidate turn rate, with its outcome and predicted path."""
        x, y, psi, _ = self.turn.propagate(
            state.x_m, state.y_m, state.psi_rad, omega, self.dt, self.steps, state.omega_rad_s
        )
        px = np.concatenate(([state.x_m], x))
        py = np.concatenate(([state.y_m], y))
        new_area = window.new_area(px, py, self.radius)
        end = (float(x[-1]), float(y[-1]))
        d_exit = math.hypot(end[0] - self.exit_xy[0], end[1] - self.exit_xy[1])
        if self.dubins_reserve:
            reach = to_point_length((end[0], end[1], float(psi[-1])), self.exit_xy, self.turn_m)
            t_exit = reach / self.speed
        else:
            t_exit = d_exit / self.speed
        if self.scenario.settings.constraint == "energy":
            step_energy = float(self.power.power_w(load_factor(omega, self.speed))) * self.tau
            remaining, reserve = energy_j - step_energy, self.required_w * t_exit
        else:
            remaining, reserve = self.scenario.settings.duration_s - (time_s + self.tau), t_exit
        outside = 0.0 if self.coverage.contains(*end) else self.coverage.distance_outside(*end)
        no_fly = self.airspace.violation_m(px, py)
        outcome = Outcome(new_area, end, remaining, reserve, d_exit, outside, no_fly)
        return self.cost(outcome, centroid), outcome, (x, y, psi)

    def decide(self, state: Pose, energy_j: float, time_s: float) -> Decision:
        """Pick w for the next tau: best of the discrete set, or minimised over the range."""
        window = self.coverage.window(state.x_m, state.y_m, self.reach_m)
        return self.decide_in(state, energy_j, time_s, window, self.coverage.uncovered_centroid())

    def decide_in(
        self,
        state: Pose,
        energy_j: float,
        time_s: float,
        window: Window,
        centroid: tuple[float, float] | None,
    ) -> Decision:
        """``decide`` with the local uncovered area and the centroid given."""
        memo: dict[float, tuple] = {}

        def j(w: float) -> float:
            w = float(w)
            if w not in memo:
                memo[w] = self.evaluate(w, state, energy_j, time_s, window, centroid)
            return memo[w][0]

        if self.rates is not None:
            best = min(self.rates, key=j)  # ties go to the first in the set's order
        else:
            best = self._minimise(j)
        cost, outcome, (x, y, psi) = memo[float(best)]
        s = priority(outcome.remaining, outcome.reserve)  # S of eqs. (9)-(10), boundary aside
        return Decision(float(best), cost, s, len(memo), outcome, x, y, psi, homing=s == 0.0)

    def _minimise(self, j) -> float:
        r = self.settings
        b = self.bound
        opts = {"xatol": r.xatol_rad_s}
        if r.optimizer == "fminbnd":
            return float(minimize_scalar(j, bounds=(-b, b), method="bounded", options=opts).x)
        grid = np.linspace(-b, b, r.grid_points)
        costs = [j(w) for w in grid]
        i = int(np.argmin(costs))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        refined = float(minimize_scalar(j, bounds=(lo, hi), method="bounded", options=opts).x)
        return refined if j(refined) <= costs[i] else float(grid[i])


Planner = RecedingHorizonPlanner
"""The name the mission loop and the tests have always used."""


def _label(summary: dict) -> str:
    return f"rhc, tau = {summary['tau_s']:g} s, {summary['turn_rates']}, {summary['cost']}"


PLANNER = PlannerSpec("rhc", RecedingHorizonPlanner, label=_label)


__all__ = ["Planner", "RecedingHorizonPlanner"]
