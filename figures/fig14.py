"""Fig. 14: time vs energy constraint, (a) coverage and (b) exit distance vs tau.

Held fixed (Sec. 5.3.3): range +-0.3142 rad/s, decision term, maneuver-dependent power.
Reads ``results/fig14_15.csv``.

What is drawn, per series and tau, over the scenarios the sweep flew (``scenario_index``;
0 is the paper's Sec. 5 entry, the others draw entry point and heading at random): the
median as a line with markers, the 10th-90th percentile as a shaded band, and the paper's
scenario on top as a thin dashed line with small markers in the series' colour. With one
scenario per tau (older results, no ``scenario_index``) it is one line per series.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/fig14.py`

from figures import common

NAME = "fig14"
EXPERIMENT = "fig14_15"
FIXED = {
    "turn_rates": "range",
    "omega_bound_rad_s": common.PAPER_BOUND_RAD_S,
    "cost": "decision",
    "power": "maneuver",
}
SERIES = (
    common.Series("time constraint", {"constraint": "time"}),
    common.Series("energy constraint", {"constraint": "energy"}),
)
HELD = (
    f"{common.range_label(common.PAPER_BOUND_RAD_S)}, with decision term, maneuver-dependent power"
)


def make(results: Path, out: Path) -> common.FigureOutput:
    """Write fig14.png/.pdf; return the files, the plotted points and the figure."""
    return common.tau_comparison(
        results,
        out,
        name=NAME,
        experiment=EXPERIMENT,
        fixed=FIXED,
        series=SERIES,
        title="Fig. 14: time vs energy constraint",
        held=HELD,
    )


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
