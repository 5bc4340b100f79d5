"""The mission loop: plan a step, fly it on the executor, replan from where the vehicle is.

The planner is any ``planners.StepPlanner`` (``planner=``, :mod:`uavcover.planners`); the
executor flies its commands: the 3-DOF model here (``KinematicExecutor``, ``sim=kinematic``)
or the 6-DOF aircraft (``sixdof``, ``sim=sixdof``). Coverage, energy and no-fly violation
are scored here, by the same code for every planner.
"""

from __future__ import annotations

import time
from typing import Protocol

import numpy as np

from .airspace import Airspace, build_region
from .coverage import CoverageMap
from .energy import PowerModel, drain
from .footprint import footprint_of
from .kinematics import TurnModel, load_factor
from .params import ParameterError, Pose, Scenario
from .planners import StepPlanner, make_planner
from .result import MissionResult, StepRecord
from .wind import WindField, air_heading, ground_course


class Executor(Protocol):
    """Flies a commanded turn rate: the 3-DOF model here, the 6-DOF aircraft in ``sixdof``."""

    def start(self, x_m: float, y_m: float, psi_rad: float, wind: WindField | None = None) -> None:
        """Place the vehicle at (x, y) on course psi, in ``wind`` (None: calm air)."""
        ...

    def fly(self, omega_rad_s: float, tau_s: float, dt_s: float) -> dict[str, np.ndarray]:
        """Samples at t = dt, ..., tau with at least t_s, x_m, y_m, psi_rad (the course over
        the ground), load_factor, ground_speed_m_s, wind_n_m_s and wind_e_m_s."""
        ...


class KinematicExecutor:
    """Flies the planner's own 3-DOF model exactly as the planner predicts it (``sim=kinematic``):
    eqs. (5h)-(5i), with the turn model's roll-in if it has one (by default it has none).

    In wind the heading of eqs. (5h)-(5i) is the heading through the air and the position
    moves at air velocity + wind, the wind at each sample (gusts included): x_n = x_(n-1) +
    (v cos psi_n + w_N(t_n)) dt, likewise for y; the pose handed back holds the course over
    the ground.
    """

    def __init__(self, speed_m_s: float, turn_model: TurnModel | None = None) -> None:
        self.speed_m_s = speed_m_s
        self.turn_model = turn_model if turn_model is not None else TurnModel(speed_m_s)
        self.pose = Pose(0.0, 0.0, 0.0)
        self.wind = WindField()
        self.heading_rad = 0.0  # through the air
        self.time_s = 0.0

    def start(self, x_m: float, y_m: float, psi_rad: float, wind: WindField | None = None) -> None:
        self.pose = Pose(x_m, y_m, psi_rad)
        self.wind = wind if wind is not None else WindField()
        self.time_s = 0.0
        self.heading_rad = psi_rad
        if not self.wind.calm:
            w0 = self.wind.at(np.zeros(1))[0]
            self.heading_rad = air_heading(self.speed_m_s, (w0[0], w0[1]), psi_rad)

    def fly(self, omega_rad_s: float, tau_s: float, dt_s: float) -> dict[str, np.ndarray]:
        steps = int(round(tau_s / dt_s))
        p = self.pose
        t = dt_s * np.arange(1, steps + 1)
        if self.wind.calm:
            x, y, psi, w = self.turn_model.propagate(
                p.x_m, p.y_m, p.psi_rad, omega_rad_s, dt_s, steps, p.omega_rad_s
            )
            heading, gs, wind = psi, np.full(steps, float(self.speed_m_s)), np.zeros((steps, 3))
        else:
            ax, ay, heading, w = self.turn_model.propagate(
                0.0, 0.0, self.heading_rad, omega_rad_s, dt_s, steps, p.omega_rad_s
            )
            wind = self.wind.at(self.time_s + t)
            x = p.x_m + ax + np.cumsum(wind[:, 0]) * dt_s
            y = p.y_m + ay + np.cumsum(wind[:, 1]) * dt_s
            gusts = (wind[:, 0], wind[:, 1])  # the wind at each sample
            psi = ground_course(self.speed_m_s, gusts, heading)
            gs = np.hypot(
                self.speed_m_s * np.cos(heading) + gusts[0],
                self.speed_m_s * np.sin(heading) + gusts[1],
            )
        self.pose = Pose(float(x[-1]), float(y[-1]), float(psi[-1]), float(w[-1]))
        self.heading_rad = float(heading[-1])
        self.time_s += steps * dt_s
        return {
            "t_s": t,
            "x_m": x,
            "y_m": y,
            "psi_rad": psi,
            "load_factor": np.asarray(load_factor(w, self.speed_m_s), dtype=float),
            "omega_ref_rad_s": w,
            "ground_speed_m_s": gs,
            "wind_n_m_s": wind[:, 0],
            "wind_e_m_s": wind[:, 1],
        }


