"""The path follower every survey pattern flies with: the path's own turn rate fed forward,
plus a correction of the cross-track and heading errors (``SurveyPlanner._track``).

A ``SurveyPlanner`` builds its reference path once (``plan``: by default
``survey.PatternBuilder.assemble`` over the legs of its pattern, ``legs``), then each step
commands the turn rate that tracks it; near the end of its last leg, with budget to spare,
it plans more of the unflown legs from where it is with the energy it really has.
"""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry.base import BaseGeometry

from ..airspace import Airspace
from ..coverage import CoverageMap
from ..kinematics import TurnModel
from ..objective import Outcome
from ..params import G_M_S2, ParameterError, Pose, Scenario
from ..wind import air_turn_rate
from .base import Decision
from .survey import (
    HOLE_FILL_FRACTION,
    SAMPLE_M,
    PatternBuilder,
    RefPath,
    SurveySettings,
    allowed_area,
)

TRACK_OMEGA_N = 0.25
"""Natural frequency of the follower's error dynamics [rad/s]: slow against the 0.5 s
guidance step (the command is held over it) and fast against a lane (about 50 s long)."""

TRACK_ZETA = 0.8
"""Damping ratio of the follower's error dynamics [-]."""


def steer(
    path: RefPath,
    i: int,
    state: Pose,
    exit_xy: tuple[float, float],
    turn: TurnModel,
    speed_m_s: float,
    bound_rad_s: float,
    step_s: float,
) -> tuple[int, float]:
    """The follower's command from ``state`` along ``path``: the path's sample nearest the
    vehicle (searched a few steps on from sample ``i``, so the path is never flown backwards)
    and the turn rate that tracks it (``track_rate``), or past the path's end the rate that
    turns straight for the exit; clipped to the bound [rad/s]."""
    speed = speed_m_s
    window = int(4 * speed * step_s / SAMPLE_M) + 10
    j = slice(i, min(len(path.x), i + window))
    d = np.hypot(path.x[j] - state.x_m, path.y[j] - state.y_m)
    i = i + int(np.argmin(d))
    if i >= len(path.x) - 2:  # past the end of the path: straight for the exit
        tx, ty = exit_xy
        eta = math.atan2(ty - state.y_m, tx - state.x_m) - state.psi_rad
        eta = math.atan2(math.sin(eta), math.cos(eta))
        dist = max(math.hypot(tx - state.x_m, ty - state.y_m), 1.0)
        omega = 2 * speed * math.sin(eta) / dist
    else:
        omega = track_rate(path, i, state, turn, speed, bound_rad_s, step_s)
    return i, float(np.clip(omega, -bound_rad_s, bound_rad_s))


def track_rate(
    path: RefPath,
    i: int,
    state: Pose,
    turn: TurnModel,
    speed_m_s: float,
    bound_rad_s: float,
    step_s: float,
) -> float:
    """The path's own turn rate over the next step plus a correction of the cross-track
    and heading errors: e_y' = v sin e_psi, e_psi' = w - w_path closed with natural
    frequency ``TRACK_OMEGA_N`` and damping ``TRACK_ZETA`` [rad/s]."""
    p, speed = path, speed_m_s
    # the rate the path turns at over the step the command is held, led by half the
    # time the turn model takes to roll into a turn at the bound
    bank = math.atan(bound_rad_s * speed / G_M_S2)
    lead = int(0.5 * turn.roll_time_s(0.0, bank) * speed / SAMPLE_M)
    n = max(2, int(speed * step_s / SAMPLE_M))
    ahead = slice(min(i + lead, len(p.x) - 1), min(len(p.x), i + lead + n))
    w_path = float(np.mean(p.omega[ahead]))
    k = min(i, len(p.x) - 2)
    hx, hy = p.x[k + 1] - p.x[k], p.y[k + 1] - p.y[k]
    h = math.atan2(hy, hx)
    if turn.wind_ne_m_s != (0.0, 0.0):  # the air turn rate that follows the ground curve
        w_path = air_turn_rate(w_path / speed, speed, turn.wind_ne_m_s, h)
    e_y = -(state.x_m - p.x[k]) * math.sin(h) + (state.y_m - p.y[k]) * math.cos(h)
    e_psi = math.atan2(math.sin(state.psi_rad - h), math.cos(state.psi_rad - h))
    wn, zeta = TRACK_OMEGA_N, TRACK_ZETA
    return w_path - 2 * zeta * wn * e_psi - wn**2 / speed * e_y


