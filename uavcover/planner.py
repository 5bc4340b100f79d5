"""Receding-horizon planning (Section 3, Fig. 3) and the mission loop.

Each step k picks the turn rate w for the next tau seconds that minimises J of eq. (7) on
the 3-DOF model, applies it to the executor (the same 3-DOF model, or the 6-DOF aircraft),
and replans from where the vehicle really is, like python-control's ``compute_mpc``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import shapely
from scipy.optimize import minimize_scalar

from .coverage import QUAD_SEGS, CoverageMap, Window, check_region, parse_region, sweep
from .dubins import to_point_length
from .energy import PowerModel, drain
from .kinematics import TurnModel, load_factor
from .objective import Outcome, area_term, performance_index, priority
from .params import ParameterError, Pose, Scenario
from .result import MissionResult, StepRecord


class Executor(Protocol):
    """Flies a commanded turn rate: the 3-DOF model here, the 6-DOF aircraft in ``sixdof``."""

    def start(self, x_m: float, y_m: float, psi_rad: float) -> None: ...

    def fly(self, omega_rad_s: float, tau_s: float, dt_s: float) -> dict[str, np.ndarray]:
        """Samples at t = dt, ..., tau with at least t_s, x_m, y_m, psi_rad, load_factor."""
        ...


class KinematicExecutor:
    """Flies the planner's own 3-DOF model exactly as the planner predicts it (``sim=kinematic``):
    eqs. (5h)-(5i), with the turn model's roll-in if it has one (by default it has none)."""

    def __init__(self, speed_m_s: float, turn_model: TurnModel | None = None) -> None:
        self.speed_m_s = speed_m_s
        self.turn_model = turn_model if turn_model is not None else TurnModel(speed_m_s)
        self.pose = Pose(0.0, 0.0, 0.0)

    def start(self, x_m: float, y_m: float, psi_rad: float) -> None:
        self.pose = Pose(x_m, y_m, psi_rad)

    def fly(self, omega_rad_s: float, tau_s: float, dt_s: float) -> dict[str, np.ndarray]:
        steps = int(round(tau_s / dt_s))
        p = self.pose
        x, y, psi, w = self.turn_model.propagate(
            p.x_m, p.y_m, p.psi_rad, omega_rad_s, dt_s, steps, p.omega_rad_s
        )
        self.pose = Pose(float(x[-1]), float(y[-1]), float(psi[-1]), float(w[-1]))
        return {
            "t_s": dt_s * np.arange(1, steps + 1),
            "x_m": x,
            "y_m": y,
            "psi_rad": psi,
            "load_factor": np.asarray(load_factor(w, self.speed_m_s), dtype=float),
            "omega_ref_rad_s": w,
        }


@dataclass(frozen=True)
class Decision:
    """The outcome of one planning step: the turn rate to fly and what the 3-DOF predicts."""

    omega_rad_s: float
    cost: float
    priority: float
    evaluations: int
    outcome: Outcome
    plan_x_m: np.ndarray
    plan_y_m: np.ndarray
    plan_psi_rad: np.ndarray


class Planner:
    """One receding-horizon step, ``decide(state, ...) -> Decision`` (eqs. 4-15)."""

    def __init__(
        self, scenario: Scenario, coverage: CoverageMap, turn_model: TurnModel | None = None
    ) -> None:
        s = scenario.settings
        self.scenario = scenario
        self.turn = turn_model if turn_model is not None else TurnModel(scenario.vehicle.speed_m_s)
        self.coverage = coverage
        self.step_s = s.tau_s
        self.speed = scenario.vehicle.speed_m_s
        self.radius = scenario.sensor.radius_m
        self.tau = s.tau_s
        self.dt = s.dt_s
        self.steps = s.steps_per_tau
        self.exit_xy = scenario.exit_xy
        self.power = PowerModel.build(scenario.vehicle, scenario.battery, s.power_mode, s.power_law)
        self.required_w = float(self.power.power_w(1.0))  # P_required of eq. (13)
        self.cost = performance_index(area_term(s.decision, s.min_new_area_m2, s.flat_cost))
        self.bound = scenario.omega_bound_rad_s
        self.rates = scenario.candidate_rates_rad_s
        self.reach_m = 1.2 * self.speed * self.tau + self.radius
        self.dubins_reserve = s.exit_reserve == "dubins"
        self.turn_m = self.speed / self.bound  # tightest turn the planner may command
        self.airspace = Airspace.build(scenario)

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
        return Decision(float(best), cost, s, len(memo), outcome, x, y, psi)

    def _minimise(self, j) -> float:
        s = self.scenario.settings
        b = self.bound
        opts = {"xatol": s.xatol_rad_s}
        if s.optimizer == "fminbnd":
            return float(minimize_scalar(j, bounds=(-b, b), method="bounded", options=opts).x)
        grid = np.linspace(-b, b, s.grid_points)
        costs = [j(w) for w in grid]
        i = int(np.argmin(costs))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        refined = float(minimize_scalar(j, bounds=(lo, hi), method="bounded", options=opts).x)
        return refined if j(refined) <= costs[i] else float(grid[i])


