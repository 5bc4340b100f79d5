"""Real-time factor of the 6-DOF Navion executor against JSBSim's c172x, on one core.

Run as ``python experiments/bench_sixdof.py``.  Prints one JSON line per figure:

* ``sixdof_rtf``: simulated seconds per wall second of :class:`SixDofAircraft` flying a 420 s
  mission as 70 calls of ``fly(omega, 6 s, 0.1 s)`` with random turn-rate commands in
  +-0.3142 rad/s (RK4 at 100 Hz, autopilots in the loop), after a warm-up call that triggers
  (or loads) the numba compilation;
* ``sixdof_mission_wall_s``: the wall time of that 420 s mission;
* ``jsbsim_c172x_rtf``: JSBSim's c172x (the model shipped with the ``jsbsim`` package) trimmed
  in level flight at 400 ft and flown by ``fdm.run()`` at 120 Hz for the same 420 s, its
  autopilot-free open loop (JSBSim's Python API never sleeps: it has no real-time mode);
* ``sixdof_over_jsbsim_rtf_ratio``: the first over the third (target >= 1).

Each figure is the best of ``--repeats`` runs (default 3), the usual way to time on a shared
machine.  Requires the optional ``jsbsim`` package (``pip install jsbsim``).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import tempfile
import time

import numpy as np

from uavcover.sixdof import SixDofAircraft

MISSION_S = 420.0
TAU_S = 6.0
DT_S = 0.1
SPEED_M_S = 14.2405
JSBSIM_HZ = 120.0


def _pin_one_core() -> None:
    if hasattr(os, "sched_setaffinity"):
        try:
            os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
        except OSError:
            pass


def sixdof_mission_wall_s(seed: int) -> float:
    """Wall time [s] of one 420 s mission of random commands on the 6-DOF executor."""
    rng = np.random.default_rng(seed)
    aircraft = SixDofAircraft(SPEED_M_S, tau_s=TAU_S)
    aircraft.start(10.0, 10.0, math.radians(45.0))
    aircraft.fly(0.0, DT_S, DT_S)  # warm-up: numba compile / cache load, not timed
    aircraft.start(10.0, 10.0, math.radians(45.0))
    commands = rng.uniform(-0.3142, 0.3142, int(round(MISSION_S / TAU_S)))
    t0 = time.perf_counter()
    for omega in commands:
        aircraft.fly(float(omega), TAU_S, DT_S)
    return time.perf_counter() - t0


def jsbsim_wall_s() -> float:
    """Wall time [s] of 420 s of JSBSim c172x in trimmed level flight at 120 Hz.

    Run in a temporary working directory: the c172x's output directive writes
    JSBout172B.csv into the working directory when the model loads, before
    ``disable_output`` can stop it, so it must not be the repository's."""
    old = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="bench-jsbsim-") as tmp:
        os.chdir(tmp)
        try:
            return _jsbsim_wall_s()
        finally:
            os.chdir(old)


def _jsbsim_wall_s() -> float:
    import jsbsim

    jsbsim.FGJSBBase().debug_lvl = 0  # no banner, no console output
    fdm = jsbsim.FGFDMExec(None)  # None: the aircraft shipped with the package
    fdm.set_debug_level(0)
    if not fdm.load_model("c172x"):
        raise RuntimeError("JSBSim could not load c172x")
    fdm["ic/h-sl-ft"] = 400.0
    fdm["ic/vc-kts"] = 90.0
    fdm["ic/psi-true-deg"] = 45.0
    fdm["ic/gamma-deg"] = 0.0
    fdm.disable_output()  # no file I/O in the timed loop (the header is already written)
    fdm.set_dt(1.0 / JSBSIM_HZ)
    fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    fdm["fcs/mixture-cmd-norm"] = 0.87
    fdm["simulation/do_simple_trim"] = 1  # level-flight trim
    n = int(round(MISSION_S * JSBSIM_HZ))
    t0 = time.perf_counter()
    for _ in range(n):
        fdm.run()
    wall = time.perf_counter() - t0
    if abs(fdm.get_sim_time() - MISSION_S) > 1.0:
        raise RuntimeError(f"JSBSim ran {fdm.get_sim_time()} s, not {MISSION_S} s")
    return wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    _pin_one_core()

    ours = min(sixdof_mission_wall_s(seed) for seed in range(args.repeats))
    theirs = min(jsbsim_wall_s() for _ in range(args.repeats))
    rtf_ours = MISSION_S / ours
    rtf_theirs = MISSION_S / theirs
    for name, value, unit in (
        ("sixdof_rtf", rtf_ours, "sim_s_per_wall_s"),
        ("sixdof_mission_wall_s", ours, "s"),
        ("jsbsim_c172x_rtf", rtf_theirs, "sim_s_per_wall_s"),
        ("sixdof_over_jsbsim_rtf_ratio", rtf_ours / rtf_theirs, "ratio"),
    ):
        print(json.dumps({"benchmark": name, "value": round(value, 4), "unit": unit}))


if __name__ == "__main__":
    main()