LOOKAHEAD_TURN_RADII = 1.5
"""How far ahead on the path, in turn radii at the rate bound, the follower looks when it
decides when to leave the last leg for the next re-plan; ``planner.guidance_s`` may hold a
command at most as long as flying that far takes."""

TRIM_CHECK_FRACTION = 0.3
"""``SurveyPlanner._trim_to_budget`` checks the rest of the path against the budget once the
rest costs less than this fraction of it (by then the overhead estimate has settled)."""
BUDGET_CHECK_AFTER = 0.1
"""``SurveyPlanner._overhead`` judges the executor's overhead over the plan's prices once
this fraction of the plan's budget is flown (before, one turn more or less would swing it)."""


class SurveyPlanner:
    """Follows a survey pattern's reference path; a pattern is a subclass
    that lays out the legs (``legs``)."""

    TURN_ROOM = True
    """Whether legs end a turn radius (besides the margin) off the zones: lanes turn at
    their ends; rings, rounded to the turn radius, need no more than the margin."""

    FILL_FRACTION = HOLE_FILL_FRACTION
    """The region's holes smaller than this fraction of it are flown over (``allowed_area``)."""

    def __init__(
        self, scenario: Scenario, coverage: CoverageMap, turn_model: TurnModel | None = None
    ) -> None:
        self.turn = turn_model if turn_model is not None else TurnModel(scenario.vehicle.speed_m_s)
        if scenario.planning_wind_ne_m_s != (0.0, 0.0):  # predicted through the drifting air
            self.turn = self.turn.in_wind(scenario.planning_wind_ne_m_s)
        s = scenario.settings
        own: SurveySettings = s.options  # checked by registry.make_planner
        self.settings = own
        self.scenario = scenario
        self.coverage = coverage
        self.step_s = own.guidance_s
        self.dt = s.dt_s
        self.speed = scenario.vehicle.speed_m_s
        self.bound = scenario.omega_bound_rad_s
        airspace = Airspace.build(scenario)
        builder = PatternBuilder(
            scenario, coverage.region, airspace, coverage.footprint, own.energy_margin, own.remnants
        )
        self.lookahead_m = LOOKAHEAD_TURN_RADII * builder.radius_m
        longest = self.lookahead_m / self.speed
        if self.step_s > longest:  # a command held longer flies past the point it aims at
            raise ParameterError(
                f"planner.guidance_s={self.step_s:g}: longer than the {longest:.1f} s the "
                f"aircraft takes to fly the follower's look-ahead ({self.lookahead_m:.0f} m, "
                f"{LOOKAHEAD_TURN_RADII:g} turn radii at the rate bound); allowed: (0, "
                f"{longest:.1f}] [s]"
            )
        turn_room = builder.radius_m if self.TURN_ROOM else 0.0
        area = allowed_area(coverage.region, airspace, turn_room, self.FILL_FRACTION)
        if area.is_empty:
            raise ParameterError(
                f"region: no part of it lies {airspace.margin_m + builder.radius_m:.0f} m "
                "(mission.no_fly_margin_m plus a turn radius) off the no-fly zones, so no "
                "survey leg fits; allowed: a region with room between its zones"
            )
        self.builder = builder
        self.path, self.unused = self.plan(area, builder)
        self._flown: list[np.ndarray] = []  # reference paths already left behind
        self._remnants_checked = False  # the end-of-pattern remnant visits were priced
        self._planned_behind = 0.0  # what the reference paths left behind cost as planned
        self._trimmed = False  # the rest was trimmed to the measured overhead, once
        # in a wind (wind-aware) the overhead keeps moving with the gusts: trim again as
        # often as the rest stops fitting
        self._retrims = scenario.plans_in_wind
        self._s = self.path.s
        self._i = 0
        self._price()

    def plan(self, area: BaseGeometry, builder: PatternBuilder):
        """The reference path and the legs left for later (``PatternBuilder.assemble`` over
        the pattern's ``legs``)."""
        return builder.assemble(self.legs(area, builder))

    def legs(self, area: BaseGeometry, builder: PatternBuilder) -> list:
        """The pattern's candidate legs in ``area`` (where legs may lie): (x, y, key) each,
        joined in the order of their keys (``PatternBuilder.assemble``)."""
        raise NotImplementedError

    def reference_xy(self) -> np.ndarray:
        """The whole survey path, extensions included [m]."""
        return np.vstack([*self._flown, np.column_stack([self.path.x, self.path.y])])

    def _extend(self, state: Pose, energy_j: float, time_s: float) -> bool:
        """Near the end of the last leg, with budget to spare (the follower flies a little
        shorter than planned), plan more of the unflown legs from here, or once every leg
        is flown the remnant visits the budget left pays for (``planner.remnants``); True
        if it added any."""
        b = self.builder.budget
        spent = (self.scenario.battery.usable_energy_j - energy_j) if b.energy else time_s
        if not self.unused:
            return self._visit_remnants(state, spent)
        legs = []
        ahead = int(self.lookahead_m / SAMPLE_M)
        for lx, ly, key in self.unused:  # a leg the vehicle is on resumes just ahead of it
            d = np.hypot(lx - state.x_m, ly - state.y_m)
            i = int(np.argmin(d))
            if d[i] < 10.0:
                lx, ly = lx[i + ahead :], ly[i + ahead :]
            if len(lx) >= 2:
                legs.append((lx, ly, key))
        pose = (state.x_m, state.y_m, state.psi_rad)
        with b.flown_to(spent, self._overhead(spent)):  # the rest costs what the flight has shown
            path, unused = self.builder.assemble(legs, pose, spent, self.coverage.uncovered)
        if path.legs == 0:
            self.unused = []
            return False
        self._adopt(path, unused)
        return True

    def _visit_remnants(self, state: Pose, spent: float) -> bool:
        """Once, when the pattern is flown: the remnant visits what is left of the budget
        pays for (``PatternBuilder.visit_remnants``, the last re-plan, ``last``), then home.

        This is checked a little before the current leg ends, so the visits are planned
        both from here and from where the leg ends (its rest flown first), and the path
        whose plan sees the most of what is uncovered is flown (the current one if
        neither sees more): visits from here leave the leg's rest unflown, visits from its
        end may find a worse start for the greedy choice of visits."""
        if not self.builder.remnants or self._remnants_checked:
            return False
        self._remnants_checked = True
        p, i, end = self.path, self._i, self.path.exit_start
        rest = [(p.x[i:end], p.y[i:end], p.psi[i:end], p.omega[i:end])] if end - i >= 2 else []
        here = (state.x_m, state.y_m, state.psi_rad)
        starts = [([], here)]
        if rest:
            starts.append((rest, (float(p.x[end - 1]), float(p.y[end - 1]), float(p.psi[end - 1]))))
        uncovered = self.coverage.uncovered
        sweep = self.coverage.footprint.sweep

        def seen(parts: list[tuple]) -> float:
            if not parts:
                return 0.0
            body = [np.concatenate([q[k] for q in parts]) for k in range(3)]
            return float(sweep(*body).intersection(uncovered).area)

        best, best_seen = None, seen(rest)  # the current path: its rest, then home
        b = self.builder.budget
        for before, pose in starts:
            with b.flown_to(spent, self._overhead(spent)):  # in a wind no part visit: the
                parts, pose = self.builder.visit_remnants(  # overhead so far misprices it
                    list(before), pose, spent, uncovered, last=not b.in_wind
                )
            if len(parts) > len(before) and seen(parts) > best_seen:
                best, best_seen = (parts, pose), seen(parts)
        if best is None:
            return False
        self._adopt(self.builder.finish(best[0], best[1], 0, remnants=False), [])
        return True

    def _planned_cost(self, start: int, end: int | None = None) -> float:
        """What samples ``start`` to ``end`` (default: the last) of the reference path cost
        as the plan prices them [J or s] (``_priced``: the path's cumulative cost)."""
        return float(self._priced[-1 if end is None else end] - self._priced[start])

    def _price(self) -> None:
        """The reference path's cumulative cost at each sample, as the plan prices it: once
        per path, so the checks each step are lookups."""
        p = self.path
        self._priced = np.concatenate(
            ([0.0], np.cumsum(self.builder.budget.segment_costs(p.x, p.y, p.omega)))
        )

    def _overhead(self, spent: float) -> float:
        """What the flight has cost over the plan's prices so far, flown / planned (>= 1; 1
        until ``BUDGET_CHECK_AFTER`` of the budget is flown): the executor (the 6-DOF's
        roll-ins and corrections) spends more than the plan's turn-rate model says."""
        b = self.builder.budget
        planned = self._planned_behind + self._planned_cost(0, self._i)
        if planned < BUDGET_CHECK_AFTER * b.limit:
            return 1.0
        return max(1.0, spent / planned)

    def _trim_to_budget(self, state: Pose, spent: float) -> None:
        """Over the last ``TRIM_CHECK_FRACTION`` of the budget, where the overhead the flight
        has shown over the plan's prices (``_overhead``) has settled: if the rest of the path
        at that overhead costs more than the mission has left, fly the most of it that still
        leaves the way home, priced at that overhead (``PatternBuilder.fits``), then home
        from there. The plan's margin (``planner.energy_margin``) is a guess at the
        overhead; this is the measured one."""
        b = self.builder.budget
        i, end = self._i, self.path.exit_start
        if (self._trimmed and not self._retrims) or i + 1 >= end:
            return
        rest = self._planned_cost(i)
        if rest > TRIM_CHECK_FRACTION * b.total:
            return
        overhead = self._overhead(spent)
        if rest * overhead <= b.total - spent:
            return
        self._trimmed = True
        p = self.path
        piece = (p.x[i:end], p.y[i:end], p.psi[i:end], p.omega[i:end])
        with b.flown_to(spent, overhead):
            keep = self.builder.fits(spent, *piece, len(piece[0]))
            keep = keep or 1
            pose = (float(piece[0][keep - 1]), float(piece[1][keep - 1]), float(piece[2][keep - 1]))
            path = self.builder.finish(
                [tuple(a[:keep] for a in piece)], pose, p.legs, remnants=False
            )
        # what the trim leaves unflown stays a leg for the final re-plan, first in line: if
        # the rest of the flight costs less than the overhead so far says, it resumes it
        first = min((key for _, _, key in self.unused), default=0) - 1
        cut = [(piece[0][keep - 1 :], piece[1][keep - 1 :], first)] if keep < len(piece[0]) else []
        self._adopt(path, cut + list(self.unused))

    def _adopt(self, path, unused: list) -> None:
        """Fly ``path`` from here on, keeping what was flown of the current one."""
        self._planned_behind += self._planned_cost(0, self._i)
        self._flown.append(
            np.column_stack([self.path.x[: self._i + 1], self.path.y[: self._i + 1]])
        )
        self.path, self.unused, self._s, self._i = path, unused, path.s, 0
        self._price()

    def decide(self, state: Pose, energy_j: float, time_s: float) -> Decision:
        """The tracking command along the reference path (``steer``)."""
        to_exit_leg = self._s[max(self.path.exit_start - 1, 0)] - self._s[self._i]
        if to_exit_leg <= 2 * self.lookahead_m:  # still on the last leg, heading along it
            self._extend(state, energy_j, time_s)
        b = self.builder.budget
        self._trim_to_budget(state, b.total - energy_j if b.energy else time_s)
        p = self.path
        ex_xy = self.scenario.exit_xy
        self._i, omega = steer(
            p, self._i, state, ex_xy, self.turn, self.speed, self.bound, self.step_s
        )
        # homing (the mission ends within the capture radius of the exit) on the leg home,
        # or once less than the capture radius of the pattern is left before it: a path that
        # ends at the exit is then not flown past it by a vehicle the wind carries wide
        end = min(p.exit_start, len(self._s) - 1)
        homing = self._i >= p.exit_start or (
            self._s[end] - self._s[self._i] <= self.scenario.capture_radius_m
        )
        steps = int(round(self.step_s / self.dt))
        x, y, psi, _ = self.turn.propagate(
            state.x_m, state.y_m, state.psi_rad, omega, self.dt, steps, state.omega_rad_s
        )
        ex, ey = self.scenario.exit_xy
        d_exit = math.hypot(x[-1] - ex, y[-1] - ey)
        outcome = Outcome(0.0, (float(x[-1]), float(y[-1])), energy_j, 0.0, d_exit, 0.0)
        return Decision(omega, 0.0, 0.0 if homing else 1.0, 1, outcome, x, y, psi, homing=homing)


__all__ = ["SurveyPlanner", "steer", "track_rate"]
