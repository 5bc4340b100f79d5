"""The uncovered area on rows (what rhc scores candidates by): analytic areas, agreement with
the exact polygons to within the buffer's own chord error, and conservation of area."""

import math

import numpy as np
import pytest
import shapely

from uavcover.footprint import QUAD_SEGS, sweep
from uavcover.rowcover import RowCover

R = 50.0
BOX = shapely.box(0.0, 0.0, 1000.0, 1000.0)


def buffer_chord_error_m2(swath: shapely.Polygon) -> float:
    """How far the exact polygons' area can fall short of the true Minkowski sum: each
    arc of the buffer is cut by chords at most r (1 - cos(pi / (4 QUAD_SEGS))) inside."""
    return R * (1.0 - math.cos(math.pi / (4 * QUAD_SEGS))) * swath.length


def test_a_disc_sees_pi_r2_wherever_it_sits_between_rows():
    # the midpoint rule over 1 m rows: between 0.11 % short and 0.03 % over (the exact
    # polygons' 16-segment buffer is 0.16 % short)
    rows = RowCover(BOX)
    for y in np.linspace(500.0, 501.0, 41):
        area = rows.new_area(np.array([400.3]), np.array([y]), R)
        assert -1.2e-3 <= area / (math.pi * R**2) - 1.0 <= 4e-4


@pytest.mark.parametrize("heading", [0.0, 0.3, math.pi / 4, 1.2, math.pi / 2])
@pytest.mark.parametrize("samples", [2, 301])
def test_a_straight_path_sees_2rL_plus_pi_r2(heading, samples):
    # two samples: one long capsule; 301: 1 m apart, each counted by its end discs
    length = 300.0
    s = np.linspace(0.0, length, samples)
    x, y = 350.0 + s * math.cos(heading), 300.0 + s * math.sin(heading)
    rows = RowCover(BOX)
    expected = 2 * R * length + math.pi * R**2
    assert rows.new_area(x, y, R) == pytest.approx(expected, rel=2e-4)


def test_the_rows_hold_a_region_with_holes_at_its_area():
    ring = shapely.Point(500, 500).buffer(120, quad_segs=64)
    region = shapely.Polygon(
        BOX.exterior, [ring.exterior.coords, shapely.box(100, 100, 230, 160).exterior.coords]
    )
    rows = RowCover(region)
    assert rows.area_m2 == pytest.approx(region.area, rel=1e-4)
    # nothing is seen inside a hole
    assert rows.new_area(np.array([500.0]), np.array([500.0]), 40.0) == pytest.approx(0.0)


def random_path(rng, n=61, dt=0.1, v=14.24):
    x, y, psi = rng.uniform(200, 800, 2).tolist() + [rng.uniform(-math.pi, math.pi)]
    w = rng.uniform(-0.3142, 0.3142)
    t = np.arange(n) * dt
    ps = psi + w * t
    return x + v / w * (np.sin(ps) - np.sin(psi)), y - v / w * (np.cos(ps) - np.cos(psi))


def test_scores_agree_with_the_exact_polygons_to_the_buffers_chord_error():
    rng = np.random.default_rng(3)
    region = BOX.difference(shapely.Point(600, 400).buffer(80))
    rows, uncovered = RowCover(region), region
    for _ in range(40):
        x, y = random_path(rng)
        swath = sweep(x, y, R)
        exact = shapely.intersection(swath, uncovered).area
        assert abs(rows.new_area(x, y, R) - exact) <= buffer_chord_error_m2(swath) + 1.0
        rows.add(x, y, R)
        uncovered = uncovered.difference(swath)
    assert rows.area_m2 == pytest.approx(uncovered.area, rel=2e-3)


def test_what_a_path_adds_is_what_it_would_see_and_then_it_sees_nothing():
    rng = np.random.default_rng(5)
    rows = RowCover(BOX)
    total = rows.area_m2
    for _ in range(30):  # crossing paths fragment the rows (and grow their room)
        x, y = random_path(rng)
        seen = rows.new_area(x, y, R)
        before = rows.area_m2
        assert rows.add(x, y, R) == pytest.approx(seen, abs=1e-6)
        assert rows.area_m2 == pytest.approx(before - seen, abs=1e-6)
        assert rows.new_area(x, y, R) == pytest.approx(0.0, abs=1e-6)
    assert 0.0 < rows.area_m2 < total


def test_prefixes_see_more_as_they_grow_and_the_last_is_the_whole_path():
    rng = np.random.default_rng(7)
    rows = RowCover(BOX)
    for _ in range(5):
        rows.add(*random_path(rng), R)
    x, y = random_path(rng)
    ends = np.arange(5, 61, 5)
    prefixes = rows.prefix_new_areas(x, y, R, ends)
    assert np.all(np.diff(prefixes) >= -1e-9)
    assert prefixes[-1] == pytest.approx(rows.new_area(x[:61], y[:61], R))
