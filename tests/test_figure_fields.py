"""The field benchmark: its figure reads only committed files (results/fields.csv and
results/fields_paths.json), its report section's numbers, the coverage upper bound, and the
sweep over every shipped field by name."""

import json
import math
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

sys.path.insert(0, str(REPO))

from experiments import report  # noqa: E402
from figures import fields  # noqa: E402
from uavcover.params import ParameterError  # noqa: E402
from uavcover.regions import FIELDS_DIR, load_area, named_regions, resolve  # noqa: E402

BUDGET_J = 79120.8
LEVEL_W = 188.383  # eq. (13) at Table 1's values, the brief's reference number
SPEED = 14.2405
R = 50.0
BIG, SMALL = 1.0e6, 2.0e5  # areas to cover [m^2]: the bound is < 100 % on BIG only

# field, planner: coverage %, end reason, energy left [% of budget], no-fly violation [m]
RUNS = {
    ("big_field", "rhc"): (50.0, "exit", 10.0, 0.0),
    ("big_field", "boustrophedon"): (55.0, "exit", 2.0, 0.0),
    ("big_field", "spiral"): (58.0, "energy", 0.0, 0.0),  # more, but not at the exit
    ("small_field", "rhc"): (90.0, "exit", 10.0, 2.0),  # entered a no-fly zone
    ("small_field", "boustrophedon"): (99.5, "max_steps", 20.0, 0.0),
    ("small_field", "spiral"): (80.0, "exit", 8.0, 0.0),
}
AREAS = {"big_field": BIG, "small_field": SMALL}


def fake_results(tmp_path, clearance=True):
    results = tmp_path / "results"
    results.mkdir()
    rows, runs = [], {}
    for k, ((field, planner), (cov, end, left, bad)) in enumerate(RUNS.items()):
        key = f"{field}_{planner}"
        x = np.linspace(10, 900, 40)
        runs[key] = {
            "x_m": list(x),
            "y_m": list(100.0 + 150 * (k % 3) + 0 * x),
            "region_wkt": "POLYGON ((0 0, 1000 0, 1000 1000, 0 1000, 0 0), "
            "(400 400, 450 400, 450 450, 400 450, 400 400))",
            "no_fly_wkt": "POLYGON ((600 600, 700 600, 700 700, 600 700, 600 600))"
            if field == "big_field"
            else "",
            "camera_radius_m": R,
        }
        rows.append(
            {
                "experiment": "fields",
                "run_key": key,
                "status": "ok",
                "error": "",
                "region": field,
                "planner": planner,
                "sim": "sixdof",
                "constraint": "energy",
                "power": "maneuver",
                "omega_bound_rad_s": 0.3142,
                "power_law": "simplified",
                "tau_s": 6.0,
                "coverage_pct": cov,
                "region_area_m2": AREAS[field],
                "camera_radius_m": R,
                "exit_distance_m": 40.0 if end == "exit" else 300.0,
                "exit_x_m": 0.0,
                "exit_y_m": 1000.0,
                "origin_lon_deg": 13.0,
                "origin_lat_deg": 52.0,
                "end_reason": end,
                "duration_s": 400.0,
                "energy_budget_j": BUDGET_J,
                "energy_left_j": BUDGET_J * left / 100.0,
                "energy_used_j": BUDGET_J * (1 - left / 100.0),
                "speed_m_s": SPEED,
                "no_fly_violation_m": bad,
                **({"no_fly_clearance_m": 12.5 - bad if field == "big_field" else np.nan}),
            }
        )
    rows.append({**rows[0], "status": "failed", "error": "boom", "coverage_pct": np.nan})
    frame = pd.DataFrame(rows)
    if not clearance:
        frame = frame.drop(columns="no_fly_clearance_m")
    frame.to_csv(results / "fields.csv", index=False)
    (results / "fields_paths.json").write_text(json.dumps({"tolerance_m": 0.1, "runs": runs}))
    return results


def bound(area_m2: float) -> float:
    d = BUDGET_J / LEVEL_W * SPEED  # 420 s of level flight
    return min(100.0, 100.0 * (2 * R * d + math.pi * R**2) / area_m2)


def cells(text: str, *first: str) -> list[str]:
    """The cells of the one table line that starts with the cells ``first``."""
    (line,) = [ln for ln in text.splitlines() if ln.startswith(f"| {' | '.join(first)} |")]
    return [c.strip() for c in line.strip("|").split("|")]