class Airspace:
    """No-fly zones as a hard constraint: a path may not enter them, and must end far enough
    away to turn clear (one turn radius at the rate bound, the tightest turn it may fly)."""

    def __init__(self, no_fly, clearance_m: float) -> None:
        self.no_fly = no_fly
        self.clearance_m = clearance_m
        if no_fly is not None:
            shapely.prepare(no_fly)

    @classmethod
    def build(cls, scenario: Scenario) -> Airspace:
        zones = build_no_fly(scenario)
        clearance = scenario.vehicle.speed_m_s / scenario.omega_bound_rad_s
        return cls(None if zones.is_empty else zones, clearance)

    def violation_m(self, x: np.ndarray, y: np.ndarray) -> float:
        """Length of the path inside the zones plus the end's clearance deficit [m]."""
        if self.no_fly is None:
            return 0.0
        inside = self.inside_m(x, y)
        gap = float(shapely.distance(self.no_fly, shapely.Point(x[-1], y[-1])))
        return inside + max(0.0, self.clearance_m - gap)

    def inside_m(self, x: np.ndarray, y: np.ndarray) -> float:
        """Length of the polyline (x, y) inside the no-fly zones [m]."""
        if self.no_fly is None or len(x) < 2:
            return 0.0
        line = shapely.LineString(np.column_stack([x, y]))
        if not shapely.intersects(self.no_fly, line):
            return 0.0
        return float(shapely.intersection(self.no_fly, line).length)


def build_region(scenario: Scenario):
    """The scenario's region, checked, with the entry inside it (within
    ``regions.boundary_tolerance_m`` of it) and entry and exit outside any no-fly zone."""
    from .regions import check_entry_exit

    region = check_region(parse_region(scenario.region_wkt))
    e = scenario.entry
    check_entry_exit(region, build_no_fly(scenario), (e.x_m, e.y_m), scenario.exit_xy)
    return region


def build_no_fly(scenario: Scenario):
    """The scenario's no-fly zones (an empty geometry when there are none)."""
    if not scenario.no_fly_wkt:
        return shapely.MultiPolygon()
    return check_region(parse_region(scenario.no_fly_wkt, "no_fly"), "no_fly")


def make_planner(scenario: Scenario, coverage: CoverageMap, turn_model: TurnModel | None = None):
    """The step planner of ``planner=``: the paper's receding horizon, or a survey pattern;
    both predict with ``turn_model`` (the executor's)."""
    kind = scenario.settings.planner
    if kind == "rhc":
        return Planner(scenario, coverage, turn_model)
    from .patterns import PatternPlanner

    return PatternPlanner(scenario, coverage, turn_model)


