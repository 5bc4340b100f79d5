"""Fig. 11's tracking error (uavcover.tracking): analytic cases, invariants, the report's claim."""

import json
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO

from uavcover import tracking
from uavcover.kinematics import propagate
from uavcover.params import Scenario
from uavcover.planner import run_mission

V, DT = 14.2405, 0.1


def straight(n: int, offset_m: float):
    """n + 1 samples along x at v dt per sample; the plan ``offset_m`` to the left after row 0."""
    x = V * DT * np.arange(n + 1)
    y = np.zeros(n + 1)
    y_plan = np.r_[0.0, np.full(n, offset_m)]
    return x, y, x.copy(), y_plan


def random_walk(rng, n: int):
    psi = np.cumsum(rng.uniform(-0.3, 0.3, n))
    step = rng.uniform(0.5, 2.0, n)
    x = np.r_[0.0, np.cumsum(step * np.cos(psi))]
    y = np.r_[0.0, np.cumsum(step * np.sin(psi))]
    return x, y


def test_a_constant_offset_gives_the_analytic_readings():
    n, d = 600, 0.7
    x, y, xp, yp = straight(n, d)
    err = tracking.tracking_error(x, y, xp, yp)
    travelled = V * DT * np.arange(n + 1)
    assert np.allclose(err.distance_m, travelled)
    assert np.allclose(err.error_m, np.r_[0.0, np.full(n, d)])
    # A divides by the distance so far, floored at MIN_DISTANCE_M; 0 at the entry
    assert err.pct[0] == 0.0
    assert np.allclose(err.pct[1:], 100 * d / np.maximum(travelled[1:], tracking.MIN_DISTANCE_M))
    assert err.max_pct == pytest.approx(100 * d / tracking.MIN_DISTANCE_M)
    # commands 0 from heading 0: the open-loop plan is the flown line itself
    omega = np.r_[np.nan, np.zeros(n)]
    got = tracking.summary(x, y, xp, yp, omega, 0.0, V, DT)
    assert got[tracking.KEY] == pytest.approx(100 * d / tracking.MIN_DISTANCE_M)
    assert got[tracking.KEY_FINAL_DISTANCE] == pytest.approx(100 * d / (n * V * DT))
    assert got[tracking.KEY_OPEN_LOOP] == pytest.approx(0.0, abs=1e-12)


def test_a_flown_path_at_an_angle_to_the_open_loop_plan_gives_the_chord_over_the_distance():
    # commands 0 from heading 0, flown straight at heading a instead: after n samples the two
    # are 2 n v dt sin(a / 2) apart, and C = 100 * 2 sin(a / 2) whatever the length
    n, a = 300, 0.01
    s = V * DT * np.arange(n + 1)
    x, y = s * np.cos(a), s * np.sin(a)
    omega = np.r_[np.nan, np.zeros(n)]
    got = tracking.summary(x, y, x, y, omega, 0.0, V, DT)
    assert got[tracking.KEY] == got[tracking.KEY_FINAL_DISTANCE] == 0.0
    assert got[tracking.KEY_OPEN_LOOP] == pytest.approx(200 * np.sin(a / 2))


def test_open_loop_plan_is_eq_5h_of_the_commands():
    # piecewise-constant commands flown by eqs. (5h)-(5i) step after step: C = 0
    rng = np.random.default_rng(3)
    xs, ys, omegas = [np.array([10.0])], [np.array([10.0])], [np.array([np.nan])]
    pose = (10.0, 10.0, np.pi / 4)
    for w in rng.uniform(-0.77, 0.77, 20):
        x, y, psi = propagate(*pose, w, V, DT, 60)
        xs.append(x)
        ys.append(y)
        omegas.append(np.full(60, w))
        pose = (x[-1], y[-1], psi[-1])
    x, y, omega = (np.concatenate(a) for a in (xs, ys, omegas))
    ox, oy = tracking.open_loop_plan(omega, 10.0, 10.0, np.pi / 4, V, DT)
    assert np.allclose(ox, x, atol=1e-8) and np.allclose(oy, y, atol=1e-8)
    got = tracking.summary(x, y, x, y, omega, np.pi / 4, V, DT)
    assert got[tracking.KEY_OPEN_LOOP] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_reading_a_is_never_below_reading_b(seed):
    rng = np.random.default_rng(seed)
    x, y = random_walk(rng, 400)
    xp, yp = x + rng.normal(0, 0.5, x.size), y + rng.normal(0, 0.5, y.size)
    err = tracking.tracking_error(x, y, xp, yp)
    final = err.distance_m[-1]
    assert final > tracking.MIN_DISTANCE_M
    assert np.all(err.pct >= 100 * err.error_m / final)  # at every sample
    got = tracking.summary(x, y, xp, yp, np.zeros(x.size), 0.0, 1.0, 1.0)
    assert got[tracking.KEY] >= got[tracking.KEY_FINAL_DISTANCE]


