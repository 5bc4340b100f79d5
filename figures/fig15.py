"""Fig. 15: actual mission duration vs tau of the time-constraint planner, maneuver power.

The time-constraint planner budgets T_f = 420 s while the battery drains at the maneuver's
power, so its missions end early (Sec. 5.3.3); the energy-constraint planner is the second
series. Held fixed: range +-0.3142 rad/s, decision term, maneuver-dependent power.
Reads ``results/fig14_15.csv``.

What is drawn, per series and tau, over the scenarios the sweep flew (``scenario_index``;
0 is the paper's Sec. 5 entry, the others draw entry point and heading at random): the
median as a line with markers, the 10th-90th percentile as a shaded band, and the paper's
scenario on top as a thin dashed line with small markers in the series' colour. With one
scenario per tau (older results, no ``scenario_index``) it is one line per series.
The dashed grey line is T_f = 420 s.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/fig15.py`

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from figures import common
from figures.fig14 import EXPERIMENT, FIXED, HELD

NAME = "fig15"
SERIES = (
    common.Series(
        f"time constraint (plans for T_f = {common.NOMINAL_DURATION_S:g} s)",
        {"constraint": "time"},
    ),
    common.Series("energy constraint", {"constraint": "energy"}),
)
DURATION = common.Panel("duration_s", "actual mission duration [s]", "", y_from_zero=True)


def y_limits(points: pd.DataFrame) -> tuple[float, float]:
    """Bottom and top of the duration axis [s]: every median, band edge and paper value,
    and T_f, with a margin; the shortfall below T_f is what matters here."""
    columns = [DURATION.column, *common.band_columns(DURATION.column)]
    columns += [common.paper_column(DURATION.column)]
    values = points.reindex(columns=columns).to_numpy(float).ravel()
    values = [common.NOMINAL_DURATION_S, *values[np.isfinite(values)]]
    return max(0.0, 0.8 * min(values)), 1.05 * max(values)


def make(results: Path, out: Path) -> common.FigureOutput:
    """Write fig15.png/.pdf; return the files, the plotted points and the figure."""
    what = f"{NAME} ({EXPERIMENT}.csv)"
    frame, taus = common.load_sweep(results, EXPERIMENT, FIXED, what)
    points = common.series_points(frame, SERIES, [DURATION.column], what)
    fig = Figure(figsize=common.ONE_PANEL_IN, layout="constrained")
    ax = fig.subplots()
    entries = common.plot_vs_tau(ax, points, SERIES, DURATION, taus)
    nominal = ax.axhline(
        common.NOMINAL_DURATION_S,
        color="0.3",
        ls="--",
        lw=1.2,
        label=f"T_f = {common.NOMINAL_DURATION_S:g} s (nominal, constant power)",
    )
    ax.set_ylim(*y_limits(points))
    caption = common.spread_caption(points)
    if caption:  # several scenarios: a legend below, as Figs. 12-14 have
        rows = [*entries, [(nominal, nominal.get_label())]]
        common.legend_below(fig, rows, caption.replace("; ", ";\n"), 8)
    else:
        ax.legend(loc="lower right", fontsize=9)
    fig.suptitle(
        "Fig. 15: actual mission duration with maneuver-dependent power\n"
        f"{HELD}; {common.sims_text(frame)}",
        fontsize=10,
    )
    return common.FigureOutput(common.save(fig, out, NAME), points, fig)


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