def run_mission(
    scenario: Scenario, executor: Executor | None = None, planner=None, progress=None
) -> MissionResult:
    """Fly one mission: plan a step, fly it on ``executor``, replan from where the vehicle is.

    The paper's planner plans every tau on the 3-DOF; a pattern planner steers along its
    survey path. The mission ends when the budget is spent (the battery; also T_f under the
    time constraint) or when the vehicle, once it has turned home (S = 0), comes within the
    capture radius of the exit (docs/reproduction.md, reading 7).
    """
    started = time.perf_counter()
    s = scenario.settings
    region = build_region(scenario)
    coverage = CoverageMap(region, scenario.sensor.radius_m)
    executor = executor or KinematicExecutor(scenario.vehicle.speed_m_s)
    planner = planner or make_planner(scenario, coverage, executor.turn_model)
    power = PowerModel.build(scenario.vehicle, scenario.battery, s.power_mode, s.power_law)
    airspace = Airspace.build(scenario)
    e = scenario.entry
    executor.start(e.x_m, e.y_m, e.psi_rad)
    r = scenario.sensor.radius_m

    state, energy, t = e, scenario.battery.usable_energy_j, 0.0
    homing, reason = False, "max_steps"
    columns: dict[str, list[np.ndarray]] = {}
    records: list[StepRecord] = []
    no_fly_m = 0.0

    def record(name: str, values) -> None:
        columns.setdefault(name, []).append(np.asarray(values, dtype=float))

    for k in range(1, scenario.step_limit + 1):
        if s.constraint == "time" and t >= s.duration_s - 1e-9:
            reason = "time"
            break
        decision = planner.decide(state, energy, t)
        flight = executor.fly(decision.omega_rad_s, planner.step_s, s.dt_s)
        left, n = drain(energy, power.flight_power_w(flight), s.dt_s)
        if n < len(flight["t_s"]):
            reason = "energy"
        if s.constraint == "time":
            within = int(np.searchsorted(t + flight["t_s"], s.duration_s + 1e-9, side="right"))
            if within < n:
                n, reason = within, "time"
        stall = getattr(executor, "alpha_stall_rad", None)
        if stall is not None and "alpha_peak_rad" in flight:
            over = np.flatnonzero(flight["alpha_peak_rad"][:n] > stall)
            if over.size:  # the wing stalls: the mission ends there
                n, reason = int(over[0]) + 1, "stall"
        homing = homing or decision.priority == 0.0
        if homing:
            d = np.hypot(
                flight["x_m"][:n] - scenario.exit_xy[0], flight["y_m"][:n] - scenario.exit_xy[1]
            )
            hit = np.flatnonzero(d <= scenario.capture_radius_m)
            if hit.size:
                n, reason = int(hit[0]) + 1, "exit"
        if n == 0:
            break
        fx = np.concatenate(([state.x_m], flight["x_m"][:n]))
        fy = np.concatenate(([state.y_m], flight["y_m"][:n]))
        before = coverage.covered_area_m2
        local = coverage.window_box(fx.min() - r, fy.min() - r, fx.max() + r, fy.max() + r)
        prefix = _prefix_new_area(fx, fy, r, local)
        new = coverage.add(fx, fy)
        prefix[-1] = new  # the global update is the reference; prefixes only fill in between
        no_fly_m += airspace.inside_m(fx, fy)
        for name, values in flight.items():
            record(name, values[:n] + (t if name == "t_s" else 0.0))
        record("omega_cmd_rad_s", np.full(n, decision.omega_rad_s))
        record("energy_left_j", left[:n])
        record("covered_area_m2", before + np.maximum.accumulate(prefix))
        record("step", np.full(n, k))
        record("x_plan_m", decision.plan_x_m[:n])
        record("y_plan_m", decision.plan_y_m[:n])
        records.append(
            StepRecord(
                k,
                t,
                decision.omega_rad_s,
                decision.cost,
                decision.priority,
                decision.evaluations,
                decision.outcome.new_area_m2,
                new,
            )
        )
        t += float(flight["t_s"][n - 1])
        energy = float(left[n - 1])
        rates = flight.get("omega_ref_rad_s")
        omega_now = decision.omega_rad_s if rates is None else float(rates[n - 1])
        state = Pose(float(fx[-1]), float(fy[-1]), float(flight["psi_rad"][n - 1]), omega_now)
        if progress is not None:  # the caller's hook, once a step: progress(t_s, energy_j)
            progress(t, energy)
        if reason in ("energy", "time", "exit", "stall"):
            break
    if not columns:  # the budget could not pay for one integration step (the planner's turn)
        raise ParameterError(
            f"the budget flies not one integration step (dt_s={s.dt_s:g} s) of the first turn "
            f"({scenario.battery.usable_energy_j:.3g} J, T_f {s.duration_s:g} s); allowed: a "
            "larger battery.capacity_mah (or constraint.duration_s)"
        )
    trajectory = {name: np.concatenate(parts) for name, parts in columns.items()}
    return MissionResult(
        scenario=scenario,
        trajectory=trajectory,
        steps=records,
        region=region,
        uncovered=coverage.uncovered,
        end_reason=reason,
        wall_time_s=time.perf_counter() - started,
        no_fly_violation_m=no_fly_m,
        reference_xy=planner.reference_xy() if hasattr(planner, "reference_xy") else None,
        altitude_m=getattr(executor, "altitude_m", None),
    )


PREFIX_EXACT = 128
"""Steps of up to this many samples get every prefix's new area exactly; a longer step (tau
above 12.8 s at dt_s = 0.1 s) gets it at this many evenly spaced prefixes, interpolated
between them, so the cost of a step grows linearly with its length, not quadratically."""


def _prefix_new_area(x: np.ndarray, y: np.ndarray, radius_m: float, window: Window) -> np.ndarray:
    """New area covered by each prefix of a flown step (for the per-sample trajectory column)."""
    if window.uncovered.is_empty:
        return np.zeros(len(x) - 1)
    n = len(x) - 1
    if n > PREFIX_EXACT:
        ends = np.unique(np.linspace(1, n, PREFIX_EXACT).round().astype(int))
        swept = np.array([sweep(x[: i + 1], y[: i + 1], radius_m) for i in ends], dtype=object)
        return np.interp(np.arange(1, n + 1), ends, window.new_areas(swept))
    counts = np.arange(2, len(x) + 1)  # prefix i holds samples 0..i
    idx = np.concatenate([np.arange(c) for c in counts])
    lines = shapely.linestrings(x[idx], y[idx], indices=np.repeat(np.arange(len(counts)), counts))
    return window.new_areas(shapely.buffer(lines, radius_m, quad_segs=QUAD_SEGS))


__all__ = [
    "Airspace",
    "Decision",
    "Executor",
    "KinematicExecutor",
    "Planner",
    "build_region",
    "make_planner",
    "run_mission",
]
