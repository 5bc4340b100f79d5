"""The 6-DOF's envelope and tracking on random command sequences, as docs/sixdof.md section 7.

Missions of 420 s flown with no planner: a new turn-rate command every tau, drawn uniformly
in +-0.3142 rad/s, from the paper's discrete set, uniformly in +-w_max (eq. (3), n_max = 1.5),
or as reversals between +-w_max; 5 seeds each, maxima over the seeds. The tracking error is
the distance from the planner's prediction (the turn model with its roll-in, from the flown
state at each command) at every sample, in metres and as % of the distance flown so far
(the paper's Fig. 11 measure as docs/reproduction.md reads it, the divisor floored at
``tracking.MIN_DISTANCE_M``), and the same once 1 km has been flown.

    .venv/bin/python experiments/sixdof_envelope.py      # prints the markdown table
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from uavcover.params import PAPER_DISCRETE_SET_RAD_S, Vehicle  # noqa: E402
from uavcover.sixdof import SixDofAircraft  # noqa: E402
from uavcover.tracking import MIN_DISTANCE_M  # noqa: E402

V = Vehicle().speed_m_s
W_MAX = Vehicle().omega_max_rad_s
H, DT, DURATION_S, SEEDS = 121.92, 0.1, 420.0, 5
CASES = (
    ("U(+-0.3142)", 2.0),
    ("U(+-0.3142)", 6.0),
    ("U(+-0.3142)", 10.0),
    ("discrete set", 6.0),
    ("U(+-w_max)", 6.0),
    ("U(+-w_max)", 10.0),
    ("reversals +-w_max", 2.0),
    ("reversals +-w_max", 6.0),
)


def commands(kind: str, n: int, rng: np.random.Generator) -> np.ndarray:
    if kind == "U(+-0.3142)":
        return rng.uniform(-0.3142, 0.3142, n)
    if kind == "discrete set":
        return rng.choice(PAPER_DISCRETE_SET_RAD_S, n)
    if kind == "U(+-w_max)":
        return rng.uniform(-W_MAX, W_MAX, n)
    return W_MAX * np.where(np.arange(n) % 2 == 0, 1.0, -1.0)


def fly(kind: str, tau: float, seed: int) -> dict[str, float]:
    rng = np.random.default_rng(seed)
    aircraft = SixDofAircraft(V, H, tau_s=tau)
    aircraft.start(10.0, 10.0, math.radians(45.0))
    steps = int(round(tau / DT))
    omega_now, flown, worst = 0.0, 0.0, dict.fromkeys(("dz", "dv", "beta", "n", "bank"), 0.0)
    err_m, err_pct, late_pct = 0.0, 0.0, 0.0
    for omega in commands(kind, int(DURATION_S / tau), rng):
        x0, y0, psi0 = aircraft.state[0], aircraft.state[1], aircraft.course_rad
        px, py, _, _ = aircraft.turn_model.propagate(x0, y0, psi0, omega, DT, steps, omega_now)
        out = aircraft.fly(float(omega), tau, DT)
        omega_now = float(out["omega_ref_rad_s"][-1])
        x, y = np.concatenate(([x0], out["x_m"])), np.concatenate(([y0], out["y_m"]))
        so_far = flown + np.cumsum(np.hypot(np.diff(x), np.diff(y)))
        flown = float(so_far[-1])
        err = np.hypot(out["x_m"] - px, out["y_m"] - py)
        err_m = max(err_m, float(err.max()))
        pct = 100.0 * err / np.maximum(so_far, MIN_DISTANCE_M)
        err_pct = max(err_pct, float(np.max(pct)))
        if flown > 1000.0:
            late_pct = max(late_pct, float(np.max(pct)))
        worst["dz"] = max(worst["dz"], float(np.max(np.abs(out["z_m"] - H))))
        worst["dv"] = max(worst["dv"], float(np.max(np.abs(out["airspeed_m_s"] - V))))
        worst["beta"] = max(worst["beta"], math.degrees(np.max(np.abs(out["beta_rad"]))))
        worst["n"] = max(worst["n"], float(np.max(out["load_factor_peak"])))
        worst["bank"] = max(worst["bank"], math.degrees(np.max(np.abs(out["bank_peak_rad"]))))
    return {**worst, "err_m": err_m, "err_pct": err_pct, "late_pct": late_pct}


def main() -> None:
    print(
        "| commands | tau [s] | max n | max bank [deg] | max dz [m] | max dV [m/s] "
        "| max beta [deg] | max err [m] | max err [% of distance so far] | the same after 1 km |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for kind, tau in CASES:
        runs = [fly(kind, tau, seed) for seed in range(SEEDS)]
        m = {k: max(r[k] for r in runs) for k in runs[0]}
        print(
            f"| {kind} | {tau:g} | {m['n']:.3f} | {m['bank']:.1f} | {m['dz']:.2f} | "
            f"{m['dv']:.2f} | {m['beta']:.1f} | {m['err_m']:.2f} | {m['err_pct']:.3f} | "
            f"{m['late_pct']:.3f} |"
        )


if __name__ == "__main__":
    main()
