"""The L1 path follower every survey pattern flies with (Park, Deyst & How 2004).

A ``SurveyPlanner`` builds its reference path once (``survey.PatternBuilder`` over the legs
of its pattern, ``legs``), then each step steers towards a point ``lookahead_m`` ahead on
it; near the end of its last leg, with budget to spare, it plans more of the unflown legs
from where it is with the energy it really has.
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry.base import BaseGeometry

from ..airspace import build_no_fly
from ..coverage import CoverageMap
from ..kinematics import TurnModel
from ..objective import Outcome
from ..params import Pose, Scenario
from .base import Decision
from .survey import SAMPLE_M, PatternBuilder, SurveySettings, allowed_area


class SurveyPlanner:
    """Follows a survey pattern's reference path with L1 guidance; a pattern is a subclass
    that lays out the legs (``legs``)."""

    def __init__(
        self, scenario: Scenario, coverage: CoverageMap, turn_model: TurnModel | None = None
    ) -> None:
        self.turn = turn_model if turn_model is not None else TurnModel(scenario.vehicle.speed_m_s)
        s = scenario.settings
        own: SurveySettings = s.options  # checked by registry.make_planner
        self.settings = own
        self.scenario = scenario
        self.coverage = coverage
        self.step_s = own.guidance_s
        self.dt = s.dt_s
        self.speed = scenario.vehicle.speed_m_s
        self.bound = scenario.omega_bound_rad_s
        no_fly = build_no_fly(scenario)
        builder = PatternBuilder(scenario, coverage.region, no_fly, own.energy_margin)
        area = allowed_area(coverage.region, no_fly, builder.radius_m)
        legs = self.legs(area, builder)
        self.builder = builder
        self.path, self.unused = builder.assemble(legs)
        self._flown: list[np.ndarray] = []  # reference paths already left behind
        self.lookahead_m = 1.5 * builder.radius_m
        self._s = self.path.s
        self._i = 0

    def legs(self, area: BaseGeometry, builder: PatternBuilder) -> list:
        """The pattern's candidate legs in ``area`` (where legs may lie): (x, y, key) each,
        joined in the order of their keys (``PatternBuilder.assemble``)."""
        raise NotImplementedError

    def reference_xy(self) -> np.ndarray:
        """The whole survey path, extensions included [m]."""
        return np.vstack([*self._flown, np.column_stack([self.path.x, self.path.y])])

    def _extend(self, state: Pose, energy_j: float, time_s: float) -> bool:
        """Near the end of the last leg, with budget to spare (the follower flies a little
        shorter than planned), plan more of the unflown legs from here; True if it added any."""
        if not self.unused:
            return False
        b = self.builder.budget
        spent = (self.scenario.battery.usable_energy_j - energy_j) if b.energy else time_s
        legs = []
        ahead = int(self.lookahead_m / SAMPLE_M)
        for lx, ly, key in self.unused:  # a leg the vehicle is on resumes just ahead of it
            d = np.hypot(lx - state.x_m, ly - state.y_m)
            i = int(np.argmin(d))
            if d[i] < 10.0:
                lx, ly = lx[i + ahead :], ly[i + ahead :]
            if len(lx) >= 2:
                legs.append((lx, ly, key))
        path, unused = self.builder.assemble(legs, (state.x_m, state.y_m, state.psi_rad), spent)
        if path.legs == 0:
            self.unused = []
            return False
        self._flown.append(
            np.column_stack([self.path.x[: self._i + 1], self.path.y[: self._i + 1]])
        )
        self.path, self.unused, self._s, self._i = path, unused, path.s, 0
        return True

    def decide(self, state: Pose, energy_j: float, time_s: float) -> Decision:
        """The L1 guidance command towards a point ``lookahead_m`` ahead on the path."""
        to_exit_leg = self._s[max(self.path.exit_start - 1, 0)] - self._s[self._i]
        if to_exit_leg <= 2 * self.lookahead_m:  # still on the last leg, heading along it
            self._extend(state, energy_j, time_s)
        p = self.path
        window = int(4 * self.speed * self.step_s / SAMPLE_M) + 10
        j = slice(self._i, min(len(p.x), self._i + window))
        d = np.hypot(p.x[j] - state.x_m, p.y[j] - state.y_m)
        self._i = self._i + int(np.argmin(d))
        target_s = self._s[self._i] + self.lookahead_m
        k = int(np.searchsorted(self._s, target_s))
        if k >= len(p.x):
            tx, ty = self.scenario.exit_xy
        else:
            tx, ty = p.x[k], p.y[k]
        eta = math.atan2(ty - state.y_m, tx - state.x_m) - state.psi_rad
        eta = math.atan2(math.sin(eta), math.cos(eta))
        dist = max(math.hypot(tx - state.x_m, ty - state.y_m), 1e-6)
        omega = float(
            np.clip(2 * self.speed * math.sin(eta) / max(dist, 1.0), -self.bound, self.bound)
        )
        homing = self._i >= p.exit_start
        steps = int(round(self.step_s / self.dt))
        x, y, psi, _ = self.turn.propagate(
            state.x_m, state.y_m, state.psi_rad, omega, self.dt, steps, state.omega_rad_s
        )
        ex, ey = self.scenario.exit_xy
        d_exit = math.hypot(x[-1] - ex, y[-1] - ey)
        outcome = Outcome(0.0, (float(x[-1]), float(y[-1])), energy_j, 0.0, d_exit, 0.0)
        return Decision(omega, 0.0, 0.0 if homing else 1.0, 1, outcome, x, y, psi, homing=homing)


__all__ = ["SurveyPlanner"]
