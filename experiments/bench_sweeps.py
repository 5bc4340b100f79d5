"""Sweep speed (issues 4 and 11): `make reproduce` from an empty cache and fully cached, the
speed-up of a sweep on 2 jobs over 1 (beside what 2 bare processes reach on the same
missions, and split into the sweep's start-up and the span its jobs share), and the 6-DOF
missions per second per core. One JSON line per figure; run by
`make bench`.

Everything runs in a temporary folder, so the committed results are not touched.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PY = sys.executable
UAVCOVER = str(Path(PY).with_name("uavcover"))


def emit(name: str, value: float, unit: str, **extra) -> None:
    print(
        json.dumps({"benchmark": name, "value": round(value, 3), "unit": unit, **extra}), flush=True
    )


SCENARIOS = 4
"""Scenarios per job in the 2-over-1 sweeps: 108 and 72 runs, a sweep long enough that the
two launches' fixed start-up (~4 s: Hydra, the imports, numba's cache, the workers) does not
hide what the launcher does per run; a figure's own sweep is 540-1,080 runs."""


def timed(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=REPO, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def flying(sweep_dir: Path, launched: float) -> tuple[float, float]:
    """A finished sweep's start-up, from ``launched`` (``time.time()``) to its first job's
    start, and its flying span, from that start to its last row [s]: the span is what the
    workers share; the start-up (Hydra, the imports, the workers, numba's cache) and the
    table at the end are paid once whatever the number of jobs."""
    from uavcover.sweep import SweepState

    state = SweepState(sweep_dir)
    first = min(float(s["t"]) for s in state.started())
    return first - launched, state.rows_path.stat().st_mtime - first


def _missions(tau: float) -> float:
    """Wall time of three 6-DOF paper missions in this process [s]."""
    from uavcover.params import PlannerSettings, RhcSettings, Scenario
    from uavcover.planner import run_mission
    from uavcover.sixdof import SixDofAircraft

    sc = Scenario(settings=PlannerSettings(rhc=RhcSettings(tau_s=tau), range_bound_rad_s=0.3142))
    t0 = time.perf_counter()
    for _ in range(3):
        run_mission(sc, SixDofAircraft(speed_m_s=sc.vehicle.speed_m_s, tau_s=tau))
    return time.perf_counter() - t0


def parallel_ceiling() -> float:
    """Speed-up of the same missions in 2 warm processes over 1: what this machine allows
    for this workload, with no launcher at all (the reference for the sweep's speed-up)."""
    from multiprocessing import get_context

    _missions(6.0)  # warm
    t0 = time.perf_counter()
    _missions(6.0)
    _missions(5.0)
    serial = time.perf_counter() - t0
    with get_context("fork").Pool(2) as pool:
        pool.map(_missions, [2.0, 3.0])  # warm both workers
        t0 = time.perf_counter()
        pool.map(_missions, [6.0, 5.0])
        parallel = time.perf_counter() - t0
    return serial / parallel


def main(argv: list[str] | None = None) -> None:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--no-reproduce",
        action="store_true",
        help="skip the two whole `make reproduce` runs (~15 min): the per-core and 2-over-1 "
        "figures only",
    )
    args = parser.parse_args(argv)
    cpus = os.cpu_count()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if not args.no_reproduce:
            reproduce_walls(tmp, cpus)
        speedups(tmp, cpus)