def run_mission(
    scenario: Scenario,
    executor: Executor | None = None,
    planner: StepPlanner | None = None,
    progress=None,
    coverage_samples: bool = True,
) -> MissionResult:
    """Fly one mission: plan a step, fly it on ``executor``, replan from where the vehicle is.

    ``planner`` (default: ``planners.make_planner``, the one of ``planner=``) is a
    ``planners.StepPlanner``: the paper's plans every tau on the 3-DOF, a pattern planner
    steers along its survey path. The mission ends when the budget is spent (the battery;
    also T_f under the time constraint) or when the vehicle, once a decision has turned it
    home (``Decision.homing``: S = 0 for rhc), comes within the capture radius of the exit
    (docs/reproduction.md, reading 7).

    ``coverage_samples`` records the covered area at every sample (the trajectory's
    ``covered_area_m2``, trajectory.csv's column); without it the trajectory has no such
    column and the mission is flown the same, a tenth faster on the 6-DOF (a sweep's run
    that writes no trajectory.csv).
    """
    started = time.perf_counter()
    s = scenario.settings
    region = build_region(scenario)
    footprint = footprint_of(scenario.sensor)
    coverage = CoverageMap(region, footprint)
    executor = executor or KinematicExecutor(scenario.vehicle.speed_m_s)
    planner = planner or make_planner(scenario, coverage, executor.turn_model)
    power = PowerModel.build(scenario.vehicle, scenario.battery, s.power_mode, s.power_law)
    airspace = Airspace.build(scenario)
    wind = WindField.build(scenario.wind, scenario.vehicle.speed_m_s, scenario.wind.altitude_m)
    e = scenario.entry
    if wind.calm:  # an executor written for calm air need not know of wind
        executor.start(e.x_m, e.y_m, e.psi_rad)
    else:
        executor.start(e.x_m, e.y_m, e.psi_rad, wind)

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
        homing = homing or decision.homing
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
        fpsi = np.concatenate(([state.psi_rad], flight["psi_rad"][:n]))
        if coverage_samples:
            ends = np.append(np.arange(PREFIX_STRIDE, n, PREFIX_STRIDE), n)  # prefix: 0..i
            seen = coverage.prefix_new_areas(fx, fy, fpsi, ends)
        new = coverage.add(fx, fy, fpsi)  # the global update is the reference; prefixes fill in
        if coverage_samples:
            prefix = _prefix_new_area(ends, seen, new)
            record("covered_area_m2", before + np.maximum.accumulate(prefix))
        no_fly_m += airspace.inside_m(fx, fy)
        for name, values in flight.items():
            record(name, values[:n] + (t if name == "t_s" else 0.0))
        record("omega_cmd_rad_s", np.full(n, decision.omega_rad_s))
        record("energy_left_j", left[:n])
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
        reference_xy=planner.reference_xy(),
        altitude_m=getattr(executor, "altitude_m", None),
    )


PREFIX_STRIDE = 5
"""The per-sample covered area of a step is measured at every this many samples (0.5 s at
dt_s = 0.1 s) and at the step's end, linear in between: the area seen grows almost linearly
with the path between them."""


def _prefix_new_area(ends: np.ndarray, seen: np.ndarray, total_m2: float) -> np.ndarray:
    """New area covered by each prefix of a flown step (the per-sample trajectory column):
    ``seen``, what the prefixes ending at ``ends`` (the last the whole step) see, scaled so
    the step's end is ``total_m2`` (the exact area, from the global update), linear between
    them [m^2]."""
    n = int(ends[-1])
    scale = total_m2 / seen[-1] if seen[-1] > 0.0 else 0.0
    known = np.concatenate(([0], ends))
    values = np.concatenate(([0.0], seen[:-1] * scale, [total_m2]))
    return np.interp(np.arange(1, n + 1), known, values)


__all__ = ["Executor", "KinematicExecutor", "run_mission"]
