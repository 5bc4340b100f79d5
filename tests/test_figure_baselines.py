"""The baselines figure reads only committed files: results/baselines.csv and
results/baselines_paths.json (no run cache)."""

import json

import numpy as np
import pandas as pd

from figures import baselines


def fake_results(tmp_path):
    results = tmp_path / "results"
    results.mkdir()
    rows, runs = [], {}
    for region in ("paper_square", "l_shape"):
        for k, planner in enumerate(("rhc", "boustrophedon", "spiral")):
            key = f"{region}_{planner}"
            x = np.linspace(10, 300, 30)
            runs[key] = {
                "x_m": list(x),
                "y_m": list(50.0 + 40 * k + 0 * x),
                "region_wkt": "POLYGON ((0 0, 400 0, 400 400, 0 400, 0 0))",
                "no_fly_wkt": "POLYGON ((200 200, 250 200, 250 250, 200 200))"
                if region == "l_shape"
                else "",
                "camera_radius_m": 50.0,
            }
            rows.append(
                {
                    "experiment": "baselines",
                    "run_key": key,
                    "status": "ok",
                    "error": "",
                    "region": region,
                    "planner": planner,
                    "tau_s": 6.0,
                    "coverage_pct": 40.0 + k,
                    "exit_distance_m": 50.0 + 10 * k,
                    "exit_x_m": 0.0,
                    "exit_y_m": 400.0,
                    "origin_lat_deg": np.nan,
                    "camera_radius_m": 50.0,
                    "duration_s": 400.0,
                    "energy_left_j": 10.0,
                    "no_fly_violation_m": 0.0,
                }
            )
    rows.append({**rows[0], "status": "failed", "error": "boom", "coverage_pct": np.nan})
    pd.DataFrame(rows).to_csv(results / "baselines.csv", index=False)
    (results / "baselines_paths.json").write_text(json.dumps({"tolerance_m": 0.1, "runs": runs}))
    return results


def test_baselines_figure_from_the_table_and_the_paths_file_alone(tmp_path):
    results = fake_results(tmp_path)
    assert not (results / "runs").exists()
    out = baselines.make(results, tmp_path)
    assert [p.suffix for p in out.files] == [".png", ".pdf"]
    assert all(p.stat().st_size > 10_000 for p in out.files)
    assert len(out.data) == 6  # the failed row is left out
