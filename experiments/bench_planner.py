"""Planner speed (issue 2's targets): time per candidate evaluation, and a whole mission.

Prints one JSON line per figure. Run with ``make bench``; never asserted in tests.
"""

from __future__ import annotations

import json
import os
import statistics
import time

import numpy as np

from uavcover import planner as planner_mod
from uavcover.params import PlannerSettings, RhcSettings, Scenario
from uavcover.planner import run_mission


def emit(name: str, value: float, unit: str, **extra) -> None:
    print(json.dumps({"benchmark": name, "value": round(value, 6), "unit": unit, **extra}))


def candidate_times(tau_s: float) -> list[float]:
    """Wall time of every candidate evaluation of the paper mission at ``tau_s`` [s]."""
    times: list[float] = []
    original = planner_mod.Planner.evaluate

    def timed(self, *args, **kwargs):
        t0 = time.perf_counter()
        out = original(self, *args, **kwargs)
        times.append(time.perf_counter() - t0)
        return out

    planner_mod.Planner.evaluate = timed
    try:
        run_mission(Scenario(settings=PlannerSettings(rhc=RhcSettings(tau_s=tau_s))))
    finally:
        planner_mod.Planner.evaluate = original
    return times


def main() -> None:
    machine = {"cpus": os.cpu_count()}
    for tau in (2.0, 6.0):
        t = np.asarray(candidate_times(tau)) * 1e3
        emit(
            "candidate_eval_median",
            float(np.median(t)),
            "ms",
            tau_s=tau,
            n=len(t),
            target="<= 0.5 ms",
            **machine,
        )
        emit(
            "candidate_eval_p95", float(np.percentile(t, 95)), "ms", tau_s=tau, n=len(t), **machine
        )
    scenario = Scenario(settings=PlannerSettings(rhc=RhcSettings(tau_s=2.0)))
    run_mission(scenario)  # warm imports and caches
    walls = []
    for _ in range(5):
        t0 = time.perf_counter()
        run_mission(scenario)
        walls.append(time.perf_counter() - t0)
    emit(
        "paper_mission_tau2_kinematic_wall",
        statistics.median(walls),
        "s",
        repeats=5,
        min=round(min(walls), 4),
        target="<= 1.5 s",
        **machine,
    )

    from uavcover.sixdof import SixDofAircraft

    scenario = Scenario(settings=PlannerSettings(rhc=RhcSettings(tau_s=6.0)))
    walls = []
    for _ in range(3):
        t0 = time.perf_counter()  # the aircraft's set-up (trim, gain design) counts too
        run_mission(scenario, SixDofAircraft(speed_m_s=scenario.vehicle.speed_m_s, tau_s=6.0))
        walls.append(time.perf_counter() - t0)
    emit(
        "paper_mission_tau6_sixdof_wall",
        statistics.median(walls),
        "s",
        repeats=3,
        min=round(min(walls), 4),
        target="<= 2 s",
        **machine,
    )


if __name__ == "__main__":
    main()
