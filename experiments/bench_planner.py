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

    field_missions(machine)


FIELD_AREA_KM2 = (0.5, 1.5)
"""The shipped fields timed by ``field_missions``: those of about 1 km^2."""


def field_missions(machine: dict) -> None:
    """Each planner on each shipped field of about 1 km^2, planned and flown on the
    kinematic model (issue 10's target: <= 2 s wall): median and worst over the fields."""
    from hydra import compose, initialize_config_dir

    from uavcover.cli import CONF_DIR, run_mission_from_config
    from uavcover.config import register_configs
    from uavcover.regions import FIELDS_DIR, load_area

    register_configs()
    fields = []
    for path in sorted(FIELDS_DIR.glob("*.geojson")):
        area_km2 = load_area(path.stem).region.area / 1e6
        if FIELD_AREA_KM2[0] <= area_km2 <= FIELD_AREA_KM2[1]:
            fields.append(path.stem)
    for planner in ("rhc", "boustrophedon", "spiral"):
        walls = {}
        for name in fields:
            overrides = [
                f"region={name}",
                f"planner={planner}",
                "sim=kinematic",
                "turn_rates.bound_rad_s=0.3142",
            ]
            with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
                cfg = compose(config_name="config", overrides=overrides)
            best = []
            for _ in range(2):  # the better of two: the machine is shared
                t0 = time.perf_counter()
                run_mission_from_config(cfg)
                best.append(time.perf_counter() - t0)
            walls[name] = min(best)
        worst = max(walls, key=walls.get)
        emit(
            "field_1km2_kinematic_wall",
            statistics.median(walls.values()),
            "s",
            planner=planner,
            fields=len(walls),
            max=round(walls[worst], 4),
            slowest=worst,
            target="<= 2 s",
            **machine,
        )


if __name__ == "__main__":
    main()
