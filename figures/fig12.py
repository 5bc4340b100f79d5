"""Fig. 12: discrete set vs range of turn rates, (a) coverage and (b) exit distance vs tau.

Held fixed (Sec. 5.3.1): no decision term, time constraint (T_f = 420 s), constant power.
Beside the paper's range +-0.3142 rad/s, the eq. (3) range +-0.770 rad/s is an extra series
(docs/reproduction.md, reading 1). Reads ``results/fig12.csv``.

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

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/fig12.py`

from figures import common

NAME = "fig12"
EXPERIMENT = "fig12"
FIXED = {"cost": "no_decision", "constraint": "time", "power": "constant"}
SERIES = (
    common.Series(common.discrete_label(), {"turn_rates": "discrete"}),
    common.Series(
        common.range_label(common.PAPER_BOUND_RAD_S),
        {"turn_rates": "range", "omega_bound_rad_s": common.PAPER_BOUND_RAD_S},
    ),
    common.Series(
        common.range_label(common.EQ3_BOUND_RAD_S),
        {"turn_rates": "range", "omega_bound_rad_s": common.EQ3_BOUND_RAD_S},
    ),
)


def make(results: Path, out: Path) -> common.FigureOutput:
    """Write fig12.png/.pdf; return the files, the plotted points and the figure."""
    return common.tau_comparison(
        results,
        out,
        name=NAME,
        experiment=EXPERIMENT,
        fixed=FIXED,
        series=SERIES,
        title="Fig. 12: discrete set vs range of turn rates",
        held=f"without decision term, time constraint (T_f = {common.NOMINAL_DURATION_S:g} s), "
        "constant power",
    )


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
