"""The boustrophedon (lawnmower) survey, ``planner=boustrophedon``.

Lanes spaced by the footprint width less the side overlap (``planner.side_overlap_pct``),
grouped into cells that are each flown back and forth, the cells ordered from the entry to
the exit, and as much of it as the budget pays for (:mod:`.lanes`). The lane direction is
``planner.sweep_angle_deg`` or, by default, the one whose layout covers the most under the
budget from this entry to this exit. The chosen layout is sampled with connections that keep
the no-fly margin (:mod:`.survey`) and followed by the tracking follower (:mod:`.follower`).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry.base import BaseGeometry

from ..params import ParameterError
from .base import PlannerSpec
from .follower import SurveyPlanner
from .lanes import Estimate, Layout, Leg, Prices, Tour, fit, lane_cells, swept
from .survey import SAMPLE_M, PatternBuilder, RefPath, SurveySettings, allowed_area

STEP_DEG = 5
"""Lane directions tried, every this many degrees (plus the area's hull edges and the
direction with the fewest lanes). The coverage a direction's layout reaches is rugged in
the direction: on a field cut up by zones, 5 deg can move it by 15 points, so a fine fan
finds more than a coarse one refined round its best."""

REFITS = 6
"""Times a layout is refitted when its sampled path's cost (routed connections, turns, the
leg home) misses the budget by more than ``FIT_TOLERANCE``."""

FIT_TOLERANCE = 0.004
"""How far below the budget's limit a fitted path may end [-]."""

FINALISTS = 5
"""Lane directions whose layouts are sampled and fitted for real (the best estimates: the
ranking's sample, fitted on the estimate's prices, can be off by a few points)."""


def sweep_angle(area: BaseGeometry) -> float:
    """Lane direction [rad] with the fewest lanes (the smallest width across the lanes)."""
    best, best_h = 0.0, math.inf
    for deg in range(0, 180):
        minx, miny, maxx, maxy = affinity.rotate(area, -deg, origin=(0, 0)).bounds
        h = maxy - miny
        if h < best_h - 1e-9:
            best, best_h = math.radians(deg), h
    return best


def candidate_angles(area: BaseGeometry) -> list[float]:
    """Directions worth a layout [deg in 0..180): a fan every ``STEP_DEG``, the directions of
    the area's convex hull edges (lanes along a field's straight sides) and the fewest-lanes
    one."""
    degs = set(range(0, 180, STEP_DEG))
    hull = shapely.get_coordinates(area.convex_hull.exterior)
    d = np.diff(hull, axis=0)
    lengths = np.hypot(d[:, 0], d[:, 1])
    for i in np.argsort(lengths)[::-1][:4]:
        degs.add(round(math.degrees(math.atan2(d[i, 1], d[i, 0])) % 180.0, 1))
    degs.add(round(math.degrees(sweep_angle(area)) % 180.0, 1))
    return sorted(degs)


