"""Fig. 11: tracking error of the flown (6-DOF) path against the planned (3-DOF) path.

The paper's measure (Sec. 5.2), read as in docs/reproduction.md (reading A of
``uavcover.tracking``): at each sample, the distance between the planned position
(x_plan, y_plan: the 3-DOF prediction made at the start of the step from the flown state)
and the flown one (x, y), as % of the distance travelled up to that sample (floored at
100 m). (a) over the tau = 6 s mission, its maximum marked, with the paper's 0.35 % and the
other two readings' maxima for reference; (b), beyond the paper, its maximum for each run of
the fig10_11 sweep vs tau (the ``tracking_error_pct`` column), in the paper's scenario only
(scenario 0; the sweep's other scenarios are judged in docs/results.md's claims table).
Reads ``results/fig10_11_tau6_trajectory.csv``, ``..._summary.json`` and ``fig10_11.csv``.
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/fig11.py`

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from figures import common
from uavcover import tracking

log = logging.getLogger("figures")

NAME = "fig11"
EXPERIMENT = "fig10_11"
TAU_S = 6.0
FIXED = {
    "turn_rates": "range",
    "omega_bound_rad_s": common.PAPER_BOUND_RAD_S,
    "cost": "decision",
    "constraint": "energy",
    "power": "maneuver",
}
SWEEP = (common.Series("max of each run", {"sim": "sixdof"}),)
WORST = common.Panel(
    tracking.KEY,
    "max tracking error [% of distance travelled so far]",
    "(b) worst tracking error of each run vs τ",
    y_from_zero=True,
)
PAPER_LABEL = f"paper's worst case, {common.PAPER_TRACKING_ERROR_PCT:g} % (Sec. 5.2)"
YLABEL = "tracking error [% of distance travelled so far]"


def tracking_error(frame: pd.DataFrame) -> pd.DataFrame:
    """Per sample: t_s, the planned-vs-flown distance [m], the distance travelled so far [m]
    and the error as % of it (reading A); ``distance_flown_m`` is the mission's total."""
    x, y = frame["x_m"].to_numpy(float), frame["y_m"].to_numpy(float)
    per_sample = tracking.tracking_error(
        x, y, frame["x_plan_m"].to_numpy(float), frame["y_plan_m"].to_numpy(float)
    )
    flown_m = float(per_sample.distance_m[-1]) if len(x) else 0.0
    if not flown_m > 0:
        raise ValueError(f"{NAME}: the trajectory does not move (distance flown {flown_m} m)")
    data = pd.DataFrame(
        {
            "t_s": frame["t_s"].to_numpy(float),
            "error_m": per_sample.error_m,
            "distance_m": per_sample.distance_m,
            "error_pct": per_sample.pct,
        }
    )
    return data.dropna().reset_index(drop=True).assign(distance_flown_m=flown_m)


def other_readings(frame: pd.DataFrame, summary: dict) -> dict[str, float]:
    """Maxima of readings B and C from the trajectory (C needs the summary's speed and dt)."""
    x, y = frame["x_m"].to_numpy(float), frame["y_m"].to_numpy(float)
    xp, yp = frame["x_plan_m"].to_numpy(float), frame["y_plan_m"].to_numpy(float)
    speed, dt = summary.get("speed_m_s"), summary.get("dt_s")
    if speed is None or dt is None or "omega_cmd_rad_s" not in frame or "psi_rad" not in frame:
        error = tracking.tracking_error(x, y, xp, yp)
        return {tracking.KEY_FINAL_DISTANCE: 100 * error.error_m.max() / error.distance_m[-1]}
    omega = frame["omega_cmd_rad_s"].to_numpy(float)
    psi0 = float(frame["psi_rad"].iat[0])
    found = tracking.summary(x, y, xp, yp, omega, psi0, float(speed), float(dt))
    return {k: found[k] for k in (tracking.KEY_FINAL_DISTANCE, tracking.KEY_OPEN_LOOP)}


