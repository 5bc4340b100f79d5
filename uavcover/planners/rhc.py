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
import shapely
from scipy.optimize import minimize_scalar

from .. import dubins
from ..airspace import Airspace
from ..coverage import CoverageMap, Window
from ..energy import PowerModel
from ..kinematics import TurnModel, bank_angle, load_factor
from ..objective import Outcome, area_term, performance_index, priority
from ..params import HOMING_GUIDANCE_S, Pose, Scenario
from ..wind import ground_speed, ground_turn_radius_m
from .base import Decision, PlannerSpec
from .follower import steer
from .homeward import WayHome, round_corners, way_home
from .survey import (
    REMNANT_MIN_FRACTION,
    SAMPLE_M,
    PatternBuilder,
    RefPath,
    headings,
    polyline_omega,
)

NO_FLY_TOUCH_M = 1e-3
"""Intrusion counted for a path that touches the keep-out without running inside it (its
length inside is 0) [m]: such a candidate is infeasible all the same."""


HOMING_SLACK_STEPS = 1
"""Steps of flight at the rate bound's power (or time) the heading-aware exit reserve
(``exit_reserve=dubins``) keeps beyond the way home it prices (the paper's straight one
keeps none): what the follower's tracking of the path home (``lay_out_home``) and the
6-DOF's roll into and out of the route's rounded corners add, which the reserve does not
price."""


HOME_FIRST_LEGS = 12
"""First legs (the shortest routes' in sight) ``lay_out_home`` tries for a way home that keeps
out of the keep-out when the one the reserve priced does not."""

END_GAME_STEPS = 8
"""With ``exit_reserve=dubins`` in calm air, once a step would leave less than this many
steps at the rate bound beyond the reserve, the rest of the budget is planned at once: the
survey planners' remnant visits from here, then their leg home (``spend_spare``). One step
out and the turn back cost 3-4 steps, so one step's horizon sees no use for what is spare
and flies it home unspent: 5.9 % of the budget (4.7 kJ) at 95.2 % covered on
de_oilseed_strip, its last ten steps nearly straight to the exit from 802 m. Measured on
the field benchmark (6-DOF) at 2, 4 and 8 steps: the most battery left by a run under 99 %
covered 7.5, 4.7 and 2.9 %, the mean coverage 75.7, 75.5 and 75.9 % (73.9 % without);
8 is chosen for the battery it leaves."""

ZONE_WEIGHT = 1.0e6
"""What a metre of a candidate's step inside a no-fly zone itself weighs, against
``MARGIN_WEIGHT`` for a metre of it inside the keep-out and 1 for a metre of its end's
escape circle there (the circle checks the next step; it is not flown). Where every
candidate breaks the keep-out, candidates are ranked by what the step flies in the zones,
then by what it flies in the margin, then by the circle: each weight is more than the
lesser terms can add up to (a step and a drifting circle are at most a few hundred
metres). Ranked by length in the keep-out alone, in a wind whose escape circles all drift
into a power-line corridor's margin, the step that ran into the margin beat the ones that
turned away, and the next crossed the corridor (60 m in the keep-out, 30 m in the zone,
its end's circles clear): 57 of the 768 rhc runs of the wind sweep crossed it."""

MARGIN_WEIGHT = 1.0e3
"""What a metre of a candidate's step inside the keep-out weighs (``ZONE_WEIGHT``)."""

GUST_SIGMAS = 2.0
"""Standard deviations of the lateral gust's displacement over one step that rhc's keep-out
adds to the margin in turbulence (``gust_allowance_m``; the displacement is about sigma_v
tau while tau is short against the gust's time scale L_v / V, 15-20 s at the default
altitude): 12 m in light, 24 m in moderate turbulence at tau = 6 s. rhc flies each step
open-loop on its prediction in the mean wind, and with the margin alone moderate gusts
carried it 20 m off a step and into de_wheat_pylons' corridor; with it, none of the 25
wind-aware rhc runs of the wind sweep that entered the corridor did."""

OVERHEAD_AFTER = 0.1
"""In a wind, rhc scales its reserve by the measured overhead once this fraction of the
battery is drawn (the surveys' ``follower.BUDGET_CHECK_AFTER``, for the same reason)."""