class BoustrophedonPlanner(SurveyPlanner):
    """Lawnmower lanes in cells, ordered from the entry to the exit, fitted to the budget."""

    def plan(self, area: BaseGeometry, builder: PatternBuilder):
        """The reference path of the best layout (no legs left for later)."""
        sc = self.scenario
        footprint = self.coverage.footprint
        r = footprint.half_width_m  # a camera's lanes are laid by half its swath
        spacing = self.settings.lane_spacing_m(footprint)
        inset = footprint.lane_inset_m(spacing)
        e = sc.entry
        entry = (e.x_m, e.y_m, e.psi_rad)
        airspace = builder.airspace
        region = self.coverage.region
        limit = builder.budget.limit

        def prices_at(deg: float) -> Prices:
            # lanes along deg flown both ways: in a wind (wind-aware) their price depends on it
            straight, turning = builder.budget.per_metre(math.radians(deg))
            return Prices(straight, turning, builder.radius_m)

        def estimate_at(deg: float) -> Estimate:
            return Estimate(entry, sc.exit_xy, prices_at(deg), airspace)

        beside = allowed_area(region, airspace, 0.0, self.FILL_FRACTION)  # the margin off

        def area_at(deg: float) -> BaseGeometry:
            # lanes along deg pass a zone at the margin and end a turn radius before it,
            # where they turn: the keep-out swept a turn radius along the lanes
            if airspace.empty:
                return area
            ahead = swept(airspace.keep_out, math.radians(deg), builder.radius_m)
            return shapely.difference(beside, ahead)

        def layout_at(deg: float) -> Layout | None:
            """The whole layout along deg: its cells in the tour's order."""
            cells = lane_cells(
                area_at(deg), math.radians(deg), r, spacing, self.settings.min_lane_m, inset
            )
            if not cells:
                return None
            order, options = Tour(cells, entry, sc.exit_xy, prices_at(deg), airspace).best()
            return Layout([cells[i] for i in order], options)

        if self.settings.sweep_angle_deg is not None:
            degs = [self.settings.sweep_angle_deg]
        else:
            degs = candidate_angles(area)
        whole = {d: layout_at(d) for d in degs}
        whole = {d: lay for d, lay in whole.items() if lay is not None}
        if not whole:
            return builder.finish([], entry, 0), []
        # every direction's layout fitted to the budget on the estimate, ranked by what its
        # sampled path sees; the best few then fitted to the budget on the sampled path
        fitted = {d: fit(lay, limit, estimate_at(d), region, r) for d, lay in whole.items()}
        ranked = sorted(
            ((self._seen(lay, builder, entry), d) for d, lay in fitted.items()), reverse=True
        )[:FINALISTS]
        best, error = None, None
        for _, deg in ranked:  # the finalists sampled and fitted to the budget for real
            try:
                path, layout = self._fitted(fitted[deg], builder, entry, estimate_at(deg))
            except ParameterError as ex:  # its last lane leaves no way home: the next one
                error = error or ex
                continue
            seen = _path_coverage(path, r, region)
            if best is None or seen > best[0] + 1e-6:
                best = (seen, deg, path, layout)
        if best is None:
            raise error
        _, deg, path, layout = best
        self.sweep_angle_rad = math.radians(deg)
        if builder.remnants:  # the layout fitted without them; then they spend what is left
            path = self._sample(layout, builder, entry, remnants=True)
        return path, []

    def _seen(self, layout: Layout, builder: PatternBuilder, entry) -> float:
        """Area the layout's lanes and connections see [m^2], the leg home left out: on a
        field whose lanes are short pieces, the connections and turns see a third of what is
        covered, so the lanes alone rank the directions wrongly."""
        parts, _, _ = self._parts(layout, builder, entry)
        if not parts:
            return 0.0
        x, y = (np.concatenate([p[i] for p in parts]) for i in (0, 1))
        r, region = self.coverage.footprint.half_width_m, self.coverage.region
        return _xy_coverage(x, y, r, region)

    def _fitted(self, layout: Layout, builder: PatternBuilder, entry, estimate):
        """The layout refitted until its sampled path (with its routed connections and leg
        home) costs what the budget allows, to within ``FIT_TOLERANCE``."""
        budget = builder.budget
        region, r = self.coverage.region, self.coverage.footprint.half_width_m
        full = replace(layout, shortened_m=0.0, cut=None, cut_fraction=1.0)
        path = self._sample(layout, builder, entry)
        target = budget.limit
        best = None
        for _ in range(REFITS):
            spent = budget.cost(path.x, path.y, path.omega)
            if spent <= budget.limit and (best is None or spent > best[0]):
                best = (spent, path, layout)
            if budget.limit * (1 - FIT_TOLERANCE) <= spent <= budget.limit:
                break
            if layout == full and spent <= budget.limit:
                break  # everything fits
            target += budget.limit * (1 - 0.5 * FIT_TOLERANCE) - spent
            layout = fit(full, target, estimate, region, r)
            path = self._sample(layout, builder, entry)
        else:
            spent = budget.cost(path.x, path.y, path.omega)
            if spent <= budget.limit and (best is None or spent > best[0]):
                best = (spent, path, layout)
        if best is None:  # nothing fitted: the shortest flight there is, legs and all cut
            layout = replace(full, cut=0)
            return self._sample(layout, builder, entry), layout
        return best[1], best[2]

    def _sample(
        self, layout: Layout, builder: PatternBuilder, entry, remnants: bool = False
    ) -> RefPath:
        """The layout's legs joined by connections that keep the no-fly margin; a leg no
        such connection reaches is left out; then the remnant visits with ``remnants``
        (the layout is fitted to the budget without them)."""
        parts, pose, n = self._parts(layout, builder, entry)
        return builder.finish(parts, pose, n, remnants=remnants)

    @staticmethod
    def _parts(layout: Layout, builder: PatternBuilder, entry) -> tuple[list[tuple], tuple, int]:
        """The layout's legs and their connections as sampled pieces, the pose they end at
        and the number of legs flown (a leg no connection reaches is left out)."""
        parts: list[tuple] = []
        pose = entry
        n = 0
        for leg in layout.legs():
            conn = builder.connect(pose, leg.start)
            if conn is None:
                continue
            parts += [conn, _straight(leg, builder.speed)]
            pose = leg.end
            n += 1
        return parts, pose, n


def _path_coverage(path: RefPath, radius_m: float, region: BaseGeometry) -> float:
    """Area of the region the reference path's footprint covers [m^2]."""
    return _xy_coverage(path.x, path.y, radius_m, region)


def _xy_coverage(x: np.ndarray, y: np.ndarray, radius_m: float, region: BaseGeometry) -> float:
    """Area of the region a footprint of ``radius_m`` along the samples covers [m^2]."""
    line = shapely.LineString(np.column_stack([x, y])).simplify(0.5, preserve_topology=False)
    return float(shapely.intersection(shapely.buffer(line, radius_m, quad_segs=8), region).area)


def _straight(leg: Leg, speed: float):
    """A leg's samples every ``SAMPLE_M``: x, y, psi, omega (0)."""
    k = max(2, int(math.ceil(leg.length_m / SAMPLE_M)) + 1)
    x = np.linspace(leg.x0, leg.x1, k)
    y = np.linspace(leg.y0, leg.y1, k)
    return x, y, np.full(k, leg.heading), np.zeros(k)


PLANNER = PlannerSpec("boustrophedon", BoustrophedonPlanner, SurveySettings)

__all__ = ["BoustrophedonPlanner", "candidate_angles", "sweep_angle"]