def plot_over_time(ax: Axes, data: pd.DataFrame, tau: float, others: dict[str, float]) -> None:
    ax.plot(data["t_s"], data["error_pct"], color="tab:blue", lw=1.0, label="tracking error")
    i = int(data["error_pct"].idxmax())
    t_max, e_max = data.at[i, "t_s"], data.at[i, "error_pct"]
    ax.plot(
        t_max, e_max, "o", color="tab:red", ms=7, label=f"max {e_max:.3f} % at t = {t_max:.1f} s"
    )
    ax.axhline(common.PAPER_TRACKING_ERROR_PCT, color="0.3", ls="--", lw=1.2, label=PAPER_LABEL)
    top = max(e_max, common.PAPER_TRACKING_ERROR_PCT)
    ax.set_ylim(0, 1.25 * top)
    ax.set_xlim(data["t_s"].min(), data["t_s"].max())
    ax.set_xlabel("mission time t [s]")
    ax.set_ylabel(YLABEL)
    ax.set_title(
        f"(a) over the τ = {tau:g} s mission ({data['distance_flown_m'].iat[0]:.0f} m flown)"
    )
    lines = ["other readings (max):"]
    if tracking.KEY_FINAL_DISTANCE in others:
        lines.append(f"÷ final distance flown: {others[tracking.KEY_FINAL_DISTANCE]:.3f} %")
    if tracking.KEY_OPEN_LOOP in others:
        lines.append(f"open-loop 3-DOF plan: {others[tracking.KEY_OPEN_LOOP]:.3f} %")
    ax.text(
        0.02,
        0.97,
        "\n".join(lines),
        transform=ax.transAxes,
        va="top",
        ha="left",
        fontsize=8,
        bbox={"facecolor": "white", "edgecolor": "0.7", "alpha": 0.9},
    )
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)


def plot_sweep(ax: Axes, results: Path, tau: float, e_max: float) -> pd.DataFrame:
    """Panel (b) from fig10_11.csv; a note instead if the sweep CSV is absent."""
    try:
        frame, taus = common.load_sweep(results, EXPERIMENT, FIXED, f"{NAME} ({EXPERIMENT}.csv)")
    except FileNotFoundError as exc:
        log.warning("%s: %s; panel (b) left empty", NAME, exc)
        ax.text(0.5, 0.5, f"no {EXPERIMENT}.csv", ha="center", va="center", transform=ax.transAxes)
        ax.set_title(WORST.title)
        return pd.DataFrame()
    if WORST.column not in frame:
        # a sweep CSV written before the column existed (its max_tracking_error_pct, if any,
        # is another reading); the per-run trajectories are not in results/
        log.warning(
            "%s: %s.csv has no %s column (rerun the sweep); panel (b) left empty",
            NAME,
            EXPERIMENT,
            WORST.column,
        )
        ax.text(
            0.5,
            0.5,
            f"no {WORST.column} in {EXPERIMENT}.csv",
            ha="center",
            va="center",
            transform=ax.transAxes,
        )
        ax.set_title(WORST.title)
        return pd.DataFrame()
    frame = frame.loc[common.scenario_keys(frame) == str(common.PAPER_SCENARIO)]
    points = common.series_points(frame, SWEEP, [WORST.column], f"{NAME} ({EXPERIMENT}.csv)")
    common.plot_vs_tau(ax, points, SWEEP, WORST, taus)
    ax.axhline(common.PAPER_TRACKING_ERROR_PCT, color="0.3", ls="--", lw=1.2, label=PAPER_LABEL)
    at_tau = points.loc[np.isclose(points["tau_s"], tau), WORST.column]
    if len(at_tau):
        ax.plot(
            tau,
            at_tau.iat[0],
            "o",
            mfc="none",
            mec="tab:red",
            ms=12,
            mew=1.5,
            label=f"τ = {tau:g} s (panel a)",
        )
        if abs(at_tau.iat[0] - e_max) > 0.05 * max(e_max, 1e-9):
            log.warning(
                "%s: max tracking error %.4f %% from the trajectory, %.4f %% in %s.csv",
                NAME,
                e_max,
                at_tau.iat[0],
                EXPERIMENT,
            )
    ax.set_ylim(0, 1.25 * max([common.PAPER_TRACKING_ERROR_PCT, *points[WORST.column].dropna()]))
    ax.legend(loc="best", fontsize=8)
    return points


def make(results: Path, out: Path) -> common.FigureOutput:
    """Write fig11.png/.pdf; return the files and the error over time."""
    frame, summary = common.load_mission(results, EXPERIMENT, TAU_S)
    if summary.get("sim", "sixdof") != "sixdof":
        log.warning("%s: the mission was flown on sim=%s; planned == flown", NAME, summary["sim"])
    tau = float(summary.get("tau_s", TAU_S))
    data = tracking_error(frame)
    fig = Figure(figsize=common.TWO_PANELS_IN, layout="constrained")
    ax_time, ax_tau = fig.subplots(1, 2, width_ratios=(1.6, 1))
    plot_over_time(ax_time, data, tau, other_readings(frame, summary))
    plot_sweep(ax_tau, results, tau, float(data["error_pct"].max()))
    fig.suptitle(
        "Fig. 11: tracking error of the flown (6-DOF) path relative to the planned (3-DOF) path\n"
        "distance between the position planned from the flown state at the step's start and "
        "the flown one, as % of the distance travelled so far",
        fontsize=11,
    )
    return common.FigureOutput(common.save(fig, out, NAME), data)


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