def gust_allowance_m(scenario: Scenario, tau_s: float) -> float:
    """What rhc's keep-out adds to ``mission.no_fly_margin_m`` in turbulence [m]:
    ``GUST_SIGMAS`` times the lateral gust's RMS (``dryden.low_altitude_sigmas``) over one
    step, how far the air mass may carry the vehicle off the step it predicted in the mean
    wind before the next decision; 0 without turbulence, and for a planner that plans as
    in calm air (``planner.wind_aware=false``)."""
    w = scenario.wind
    if w.kind != "dryden" or not scenario.plans_in_wind:
        return 0.0
    from ..dryden import low_altitude_sigmas

    _, sigma_v, _ = low_altitude_sigmas(w.altitude_m, w.intensity)
    return GUST_SIGMAS * sigma_v * tau_s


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
        self.wind = scenario.planning_wind_ne_m_s  # (0, 0) in calm air or when unaware
        self.wind_m_s = math.hypot(*self.wind)
        if self.wind_m_s > 0.0:  # candidates predicted through the drifting air mass
            self.turn = self.turn.in_wind(self.wind)
        self.coverage = coverage
        self.step_s = r.tau_s
        self.speed = scenario.vehicle.speed_m_s
        self.footprint = coverage.footprint  # the mission's, built once
        self.radius = self.footprint.reach_m  # the farthest a candidate's footprint sees
        self.tau = r.tau_s
        self.dt = s.dt_s
        self.steps = s.steps_per_tau
        self.exit_xy = scenario.exit_xy
        self.power = PowerModel.build(scenario.vehicle, scenario.battery, s.power_mode, s.power_law)
        self.required_w = float(self.power.power_w(1.0))  # P_required of eq. (13)
        self.cost = performance_index(area_term(r.decision, r.min_new_area_m2, r.flat_cost))
        self.reads_centroid = bool(r.decision)
        """Whether the cost reads the uncovered area's centroid (eq. (8) with the decision
        term); without it the centroid is not computed (a tenth of a decision's own work)."""
        self.bound = scenario.omega_bound_rad_s
        self.rates = scenario.candidate_rates_rad_s
        self.reach_m = 1.2 * (self.speed + self.wind_m_s) * self.tau + self.radius
        self.dubins_reserve = r.exit_reserve == "dubins"
        # the tightest turns the candidates fly, left and right: +-bound, or the discrete
        # set's largest rates of either sign (no escape circle if it has none)
        if self.rates is None:
            self.escape_rates = (self.bound, -self.bound)
        else:
            turns = [w for w in self.rates if w != 0.0]
            self.escape_rates = tuple({max(turns, default=0.0), min(turns, default=0.0)} - {0.0})
        # how fast the way home turns [rad/s] (the bound if the set cannot turn at all)
        self.turn_rate = max((abs(w) for w in self.escape_rates), default=self.bound)
        # the tightest ground turn the planner commands (in a wind, wind-aware: the one its
        # rate flies all the way round, ``wind.ground_turn_radius_m``)
        self.turn_m = ground_turn_radius_m(self.speed, self.wind_m_s, self.turn_rate)
        self.turn_w = float(self.power.power_w(load_factor(self.turn_rate, self.speed)))
        self.airspace = Airspace.build(scenario, gust_allowance_m(scenario, r.tau_s))
        self.zoned = not self.airspace.empty
        self.way_home = way_home(coverage.region, self.airspace, scenario)
        self._zones_home: WayHome | None = None  # ``route_home``'s fallback, on first use
        self.capture_m = scenario.capture_radius_m
        # the paper's straight reserve is the direct path's time alone (reading 6)
        self.slack_s = HOMING_SLACK_STEPS * self.tau if self.dubins_reserve else 0.0
        self.homing = False  # a decision has turned home: the mission ends at the exit
        self.path_home: RefPath | None = None  # exit_reserve=dubins: the path flown home
        self._i = 0  # the follower's sample on it
        # in a wind (wind-aware) the reserve is scaled by what the flight has drawn over the
        # steps' predicted energy (gusts and crabbing cost more than the mean-wind model)
        self.measures_overhead = scenario.plans_in_wind
        self.overhead = 1.0
        self._drawn_j = 0.0  # energy drawn over the steps so far [J]
        self._predicted_j = 0.0  # what the chosen candidates predicted for them [J]
        self._last: tuple[float, float] | None = None  # (energy at the decision, predicted)
        self._visits: PatternBuilder | None = None  # ``spend_spare``'s, built on first use

    def reference_xy(self) -> None:
        """No path laid out in advance (the path home is laid out only when it turns home):
        the flown path is the plan."""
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
        """J of one candidate turn rate, with its outcome and predicted path.

        While homing (S = 0 for the candidate, or a decision has turned home already) a
        path that reaches the capture circle of the exit ends the mission there: the
        candidate is judged where it arrives (``Outcome.arrival``), not at the step's end.
        """
        x, y, psi, w = self.turn.propagate(
            state.x_m, state.y_m, state.psi_rad, omega, self.dt, self.steps, state.omega_rad_s
        )
        px = np.concatenate(([state.x_m], x))
        py = np.concatenate(([state.y_m], y))
        ppsi = np.concatenate(([state.psi_rad], psi))
        new_area = window.new_area(px, py, self.footprint, ppsi)
        end = (float(x[-1]), float(y[-1]))
        d_exit, t_exit, t_turn = self.home(end, float(psi[-1]), float(w[-1]))
        energy = self.scenario.settings.constraint == "energy"
        if energy:
            power_w = float(self.power.power_w(load_factor(omega, self.speed)))
            remaining, reserve = energy_j - power_w * self.tau, self.reserve_j(t_exit, t_turn)
            if self.overhead > 1.0:
                reserve *= self.overhead
        else:
            power_w = 0.0
            remaining = self.scenario.settings.duration_s - (time_s + self.tau)
            reserve = t_exit + self.slack_s
        arrival = 0.0
        if self.homing or not remaining > reserve:
            near = np.hypot(x - self.exit_xy[0], y - self.exit_xy[1]) <= self.capture_m
            if near.any():
                i = int(np.argmax(near))
                t = (i + 1) * self.dt
                if energy:
                    left = energy_j - power_w * t
                else:
                    left = self.scenario.settings.duration_s - (time_s + t)
                if left >= 0.0:  # the budget lasts until the vehicle is in
                    arrival, remaining, reserve = (i + 1) / self.steps, left, 0.0
                    end = (float(x[i]), float(y[i]))
                    d_exit = math.hypot(end[0] - self.exit_xy[0], end[1] - self.exit_xy[1])
                    px, py = px[: i + 2], py[: i + 2]
        outside = 0.0 if self.coverage.contains(*end) else self.coverage.distance_outside(*end)
        no_fly = 0.0
        if self.zoned:
            no_fly = self.intrusion_m(px, py)
            if not arrival:  # the mission ends on arrival: no need to turn clear after it
                no_fly += self.circle_intrusion_m(end[0], end[1], float(psi[-1]), float(w[-1]))
        outcome = Outcome(new_area, end, remaining, reserve, d_exit, outside, no_fly, arrival)
        return self.cost(outcome, centroid), outcome, (x, y, psi)

    # -- the way home ---------------------------------------------------------------------------
    def home(
        self, end: tuple[float, float], psi_rad: float, omega_rad_s: float
    ) -> tuple[float, float, float]:
        """The way home from a candidate's end pose, around the zones.

        Returns the length of the way home the reserve prices, which homing minimises [m]:
        the distance to the exit along the route that keeps the margin (the straight
        distance without zones, or where no route exists: an end inside the keep-out), or
        with the heading-aware reserve the turn-then-straight path along it; the time
        t_exit the reserve assumes getting home takes [s]; and how much of it the vehicle
        turns at the rate bound [s].

        The route's first leg runs to its first node (the exit when it is in sight). With
        ``exit_reserve=straight`` (the paper's direct path, reading 6) t_exit is the routed
        length flown at v, with no turn. With ``exit_reserve=dubins`` the reserve prices
        the path ``lay_out_home`` lays out from the end pose, which the vehicle then flies:
        it first turns to face the first node at the bound (plus the turn model's roll into
        that turn and out of it, none on the 3-DOF) and flies straight to it
        (``dubins.to_point``), then the rest of the route, its corners rounded at the bound
        (``round_corners``): t_exit is the roll and that length (the corners counted at the
        route's, a little longer) at v, and the time at the bound is the roll, the turn's
        arc and the corners' arcs (``WayHome.corner_arcs_m``) at v.
        """
        routes, first, rest = self.route_home(end)
        dx, dy = first[0] - end[0], first[1] - end[1]
        distance = math.hypot(dx, dy) + rest
        turn = math.remainder(math.atan2(dy, dx) - psi_rad, 2.0 * math.pi)
        phi = float(bank_angle(math.copysign(self.turn_rate, turn), self.speed))
        roll = self.turn.roll_time_s(
            float(bank_angle(omega_rad_s, self.speed)), phi
        ) + self.turn.roll_time_s(phi, 0.0)
        if self.dubins_reserve:
            path = self.first_path((end[0], end[1], psi_rad), first, rest, routes)
            if path is None:  # the exit beside the vehicle: a full circle, then straight
                arc = 2.0 * math.pi * self.turn_m
                reach = arc + math.hypot(dx, dy)
            else:
                arc = sum(seg.length_m for seg in path.segments if seg.kind != "S")
                reach = path.length_m + rest
            if rest > 0.0:  # the route's corners after its first node, rounded at the bound
                arc += routes.corner_arcs_m(first, self.turn_m)
            if self.wind_m_s > 0.0:
                return (
                    reach,
                    self.time_home_s(reach - rest - arc, dx, dy, rest, arc, roll),
                    (arc / self.speed + roll),
                )
            return reach, reach / self.speed + roll, arc / self.speed + roll
        if self.wind_m_s > 0.0:
            return distance, self.time_home_s(math.hypot(dx, dy), dx, dy, rest, 0.0, 0.0), 0.0
        return distance, distance / self.speed, 0.0

    def time_home_s(
        self, straight_m: float, dx: float, dy: float, rest_m: float, arc_m: float, roll_s: float
    ) -> float:
        """How long the way home takes in the mean wind [s] (wind-aware): the straight to the
        first node at the ground speed along it; the turn (``arc_m`` and the roll) at the
        airspeed, and the wind's drift over that time made good on the straight; the rest of
        the route at the slowest ground speed there is, straight into the wind (never short,
        whichever way the route turns)."""
        turn_s = arc_m / self.speed + roll_s
        along = float(ground_speed(self.speed, self.wind, math.atan2(dy, dx)))
        slowest = self.speed - self.wind_m_s
        return turn_s + (straight_m + self.wind_m_s * turn_s) / along + rest_m / slowest

    def reserve_j(self, t_exit_s: float, t_turn_s: float) -> float:
        """The energy reserve of eq. (13) [J]: P_required t_exit; with the heading-aware
        reserve, the turn to face home at the power of its load factor, and
        ``HOMING_SLACK_STEPS`` steps at that power (both 0 with the straight one)."""
        extra = self.turn_w - self.required_w
        return self.required_w * t_exit_s + extra * t_turn_s + self.turn_w * self.slack_s

    # -- no-fly zones ---------------------------------------------------------------------------
    def intrusion_m(self, px: np.ndarray, py: np.ndarray) -> float:
        """How far the step's polyline (px, py) runs inside the keep-out, weighted: each
        metre inside the keep-out ``MARGIN_WEIGHT``, each inside a zone itself
        ``ZONE_WEIGHT`` more [m]; 0 when it keeps the margin, at least ``NO_FLY_TOUCH_M``
        when it does not."""
        a = self.airspace
        if a.clear(px, py):
            return 0.0
        line = shapely.LineString(np.column_stack([px, py]))
        inside = MARGIN_WEIGHT * float(shapely.intersection(a.keep_out, line).length)
        if shapely.intersects(a.no_fly, line):
            inside += ZONE_WEIGHT * float(shapely.intersection(a.no_fly, line).length)
        return max(inside, NO_FLY_TOUCH_M)

    def escape_circles(
        self, x_m: float, y_m: float, psi_rad: float, omega_rad_s: float
    ) -> np.ndarray:
        """The full turns at the escape rates (left and right at the bound) from a pose
        turning at ``omega_rad_s``, on the turn model ((k, m + 1, 2), the pose first [m]).

        Each lasts one revolution, 2 pi / |rate|, plus the turn model's roll into the rate
        (none on the 3-DOF), so that the circle it ends on is flown whole: the first step
        of it, flown next, again ends where a full circle is checked.
        """
        paths = []
        for rate in self.escape_rates:
            roll = self.turn.roll_time_s(
                float(bank_angle(omega_rad_s, self.speed)), float(bank_angle(rate, self.speed))
            )
            m = int(math.ceil((2.0 * math.pi / abs(rate) + roll) / self.dt - 1e-9))
            x, y, _, _ = self.turn.propagate(x_m, y_m, psi_rad, rate, self.dt, m, omega_rad_s)
            paths.append(np.column_stack([np.concatenate(([x_m], x)), np.concatenate(([y_m], y))]))
        n = max(len(p) for p in paths)  # pad the shorter with its last point
        return np.stack([np.vstack([p, np.repeat(p[-1:], n - len(p), axis=0)]) for p in paths])

    def circle_reach_m(self, omega_rad_s: float) -> float:
        """How far from its start an escape circle can reach [m]: the roll into its rate
        flown straight, then the diameter of the polygon the 3-DOF's steps of dt inscribe
        in the circle (v dt / (2 sin(w dt / 2)) its radius)."""
        phi = float(bank_angle(omega_rad_s, self.speed))
        reach = 0.0
        for rate in self.escape_rates:
            radius = self.speed * self.dt / (2.0 * math.sin(0.5 * abs(rate) * self.dt))
            roll = self.turn.roll_time_s(phi, float(bank_angle(rate, self.speed)))
            drift = self.wind_m_s * (2.0 * math.pi / abs(rate) + roll)  # the air mass moves
            reach = max(reach, 2.0 * radius + self.speed * roll + drift)
        return reach

    def circle_intrusion_m(
        self, x_m: float, y_m: float, psi_rad: float, omega_rad_s: float
    ) -> float:
        """0 if from the pose one full turn at an escape rate keeps the margin, else how far
        the best of them runs inside the keep-out [m] (at least ``NO_FLY_TOUCH_M``). Only
        predicted when the keep-out is within a circle's reach; never with no rate to turn
        at (a discrete set of straight flight only: (a) alone then holds)."""
        if not self.escape_rates:
            return 0.0
        keep_out = self.airspace.keep_out
        gap = float(shapely.distance(keep_out, shapely.Point(x_m, y_m)))
        if gap > self.circle_reach_m(omega_rad_s):
            return 0.0
        circles = self.escape_circles(x_m, y_m, psi_rad, omega_rad_s)
        if self.airspace.clear_many(circles).any():
            return 0.0
        inside = shapely.length(shapely.intersection(keep_out, shapely.linestrings(circles)))
        return max(float(np.min(inside)), NO_FLY_TOUCH_M)

    def decide(self, state: Pose, energy_j: float, time_s: float) -> Decision:
        """Pick w for the next tau: best of the discrete set, or minimised over the range;
        once the path home is laid out (``exit_reserve=dubins``), the follower's command."""
        if self.path_home is not None:
            return self.follow_home(state, energy_j)
        if self.dubins_reserve and not self.homing and self.nothing_left():
            home = self.lay_out_home(state)  # nothing a step could still see: home now
            if home is not None:
                self.homing, self.path_home, self.step_s = True, home, HOMING_GUIDANCE_S
                return self.follow_home(state, energy_j, 0)
        if self.measures_overhead:
            self._measure(energy_j)
        window = self.coverage.window(state.x_m, state.y_m, self.reach_m)
        centroid = self.coverage.uncovered_centroid() if self.reads_centroid else None
        decision = self.decide_in(state, energy_j, time_s, window, centroid)
        if self.measures_overhead:
            power = self.power.power_w(load_factor(decision.omega_rad_s, self.speed))
            self._last = (energy_j, float(power) * self.tau)
        return decision

    def _measure(self, energy_j: float) -> None:
        """Update ``overhead``, drawn over predicted energy of the steps flown (>= 1; 1 until
        ``OVERHEAD_AFTER`` of the battery is drawn, when one gust would swing it)."""
        if self._last is None:
            return
        before, predicted = self._last
        self._drawn_j += before - energy_j
        self._predicted_j += predicted
        if self._drawn_j >= OVERHEAD_AFTER * self.scenario.battery.usable_energy_j:
            self.overhead = max(1.0, self._drawn_j / self._predicted_j)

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
            best = self._minimise(j, self.settings.optimizer)
            if self.missed(memo, float(best)):
                self._minimise(j, "global")
                best = min(memo, key=lambda w: memo[w][0])
        cost, outcome, (x, y, psi) = memo[float(best)]
        s = 0.0 if outcome.arrival else priority(outcome.remaining, outcome.reserve)
        self.homing = self.homing or s == 0.0  # S of eqs. (9)-(10), boundary aside
        if self.dubins_reserve and not self.homing and self.end_game(outcome):
            self.path_home = self.spend_spare(state, energy_j, time_s, None)
            if self.path_home is not None:  # the rest of the budget planned to the exit
                self.homing = True
                self.step_s = HOMING_GUIDANCE_S
                return self.follow_home(state, energy_j, len(memo))
        if self.homing and self.dubins_reserve and not outcome.arrival:
            # turn home along the path the reserve priced at the last step's end, here; where
            # every such path runs into the keep-out, the step's own candidate (checked
            # against the zones like every other), and the path tried again after it; the
            # path first spends what the budget still has spare
            home = self.lay_out_home(state)
            if home is not None:
                self.path_home = self.spend_spare(state, energy_j, time_s, home)
                self.step_s = HOMING_GUIDANCE_S
                return self.follow_home(state, energy_j, len(memo))
        return Decision(float(best), cost, s, len(memo), outcome, x, y, psi, homing=s == 0.0)

    # -- the path home (exit_reserve=dubins) ---------------------------------------------------
    def route_home(self, point: tuple[float, float]):
        """The routes home from ``point`` and their first leg: (routes, first node, the
        route's length from there [m]); (None, the exit, 0) where a straight line serves or
        no route exists (``point`` inside the keep-out).

        The routes keep off the zones and, on a non-convex region, off what lies outside it
        (``homeward.way_home``). From a point those find no route from (outside the region,
        where a turn took the vehicle, or in a strip too narrow for a node a turn radius off
        its edges) the routes round the zones alone take over: the way home may cross the
        region's edge, never a zone. Without them the way home ran straight to the exit,
        through the zones between (49.7 m into a pylon's zone on de_oilseed_strip)."""
        if self.way_home is None:
            return None, self.exit_xy, 0.0
        leg = self.way_home.first_leg(point)
        if leg is None and self.zoned and self.way_home.space is not self.airspace:
            if self._zones_home is None:
                self._zones_home = WayHome(self.airspace, self.exit_xy)
            leg = self._zones_home.first_leg(point)
            if leg is not None:
                return self._zones_home, *leg
        if leg is None:
            return None, self.exit_xy, 0.0
        return self.way_home, *leg

    def first_path(self, pose, first: tuple[float, float], rest: float, routes: WayHome | None):
        """The first leg of the path home from ``pose`` at the bound: to the exit in sight,
        the turn to face it and straight (``dubins.to_point``; None beside it); to a node of
        ``routes``, the shortest Dubins path that passes it heading for the route's next
        point (a turn and straight alone could reach it heading away, with no room to
        turn). Of those candidates, the shortest that keeps the margin off the zones, if one
        does: the route is chosen by a straight sight line from the position, and the turn
        onto it can swing through a zone beside the vehicle (188 m into the farmyard of
        za_wheat_keyhole in a 7 m/s wind). The reserve prices the path that is flown."""
        paths = self._paths_onto(pose, first, rest, routes)
        if not paths:
            return None
        if self.zoned and len(paths) > 1 and self._zone_near(pose, first):
            for path in paths:
                x, y, _ = dubins.sample(path, step_m=SAMPLE_M)
                if self.airspace.clear(x, y):
                    return path
        return paths[0]

    def _paths_onto(self, pose, first: tuple[float, float], rest: float, routes):
        """The Dubins candidates from ``pose`` onto a way home's first leg, shortest first: to
        the exit (``rest`` 0), a turn then straight, any heading (``dubins.to_point_paths``);
        to a route node, every word that passes it heading for the route's next point."""
        if rest == 0.0:
            return dubins.to_point_paths(pose, first, self.turn_m)
        nx, ny = routes.after(first)
        heading = math.atan2(ny - first[1], nx - first[0])
        return dubins.all_paths(pose, (first[0], first[1], heading), self.turn_m)

    def _zone_near(self, pose, point: tuple[float, float]) -> bool:
        """Whether a turn-then-straight from ``pose`` to ``point`` may reach the keep-out:
        such a path keeps within two turn radii of the straight line between them."""
        line = shapely.LineString([pose[:2], point])
        return float(shapely.distance(self.airspace.keep_out, line)) < 2.0 * self.turn_m

    def lay_out_home(self, state: Pose) -> RefPath | None:
        """The path home the heading-aware reserve prices from ``state``, sampled every
        ``survey.SAMPLE_M``: the turn at the bound to face the route's first node and
        straight to it (``dubins.to_point``), then the rest of the route with its corners
        rounded at the bound (``round_corners``); (a node beside the vehicle, inside both
        turning circles: straight ahead two turn radii first). Where that path runs into the
        keep-out, the shortest one that does not (``_clear_home``); None if none does."""
        pose = (state.x_m, state.y_m, state.psi_rad)
        routes, first, rest = self.route_home(pose[:2])
        x, y = self._home_xy(pose, first, rest, routes, self.first_path(pose, first, rest, routes))
        if self.zoned and not self.airspace.clear(x, y):
            clear = self._clear_home(pose, routes)
            if clear is None:
                return None
            x, y = clear
        psi = headings(x, y)
        return RefPath(x, y, psi, polyline_omega(x, y, psi, self.speed), 0, 0)

    def nothing_left(self) -> bool:
        """Whether what is uncovered is less than the smallest piece the surveys' remnant
        visits fly to (``survey.REMNANT_MIN_FRACTION`` of the region): rhc then goes home
        rather than circle a covered field until its budget sends it there."""
        c = self.coverage
        return c.uncovered_area_m2 < REMNANT_MIN_FRACTION * c.region_area_m2

    def end_game(self, outcome: Outcome) -> bool:
        """Whether the chosen step leaves less beyond the reserve than ``END_GAME_STEPS``
        steps at the rate bound cost (energy or time): from here the horizon of one step
        cannot use what is spare, and ``spend_spare`` plans the rest of the budget."""
        if outcome.arrival or outcome.remaining <= outcome.reserve:
            return False
        step = self.tau * (self.turn_w if self.scenario.settings.constraint == "energy" else 1.0)
        return outcome.remaining - outcome.reserve < END_GAME_STEPS * step

    def spend_spare(
        self, state: Pose, energy_j: float, time_s: float, home: RefPath | None
    ) -> RefPath | None:
        """The way home from ``state``, bent through what is still uncovered while the budget
        pays for it: the survey planners' remnant visits (``PatternBuilder.visit_remnants``,
        the last re-plan's, a part visit included), then their leg home, if they see any of
        it; else ``home`` (None if there is none yet). In calm air only (in a wind the way
        home is flown as laid out, its reserve there for the gusts), and where rhc turns at
        the rate bound the visits are laid out for (not a discrete set short of it)."""
        if not self.scenario.wind.calm or self.turn_rate < self.bound:
            return home
        if self._visits is None:
            self._visits = PatternBuilder(
                self.scenario, self.coverage.region, self.airspace, self.footprint
            )
        builder = self._visits
        budget = builder.budget
        spent = self.scenario.battery.usable_energy_j - energy_j if budget.energy else time_s
        pose = (state.x_m, state.y_m, state.psi_rad)
        uncovered = self.coverage.uncovered
        with budget.flown_to(spent, self.overhead):
            parts, end = builder.visit_remnants([], pose, spent, uncovered, last=True)
            if not parts:
                return home
            path = builder.finish(parts, end, 0, remnants=False)
        if not path.exit_start or not self.airspace.clear(path.x, path.y):
            return home
        return path

    def _home_xy(self, pose, first, rest, routes, path) -> tuple[np.ndarray, np.ndarray]:
        """The samples of the way home from ``pose``: ``path`` to the route's first node
        ``first`` (None: straight ahead two turn radii, then the turn to face it), then the
        rest of the route with its corners rounded at the bound [m]."""
        route = np.array([first], dtype=float) if routes is None else routes.route_from(first)
        first = (float(route[0, 0]), float(route[0, 1]))
        lead: list[dubins.Segment] = []
        if path is None:
            lead = [dubins.Segment("S", 2.0 * self.turn_m)]
            path = dubins.to_point(dubins.end_pose(lead, pose, self.turn_m), first, self.turn_m)
        x, y, _ = dubins.sample([*lead, *path.segments], pose, self.turn_m, SAMPLE_M)
        rx, ry = round_corners(route, self.turn_m)
        x, y = np.concatenate((x, rx[1:])), np.concatenate((y, ry[1:]))
        keep = np.concatenate(([True], np.hypot(np.diff(x), np.diff(y)) > 1e-6))
        return x[keep], y[keep]

    def _clear_home(self, pose, routes: WayHome | None):
        """The shortest way home from ``pose`` whose samples keep out of the keep-out, over
        every Dubins path to each of the ``HOME_FIRST_LEGS`` shortest routes' first legs in
        sight (``WayHome.first_legs``); None if none does. The first leg the reserve prices
        is chosen by a straight sight line, and the turn onto it, at the ground radius of the
        rate bound, can swing into a zone that no other turn onto it avoids: in a 5 m/s wind
        (an 83 m ground radius against the 45 m the route keeps off the zones) rhc flew 48 m
        through a pylon's zone on de_oilseed_strip on the 3-DOF itself."""
        if routes is None:
            return None
        best = None
        for first, rest in routes.first_legs(pose[:2], HOME_FIRST_LEGS):
            for path in self._paths_onto(pose, first, rest, routes):
                if best is not None and path.length_m + rest >= best[0]:
                    continue
                x, y = self._home_xy(pose, first, rest, routes, path)
                if self.airspace.clear(x, y):
                    best = (path.length_m + rest, x, y)
        return None if best is None else best[1:]

    def follow_home(self, state: Pose, energy_j: float, evaluations: int = 1) -> Decision:
        """The follower's command along the path home for the next ``HOMING_GUIDANCE_S``
        (``follower.steer``), predicted on the 3-DOF; homing."""
        p = self.path_home
        bound = self.turn_rate
        self._i, omega = steer(
            p, self._i, state, self.exit_xy, self.turn, self.speed, bound, self.step_s
        )
        steps = int(round(self.step_s / self.dt))
        x, y, psi, _ = self.turn.propagate(
            state.x_m, state.y_m, state.psi_rad, omega, self.dt, steps, state.omega_rad_s
        )
        end = (float(x[-1]), float(y[-1]))
        d_exit = math.hypot(end[0] - self.exit_xy[0], end[1] - self.exit_xy[1])
        outcome = Outcome(0.0, end, energy_j, 0.0, d_exit, 0.0)
        # the mission ends in the capture circle once on the leg home: a path that spends
        # what is spare (``spend_spare``) may pass the exit on its way to a visit first
        homing = self._i >= p.exit_start
        return Decision(omega, 0.0, 0.0, evaluations, outcome, x, y, psi, homing=homing)

    def missed(self, memo: dict, best: float) -> bool:
        """Whether the continuous optimiser's rate ``best`` may be a local minimum, so that
        the global optimiser's grid over [-bound, bound] (``optimizer_grid_points``, the
        bounds included) is searched too: when a rate it tried breaks the no-fly constraint
        (infeasible rates cut [-bound, bound] into intervals and a bounded minimiser keeps
        to one; the circle the last step checked, on the grid's bounds, is feasible), and
        while homing, when J is the distance to go: a turn either way, with walls where a
        step would end outside the region, makes it multimodal, and a minimiser kept to
        one basin can circle in it for good (a full turn ends where it began, and so comes
        to the same decision) or, within a step of the exit, miss the narrow band of rates
        that arrive."""
        if any(o.no_fly_m > 0.0 for _, o, _ in memo.values()):
            return True
        o = memo[best][1]
        return not o.arrival and (self.homing or o.remaining <= o.reserve)

    def _minimise(self, j, optimizer: str) -> float:
        r = self.settings
        b = self.bound
        opts = {"xatol": r.xatol_rad_s}
        if optimizer == "fminbnd":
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
