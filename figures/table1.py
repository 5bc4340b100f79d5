"""Table 1: the vehicle, battery and sensor properties, with the quantities derived from them.

Values come from ``uavcover.params`` (the numbers the runs use), not from a results CSV;
``--results`` is accepted for a uniform command line and not read. Writes
``table1.md`` and ``table1.csv`` (columns: quantity, value, unit, source).
"""

from __future__ import annotations

import logging
import math
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `python figures/table1.py`

import pandas as pd

from figures import common
from uavcover.params import PAPER_SQUARE_SIDE_M, Battery, PlannerSettings, Sensor, Vehicle

log = logging.getLogger("figures")

NAME = "table1"
PAPER_AREA_M2 = 598_100.0
"""Maximum straight-and-level coverage, Sec. 5 [m^2]."""


def table() -> pd.DataFrame:
    """Table 1 and the derived quantities, one row each."""
    vehicle, battery, sensor = Vehicle(), Battery(), Sensor()
    duration_s = PlannerSettings().duration_s  # T_f of the time constraint
    speed_check = PAPER_AREA_M2 / (2 * sensor.radius_m * duration_s)
    if not math.isclose(vehicle.speed_m_s, speed_check, rel_tol=1e-4):
        log.warning(
            "%s: v = %g m/s, but 598,100 m^2 / (2 r T_f) = %g m/s",
            NAME,
            vehicle.speed_m_s,
            speed_check,
        )
    rows = [
        ("Oswald efficiency e", vehicle.oswald_e, "-", "Table 1"),
        ("motor efficiency", battery.motor_efficiency, "-", "Table 1"),
        ("max load factor n_max", vehicle.n_max, "-", "Table 1"),
        ("electric charge", battery.capacity_mah, "mAh", "Table 1"),
        ("voltage", battery.voltage_v, "V", "Table 1"),
        ("camera footprint radius r", sensor.radius_m, "m", "Table 1"),
        ("nominal mission duration T_f", duration_s, "s", "Sec. 5.3.3 (stated)"),
        ("region side", PAPER_SQUARE_SIDE_M, "m", "derived: sqrt(598,100 m^2), Sec. 5"),
        ("speed v", vehicle.speed_m_s, "m/s", "derived: 598,100 m^2 / (2 r T_f)"),
        (
            "usable energy E_total",
            battery.usable_energy_j,
            "J",
            "derived: charge x voltage x 3600 s/h x motor efficiency",
        ),
        (
            "level-flight power P_level",
            vehicle.level_power_w,
            "W",
            "derived: E_total / T_f, the vehicle's level power at v",
        ),
        (
            "max turn rate w_max",
            vehicle.omega_max_rad_s,
            "rad/s",
            "derived: g sqrt(n_max^2 - 1) / v, eq. (3)",
        ),
        ("minimum turn radius", vehicle.min_turn_radius_m, "m", "derived: v / w_max"),
    ]
    return pd.DataFrame(rows, columns=["quantity", "value", "unit", "source"])


def to_markdown(frame: pd.DataFrame) -> str:
    lines = [
        "# Table 1: properties of the vehicle for simulation, and derived quantities",
        "",
        "| quantity | value | unit | source |",
        "|---|---:|---|---|",
    ]
    lines += [
        f"| {r.quantity} | {r.value:,.6g} | {r.unit} | {r.source} |" for r in frame.itertuples()
    ]
    return "\n".join(lines) + "\n"


def make(results: Path, out: Path) -> common.FigureOutput:
    """Write table1.md and table1.csv; return the files and the table."""
    frame = table()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    md, csv = out / f"{NAME}.md", out / f"{NAME}.csv"
    md.write_text(to_markdown(frame))
    frame.to_csv(csv, index=False)
    return common.FigureOutput([md, csv], frame)


def main(argv: Sequence[str] | None = None) -> common.FigureOutput:
    return common.run_cli(make, __doc__, argv)


if __name__ == "__main__":
    main()
