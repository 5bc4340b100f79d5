"""Exact swept coverage: analytic areas and region checks."""

import math

import numpy as np
import pytest
import shapely

from uavcover.coverage import CoverageMap, parse_region, sweep
from uavcover.params import ParameterError, paper_square_wkt

R = 50.0


def test_straight_flight_clear_of_the_boundary_sees_2rL_plus_pi_r2():
    length = 300.0
    x = np.linspace(200.0, 200.0 + length, 31)
    y = np.full_like(x, 400.0)
    cmap = CoverageMap(parse_region(paper_square_wkt()), R)
    new = cmap.add(x, y)
    assert new == pytest.approx(2 * R * length + math.pi * R**2, rel=2e-3)
    assert cmap.covered_area_m2 == pytest.approx(new)


def test_covering_the_same_path_twice_adds_nothing():
    cmap = CoverageMap(parse_region(paper_square_wkt()), R)
    x, y = np.array([100.0, 300.0]), np.array([100.0, 300.0])
    cmap.add(x, y)
    assert cmap.add(x, y) == pytest.approx(0.0, abs=1e-6)


def test_coverage_counts_only_what_is_inside_the_region():
    cmap = CoverageMap(parse_region(paper_square_wkt()), R)
    # along the lower edge y = 10: half of the swath lies outside
    new = cmap.add(np.array([100.0, 500.0]), np.array([10.0, 10.0]))
    assert new == pytest.approx(R * 400.0 + math.pi * R**2 / 2, rel=2e-3)


def test_window_sees_what_the_whole_region_sees():
    cmap = CoverageMap(parse_region(paper_square_wkt()), R)
    cmap.add(np.array([10.0, 700.0]), np.array([300.0, 320.0]))
    x, y = np.array([300.0, 350.0, 380.0]), np.array([250.0, 300.0, 360.0])
    window = cmap.window(300.0, 250.0, 200.0)
    # a disc is scored on the map's rows: what the whole map's rows see, and the exact
    # polygons' area to within their chord error (tests/test_rowcover.py)
    seen = sweep(x, y, R)
    whole = shapely.intersection(seen, cmap.uncovered).area
    assert window.new_area(x, y, R) == cmap.rows.new_area(x, y, R)
    chord = R * (1.0 - math.cos(math.pi / 64)) * seen.length
    assert abs(window.new_area(x, y, R) - whole) <= chord + 1.0
    # the polygon window, cut on first use, holds the uncovered area inside its box
    box = shapely.box(100.0, 50.0, 500.0, 450.0)
    expected = shapely.intersection(cmap.uncovered, box)
    assert window.uncovered.symmetric_difference(expected).area == pytest.approx(0.0, abs=1e-6)
    assert window.new_areas(np.array([seen]))[0] == pytest.approx(whole)


def test_centroid_of_an_untouched_square_is_its_middle():
    cmap = CoverageMap(parse_region(paper_square_wkt()), R)
    cx, cy = cmap.uncovered_centroid()
    assert (cx, cy) == pytest.approx((396.68, 396.68))


@pytest.mark.parametrize(
    "wkt, words",
    [
        ("POLYGON ((0 0, 100 100, 100 0, 0 100, 0 0))", "Self-intersection"),
        ("POLYGON EMPTY", "empty"),
        ("LINESTRING (0 0, 1 1)", "Polygon"),
        ("not wkt", "WKT"),
    ],
)
def test_bad_regions_are_named(wkt, words):
    with pytest.raises(ParameterError, match="region") as info:
        parse_region(wkt)
    assert words in str(info.value)


def test_non_convex_region_with_a_hole_is_accepted():
    l_shape = (
        "POLYGON ((0 0, 400 0, 400 200, 200 200, 200 400, 0 400, 0 0), "
        "(50 50, 100 50, 100 100, 50 50))"
    )
    region = parse_region(l_shape)
    assert region.area == pytest.approx(400 * 400 - 200 * 200 - 50 * 50 / 2)
