"""The mission's airspace: the region it covers and the no-fly zones no planner may enter.

Shared by the planners (which keep out of the zones) and the mission loop (which measures
how far the flown path entered them); it depends on neither.
"""

from __future__ import annotations

import numpy as np
import shapely

from .coverage import check_region, parse_region
from .params import Scenario
from .regions import check_entry_exit


class Airspace:
    """No-fly zones as a hard constraint: a path may not enter them, and must end far enough
    away to turn clear (one turn radius at the rate bound, the tightest turn it may fly)."""

    def __init__(self, no_fly, clearance_m: float) -> None:
        self.no_fly = no_fly
        self.clearance_m = clearance_m
        if no_fly is not None:
            shapely.prepare(no_fly)

    @classmethod
    def build(cls, scenario: Scenario) -> Airspace:
        zones = build_no_fly(scenario)
        clearance = scenario.vehicle.speed_m_s / scenario.omega_bound_rad_s
        return cls(None if zones.is_empty else zones, clearance)

    def violation_m(self, x: np.ndarray, y: np.ndarray) -> float:
        """Length of the path inside the zones plus the end's clearance deficit [m]."""
        if self.no_fly is None:
            return 0.0
        inside = self.inside_m(x, y)
        gap = float(shapely.distance(self.no_fly, shapely.Point(x[-1], y[-1])))
        return inside + max(0.0, self.clearance_m - gap)

    def inside_m(self, x: np.ndarray, y: np.ndarray) -> float:
        """Length of the polyline (x, y) inside the no-fly zones [m]."""
        if self.no_fly is None or len(x) < 2:
            return 0.0
        line = shapely.LineString(np.column_stack([x, y]))
        if not shapely.intersects(self.no_fly, line):
            return 0.0
        return float(shapely.intersection(self.no_fly, line).length)


def build_region(scenario: Scenario):
    """The scenario's region, checked, with the entry inside it (within
    ``regions.boundary_tolerance_m`` of it) and entry and exit outside any no-fly zone."""
    region = check_region(parse_region(scenario.region_wkt))
    e = scenario.entry
    check_entry_exit(region, build_no_fly(scenario), (e.x_m, e.y_m), scenario.exit_xy)
    return region


def build_no_fly(scenario: Scenario):
    """The scenario's no-fly zones (an empty geometry when there are none)."""
    if not scenario.no_fly_wkt:
        return shapely.MultiPolygon()
    return check_region(parse_region(scenario.no_fly_wkt, "no_fly"), "no_fly")


__all__ = ["Airspace", "build_no_fly", "build_region"]