def reproduce_walls(tmp: Path, cpus: int | None) -> None:
    """``make reproduce`` into an empty folder, then again with everything cached. The
    committed tables of the experiments ``make reproduce`` leaves as they are (the wind
    sweeps, ``make reproduce-wind``) are copied in first, as a clone has them: the figures
    drawn from them would fail without."""
    import shutil

    sys.path.insert(0, str(REPO / "experiments"))
    from reproduce import EXPERIMENTS

    (tmp / "results").mkdir(parents=True, exist_ok=True)
    for table in sorted((REPO / "results").glob("*")):
        stem = table.name.split(".")[0].removesuffix("_paths")
        if table.is_file() and table.suffix in (".csv", ".json") and stem not in EXPERIMENTS:
            if not table.name.startswith((".", "fig10_11_")):
                shutil.copy2(table, tmp / "results" / table.name)
    cmd = [
        PY,
        "experiments/reproduce.py",
        "--results",
        str(tmp / "results"),
        "--figures",
        str(tmp / "figures"),
        "--report",
        str(tmp / "results.md"),
    ]
    emit("reproduce_empty_cache_wall", timed(cmd), "s", target="<= 300 s", cpus=cpus)
    emit("reproduce_cached_wall", timed(cmd), "s", target="<= 15 s", cpus=cpus)


def speedups(tmp: Path, cpus: int | None) -> None:
    """6-DOF missions per second per core, 2 bare processes over 1, and sweeps on 2 jobs
    over 1 job (fig12 and fig14_15 at ``SCENARIOS`` scenarios per job, each timed twice in
    the order ``SPEEDUP_ORDER``); for each, the sweeps' mean start-up and the speed-up of
    their flying spans alone (``flying``)."""
    _missions(6.0)  # warm: the first missions in a process load numba's cache
    per_core = 3.0 / min(_missions(6.0) for _ in range(2))
    emit("sixdof_missions_per_s_per_core", per_core, "1/s", tau_s=6.0, cpus=cpus)
    emit("bare_processes_speedup_2_over_1", parallel_ceiling(), "x", cpus=cpus)
    for experiment, runs in (("fig12", 27 * SCENARIOS), ("fig14_15", 18 * SCENARIOS)):
        walls: dict[int, list[float]] = {1: [], 2: []}
        spans: dict[int, list[float]] = {1: [], 2: []}
        startups: list[float] = []
        for k, jobs in enumerate(SPEEDUP_ORDER):  # 1, 2, 2, 1: a drift in the machine's
            out = tmp / f"{experiment}_jobs{jobs}_{k}"  # speed weighs on both alike
            launched = time.time()
            walls[jobs].append(
                timed(
                    [
                        UAVCOVER,
                        "-m",
                        f"experiment={experiment}",
                        f"scenario.count={SCENARIOS}",
                        f"hydra.launcher.n_jobs={jobs}",
                        f"results_dir={out}",
                        f"hydra.sweep.dir={out / 'multirun'}",
                    ]
                )
            )
            startup, span = flying(out / "multirun", launched)
            startups.append(startup)
            spans[jobs].append(span)
        pairs = [one / two for one, two in zip(walls[1], walls[2], strict=True)]  # adjacent
        emit(f"sweep_{experiment}_wall_1_job", sum(walls[1]) / len(walls[1]), "s", runs=runs)
        emit(f"sweep_{experiment}_wall_2_jobs", sum(walls[2]) / len(walls[2]), "s", runs=runs)
        emit(
            f"sweep_{experiment}_speedup_2_over_1_jobs",
            sum(walls[1]) / sum(walls[2]),
            "x",
            target=">= 1.8",
            pairs=[round(p, 3) for p in pairs],
            cpus=cpus,
        )
        emit(f"sweep_{experiment}_startup", sum(startups) / len(startups), "s", runs=runs)
        emit(
            f"sweep_{experiment}_flying_speedup_2_over_1_jobs",
            sum(spans[1]) / sum(spans[2]),
            "x",
            note="first job's start to last row: the part of the sweep the jobs share",
            cpus=cpus,
        )


SPEEDUP_ORDER = (1, 2, 2, 1)
"""The sweeps timed for a 2-over-1 speed-up, in this order: each one-job sweep beside a
two-job one, and the pairs' middle at the same moment, so that the machine's speed drifting
during the run (a shared machine's per-core speed moved by 20 % from one sweep to the next)
weighs on both sides alike. The speed-up is the ratio of the sums; ``pairs`` gives the two
adjacent pairs' ratios."""


if __name__ == "__main__":
    main()