def test_fields_figure_from_the_table_and_the_paths_file_alone(tmp_path):
    results = fake_results(tmp_path)
    assert not (results / "runs").exists()
    out = fields.make(results, tmp_path)
    assert [p.name for p in out.files] == ["fields.png", "fields.pdf"]
    assert all(p.stat().st_size > 10_000 for p in out.files)
    assert len(out.data) == 6  # the failed row is left out
    best = out.data[out.data["best"]].set_index("region")["planner"].to_dict()
    assert best == {"big_field": "boustrophedon", "small_field": "spiral"}
    got = out.data.set_index(["region", "planner"])["bound_pct"]
    assert got["big_field", "rhc"] == pytest.approx(bound(BIG), abs=1e-3)
    assert got["small_field", "spiral"] == 100.0


def test_coverage_bound_on_a_huge_and_a_tiny_field():
    row = {"camera_radius_m": R, "energy_budget_j": BUDGET_J, "speed_m_s": SPEED}
    d = 420.0 * SPEED
    assert fields.level_flight_distance_m(row) == pytest.approx(d, rel=1e-5)
    huge = 1.0e8
    want = 100.0 * (2 * R * d + math.pi * R**2) / huge
    assert fields.coverage_bound_pct({**row, "region_area_m2": huge}) == pytest.approx(
        want, rel=1e-5
    )
    assert fields.coverage_bound_pct({**row, "region_area_m2": 1.0e4}) == 100.0


def test_the_report_section_computes_gaps_and_counts_from_the_table(tmp_path):
    results = fake_results(tmp_path)
    text = "\n".join(report.fields_section(report.load(results, "fields")))
    assert "![Fields](../figures/fields.png)" in text
    assert "each flew 2 real field boundaries" in text and "on the 6-DOF" in text
    assert "E_total = 79,120.8 J" in text and "rhc at tau = 6 s" in text
    gap = {
        p: np.mean([bound(AREAS[f]) - RUNS[f, p][0] for f in AREAS])
        for p in ("rhc", "boustrophedon", "spiral")
    }
    at_exit = {p: sum(RUNS[f, p][1] == "exit" for f in AREAS) for p in gap}
    spare = {p: sum(RUNS[f, p][2] > 5 and RUNS[f, p][0] < 99 for f in AREAS) for p in gap}
    for p in gap:
        row = cells(text, p)
        mean_cov = np.mean([RUNS[f, p][0] for f in AREAS])
        worst = max(RUNS[f, p][3] for f in AREAS)
        assert row[1:] == [
            "2",
            f"{mean_cov:.1f}",
            f"{gap[p]:.1f}",
            f"{at_exit[p]}/2",
            f"{worst:.1f}",
            str(spare[p]),
        ], p
    assert spare == {"rhc": 2, "boustrophedon": 0, "spiral": 1}
    closest = min(gap, key=gap.get)
    assert f"smallest mean gap to the bound is {closest}'s: {gap[closest]:.1f} points" in text
    big_rhc = cells(text, "big_field", "rhc")
    assert big_rhc[:5] == [
        "big_field",
        "rhc",
        "50.0",
        f"{bound(BIG):.1f}",
        f"{bound(BIG) - 50:.1f}",
    ]
    # the fake table has no covered area or distance flown: no area seen per metre
    assert big_rhc[5:] == ["40", "yes", "10.0", "-", "0.0", "12.5"]


def test_the_report_section_without_a_clearance_column_or_a_table(tmp_path):
    results = fake_results(tmp_path, clearance=False)
    text = "\n".join(report.fields_section(report.load(results, "fields")))
    assert cells(text, "big_field", "rhc")[-1] == ""
    empty = report.fields_section(report.load(tmp_path / "nowhere", "fields"))
    assert "(results/fields.csv missing)" in empty


def test_every_shipped_field_is_a_region_name_and_the_sweep_flies_them_all(tmp_path):
    from hydra import initialize_config_dir

    from uavcover.cli import CONF_DIR
    from uavcover.config import register_configs

    sys.path.insert(0, str(REPO / "experiments"))
    import reproduce

    names = sorted(p.stem for p in FIELDS_DIR.glob("*.geojson"))
    assert len(names) == 13 and set(names) <= set(named_regions())
    assert resolve("de_rye_strip") == str(FIELDS_DIR / "de_rye_strip.geojson")
    assert load_area("de_rye_strip").exit is not None
    with pytest.raises(ParameterError, match="de_rye_strip"):
        load_area("nope")
    register_configs()
    with initialize_config_dir(config_dir=CONF_DIR, version_base=None):
        jobs = reproduce.sweep_jobs("fields", tmp_path)
    assert len(jobs) == 3 * 13
    pairs = {(j[2], j[3]) for j in jobs}
    assert pairs == {
        (f"region={f}", f"planner={p}") for f in names for p in ("rhc", "boustrophedon", "spiral")
    }