@pytest.mark.parametrize("seed", range(3))
def test_distance_so_far_is_non_decreasing_from_zero_to_the_path_length(seed):
    x, y = random_walk(np.random.default_rng(seed), 200)
    x[50:60] = x[50]  # a hover: zero-length segments
    y[50:60] = y[50]
    d = tracking.distance_so_far(x, y)
    assert d[0] == 0.0
    assert np.all(np.diff(d) >= 0)
    assert d[-1] == pytest.approx(np.hypot(np.diff(x), np.diff(y)).sum())


def test_a_kinematic_mission_has_no_tracking_error():
    summary = run_mission(Scenario(max_steps=15)).summary()
    assert summary[tracking.KEY] == 0.0
    assert summary[tracking.KEY_FINAL_DISTANCE] == 0.0
    # the open-loop integration differs from the executor's only by rounding
    assert summary[tracking.KEY_OPEN_LOOP] == pytest.approx(0.0, abs=1e-9)
    assert "max_tracking_error_pct" not in summary


def test_the_report_judges_fig11_on_reading_a_and_shows_all_three(tmp_path):
    sys.path.insert(0, str(REPO))
    from experiments import report

    x, y, xp, yp = straight(600, 2.0)
    frame = pd.DataFrame(
        {
            "t_s": DT * np.arange(x.size),
            "x_m": x,
            "y_m": y,
            "psi_rad": 0.0,
            "omega_cmd_rad_s": np.r_[np.nan, np.zeros(x.size - 1)],
            "x_plan_m": xp,
            "y_plan_m": yp,
            "step": 0,
        }
    )
    frame.to_csv(tmp_path / "fig10_11_tau6_trajectory.csv", index=False)
    readings = {tracking.KEY: 0.5, tracking.KEY_FINAL_DISTANCE: 0.02, tracking.KEY_OPEN_LOOP: 0.9}
    common = {"coverage_pct": 70.0, "exit_distance_m": 100.0, "duration_s": 400.0}
    summary = {**common, **readings, "end_reason": "energy", "speed_m_s": V, "dt_s": DT}
    (tmp_path / "fig10_11_tau6_summary.json").write_text(json.dumps(summary))
    rows = [{"status": "ok", "tau_s": t, **common, **readings} for t in (4.0, 6.0)]
    pd.DataFrame(rows).to_csv(tmp_path / "fig10_11.csv", index=False)
    _, claims = report.build(tmp_path, tmp_path)
    (claim,) = [c for c in claims if c.figure == "11"]
    assert claim.paper == "partly"  # A = 0.5 %: above 0.35, within 1 %
    assert claim.verdict == "inconclusive"  # over one scenario: it decides nothing
    for text in ("0.500 %", "0.020 %", "0.900 %"):
        assert text in claim.numbers
    # an old summary without the keys: the readings come from the trajectory
    for key in tracking.KEYS:
        del summary[key]
    (tmp_path / "fig10_11_tau6_summary.json").write_text(json.dumps(summary))
    _, claims = report.build(tmp_path, tmp_path)
    (claim,) = [c for c in claims if c.figure == "11"]
    assert claim.paper == "does not hold"  # 2 m over the first 100 m: 2 %
    assert f"{100 * 2.0 / tracking.MIN_DISTANCE_M:.3f} %" in claim.numbers
