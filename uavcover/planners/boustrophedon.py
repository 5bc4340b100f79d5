"""The boustrophedon (lawnmower) survey, ``planner=boustrophedon``.

Lanes spaced by the footprint width 2 r across the lane direction (``planner.sweep_angle_deg``,
or the one with the fewest lanes), joined into one path under the budget and followed with
L1 guidance (:mod:`.survey`, :mod:`.follower`).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry.base import BaseGeometry

from .base import PlannerSpec
from .follower import SurveyPlanner
from .survey import SAMPLE_M, PatternBuilder, SurveySettings


def sweep_angle(area: BaseGeometry) -> float:
    """Lane direction [rad] with the fewest lanes (the smallest width across the lanes)."""
    best, best_h = 0.0, math.inf
    for deg in range(0, 180):
        minx, miny, maxx, maxy = affinity.rotate(area, -deg, origin=(0, 0)).bounds
        h = maxy - miny
        if h < best_h - 1e-9:
            best, best_h = math.radians(deg), h
    return best


def boustrophedon_legs(area: BaseGeometry, radius_m: float, angle_rad: float, start_xy=None):
    """Lanes spaced by the footprint width 2 r, the outer ones r inside the area, each lane
    stopping r short of the boundary (the camera still sees up to it). Each leg carries its
    lane's index, counted from the side nearest ``start_xy``."""
    deg = math.degrees(angle_rad)
    rot = affinity.rotate(area, -deg, origin=(0, 0))
    minx, miny, maxx, maxy = rot.bounds
    height = maxy - miny
    n = max(1, math.ceil((height - 2 * radius_m) / (2 * radius_m) + 1 - 1e-9))
    ys = [miny + radius_m + 2 * radius_m * i for i in range(n)]
    ys = [min(y, maxy - radius_m) for y in ys] if height > 2 * radius_m else [0.5 * (miny + maxy)]
    if start_xy is not None:
        sy = affinity.rotate(shapely.Point(start_xy), -deg, origin=(0, 0)).y
        if abs(sy - ys[-1]) < abs(sy - ys[0]):
            ys = ys[::-1]
    legs = []
    for lane, y in enumerate(ys):
        line = shapely.LineString([(minx - 1, y), (maxx + 1, y)])
        cut = rot.intersection(line)
        pieces = [g for g in getattr(cut, "geoms", [cut]) if g.geom_type == "LineString"]
        for piece in sorted(pieces, key=lambda g: g.bounds[0]):
            x0, x1 = piece.bounds[0] + radius_m, piece.bounds[2] - radius_m
            if x1 - x0 < 1.0:
                x0 = x1 = 0.5 * (piece.bounds[0] + piece.bounds[2])
                x1 = x0 + 1.0
            xs = np.linspace(x0, x1, max(2, int(math.ceil((x1 - x0) / SAMPLE_M)) + 1))
            seg = shapely.LineString(np.column_stack([xs, np.full_like(xs, y)]))
            back = np.asarray(affinity.rotate(seg, deg, origin=(0, 0)).coords)
            legs.append((back[:, 0], back[:, 1], lane))
    return legs


class BoustrophedonPlanner(SurveyPlanner):
    """Lawnmower lanes from the side nearest the entry, flown one after another."""

    def legs(self, area: BaseGeometry, builder: PatternBuilder) -> list:
        deg = self.settings.sweep_angle_deg
        angle = math.radians(deg) if deg is not None else sweep_angle(area)
        self.sweep_angle_rad = angle
        e = self.scenario.entry
        return boustrophedon_legs(area, self.scenario.sensor.radius_m, angle, (e.x_m, e.y_m))


PLANNER = PlannerSpec("boustrophedon", BoustrophedonPlanner, SurveySettings)

__all__ = ["BoustrophedonPlanner", "boustrophedon_legs", "sweep_angle"]
