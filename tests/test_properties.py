"""Issue 9, item 5: properties of any mission over random convex and non-convex polygons with
random entries on their boundary (a seeded loop, so a failure names its seed; no new
dependency). Flown with ``run_mission`` on the kinematic model directly, for speed."""

import math

import numpy as np
import pytest
import shapely

from uavcover.cli import NORMAL_ENDS
from uavcover.params import Battery, PlannerSettings, Pose, RhcSettings, Scenario
from uavcover.planner import run_mission


def random_region(rng: np.random.Generator) -> shapely.Polygon:
    """A convex polygon (hull of random points) or a non-convex star, 250-600 m across."""
    size = rng.uniform(250.0, 600.0)
    if rng.random() < 0.5:
        pts = rng.uniform(0.0, size, (int(rng.integers(5, 12)), 2))
        return shapely.MultiPoint(pts).convex_hull
    n = int(rng.integers(5, 10))
    angles = np.sort(rng.uniform(0.0, 2 * math.pi, n))
    radii = rng.uniform(0.35, 1.0, n) * size / 2
    return shapely.Polygon(np.column_stack([radii * np.cos(angles), radii * np.sin(angles)]))


def random_mission(seed: int) -> Scenario:
    rng = np.random.default_rng(seed)
    region = random_region(rng)
    while region.area < 20_000 or not region.is_valid:
        region = random_region(rng)
    ring = region.exterior
    entry = ring.interpolate(rng.random(), normalized=True)
    exit_ = ring.interpolate(rng.random(), normalized=True)
    while exit_.distance(entry) <= 50.0:  # the capture radius: else it ends where it starts
        exit_ = ring.interpolate(rng.random(), normalized=True)
    c = region.centroid
    heading = math.atan2(c.y - entry.y, c.x - entry.x)
    tau = float(rng.choice([2.0, 3.0, 4.0, 6.0]))
    return Scenario(
        settings=PlannerSettings(
            rhc=RhcSettings(tau_s=tau, turn_rates=str(rng.choice(["range", "discrete"])))
        ),
        battery=Battery(capacity_mah=float(rng.uniform(400.0, 800.0))),  # 76-153 s
        region_wkt=region.wkt,
        region_name=f"seed{seed}",
        entry=Pose(entry.x, entry.y, heading),
        exit_xy=(exit_.x, exit_.y),
    )


def check(seed: int) -> None:
    s = random_mission(seed)
    result = run_mission(s)  # an exception here is a failed property ("exit 0")
    summary, tr = result.summary(), result.trajectory
    assert summary["end_reason"] in NORMAL_ENDS, (seed, summary["end_reason"])
    assert 0.0 <= summary["coverage_pct"] <= 100.0 + 1e-9, seed
    cov = tr["covered_area_m2"]
    assert np.all(np.diff(cov) >= -1e-6), seed
    assert np.all(tr["energy_left_j"] >= 0.0), seed
    rates = s.candidate_rates_rad_s  # the tightest turn the planner may command
    tightest = max(abs(w) for w in rates) if rates else s.omega_bound_rad_s
    reach = s.sensor.radius_m + s.vehicle.speed_m_s / tightest
    allowed = shapely.from_wkt(s.region_wkt).buffer(reach + 1e-6)
    path = shapely.LineString(np.column_stack([tr["x_m"], tr["y_m"]]))
    assert allowed.contains(path), (seed, path.difference(allowed).length)


@pytest.mark.parametrize("seed", range(16))
def test_random_missions_keep_their_invariants(seed):
    check(seed)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(16, 116))
def test_random_missions_keep_their_invariants_many(seed):
    check(seed)
