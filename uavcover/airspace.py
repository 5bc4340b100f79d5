"""The mission's airspace: the region it covers and the no-fly zones no planner may enter.

No-fly zones are a hard constraint on the *flown* path. Every planner keeps its planned
path ``mission.no_fly_margin_m`` off the zones (the keep-out: the zones grown by the
margin), so that the tracking error of the follower and of the 6-DOF stays outside them;
the mission loop measures what the flown path did at every integration step. Routes
around the zones (survey transits, the rhc's way home) run on a visibility graph whose
nodes sit a turn radius off the zones' corners, so the aircraft can fly round them.

Shared by the planners and the mission loop; it depends on neither.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from .coverage import check_region, parse_region
from .params import Scenario
from .regions import check_entry_exit

ROUTE_QUAD_SEGS = 4
"""Arc segments per quarter circle of the zones grown by a turn radius, whose vertices are
the route graph's nodes: a route round a corner turns by at most 22.5 deg per vertex."""


ROUTE_NODE_GAP_M = 0.5
"""How much farther than a turn radius (or the margin) off the zones the route nodes lie [m]."""
ROUTE_NODE_TOLERANCE_M = 1.0
"""The grown outline's vertices are thinned (Douglas-Peucker, which keeps a subset of them)
to this tolerance [m]: a zone drawn as a fine polygon (a 64-gon round a turbine) would
otherwise give a node per vertex, every few degrees; at 1 m a node still turns a route by
at most ~22 deg round a turn radius of 54 m, as ``ROUTE_QUAD_SEGS`` asks."""


def route_nodes(zones, gap_m: float) -> np.ndarray:
    """The route graph's nodes round ``zones``: the vertices of the zones grown by ``gap_m``,
    thinned to ``ROUTE_NODE_TOLERANCE_M``, (k, 2). Every vertex of the grown outline is
    kept, where it bends outwards (round a zone's corner) and inwards alike: where the grown
    outlines of two parts meet (across a field's narrow neck, say), their crossing is the
    only node a route can turn at."""
    grown = shapely.simplify(
        shapely.buffer(zones, gap_m, quad_segs=ROUTE_QUAD_SEGS), ROUTE_NODE_TOLERANCE_M
    )
    nodes = shapely.get_coordinates(shapely.boundary(grown))
    return np.unique(nodes.round(6), axis=0) if len(nodes) else np.empty((0, 2))


class Airspace:
    """No-fly zones with the clearance every planned path keeps.

    Attributes
    ----------
    no_fly : the zones (None when there are none).
    margin_m : how far every planned path stays off the zones [m].
    turn_radius_m : the tightest turn the planners may command [m]; routes pass the zones'
        corners this far off, and a rhc step must end where it can still turn clear.
    keep_out : the zones grown by the margin (prepared), or None.
    """

    def __init__(self, no_fly, margin_m: float = 0.0, turn_radius_m: float = 0.0) -> None:
        self.no_fly = None if no_fly is None or no_fly.is_empty else no_fly
        self.margin_m = float(margin_m)
        self.turn_radius_m = float(turn_radius_m)
        self.keep_out = None
        self._nodes = np.empty((0, 2))
        if self.no_fly is not None:
            shapely.prepare(self.no_fly)
            self.keep_out = self.no_fly.buffer(self.margin_m) if self.margin_m > 0 else self.no_fly
            shapely.prepare(self.keep_out)
            self._nodes = route_nodes(
                self.no_fly, max(self.turn_radius_m, self.margin_m) + ROUTE_NODE_GAP_M
            )
        self._to_goal: dict[tuple[float, float], np.ndarray] = {}
        self._apsp: np.ndarray | None = None
        self._pairs: dict[tuple[float, float, float, float], float] = {}

    @classmethod
    def build(cls, scenario: Scenario, extra_margin_m: float = 0.0) -> Airspace:
        """The scenario's zones with its margin (plus ``extra_margin_m``) and turn radius."""
        zones = build_no_fly(scenario)
        turn = scenario.vehicle.speed_m_s / scenario.omega_bound_rad_s
        return cls(zones, scenario.no_fly_margin_m + extra_margin_m, turn)

    @property
    def nodes(self) -> np.ndarray:
        """The route graph's nodes round the zones, (k, 2) (``route_nodes``)."""
        return self._nodes

    @property
    def empty(self) -> bool:
        return self.no_fly is None

    # -- what a path did ------------------------------------------------------------------------
    def inside_m(self, x: np.ndarray, y: np.ndarray) -> float:
        """Length of the polyline (x, y) inside the no-fly zones [m]."""
        if self.no_fly is None or len(x) < 2:
            return 0.0
        line = shapely.LineString(np.column_stack([x, y]))
        if not shapely.intersects(self.no_fly, line):
            return 0.0
        return float(shapely.intersection(self.no_fly, line).length)

    def clearance_m(self, x: np.ndarray, y: np.ndarray) -> float:
        """Signed closest approach of the points to the zones: the distance to the nearest
        zone, or minus the depth of the deepest point inside one [m]; inf without zones."""
        if self.no_fly is None or len(x) == 0:
            return math.inf
        pts = shapely.points(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        inside = shapely.contains_xy(self.no_fly, x, y)
        out = shapely.distance(self.no_fly, pts[~inside]).min() if (~inside).any() else math.inf
        if not inside.any():
            return float(out)
        depth = shapely.distance(self.no_fly.boundary, pts[inside]).max()
        return -float(depth)

    def violation_m(self, x: np.ndarray, y: np.ndarray) -> float:
        """Length of the polyline inside the keep-out plus how far its end falls short of a
        turn radius off the zones [m] (0 for a path that keeps the margin and can turn clear)."""
        if self.no_fly is None:
            return 0.0
        inside = 0.0
        if len(x) >= 2:
            line = shapely.LineString(np.column_stack([x, y]))
            if shapely.intersects(self.keep_out, line):
                inside = float(shapely.intersection(self.keep_out, line).length)
        gap = float(shapely.distance(self.no_fly, shapely.Point(x[-1], y[-1])))
        return inside + max(0.0, self.turn_radius_m - gap)

    # -- what a plan may do ---------------------------------------------------------------------
    def clear(self, x: np.ndarray, y: np.ndarray) -> bool:
        """Whether the polyline (x, y) keeps the margin off every zone."""
        if self.keep_out is None:
            return True
        if len(x) == 1:
            return not shapely.intersects_xy(self.keep_out, float(x[0]), float(y[0]))
        return not shapely.intersects(self.keep_out, shapely.LineString(np.column_stack([x, y])))

    def clear_many(self, paths: np.ndarray) -> np.ndarray:
        """``clear`` of many polylines at once: ``paths`` is (k, n, 2); (k,) booleans."""
        if self.keep_out is None:
            return np.ones(len(paths), dtype=bool)
        lines = shapely.linestrings(paths)
        return ~shapely.intersects(self.keep_out, lines)

    def _visible(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether each segment a[i] -> b[i] keeps the margin ((n, 2) each)."""
        same = np.all(np.abs(a - b) < 1e-9, axis=1)
        segs = shapely.linestrings(np.stack([a, np.where(same[:, None], b + 1e-6, b)], axis=1))
        return ~shapely.intersects(self.keep_out, segs)

    def visibility_graph(self, nodes: np.ndarray) -> np.ndarray:
        """The (n, n) matrix of straight lengths between the ``nodes`` that see each other
        keeping the margin, 0 where they do not (scipy.sparse.csgraph's dense form) [m]."""
        n = len(nodes)
        a, b = np.repeat(nodes, n, axis=0), np.tile(nodes, (n, 1))
        length = np.hypot(*(a - b).T)
        ok = self._visible(a, b) & (length > 0)
        return np.where(ok, length, 0.0).reshape(n, n)

    def route(self, a, b) -> np.ndarray | None:
        """The shortest polyline from point ``a`` to point ``b`` that keeps the margin,
        through the route nodes ((k, 2), ends included); None if there is none."""
        a, b = np.asarray(a[:2], dtype=float), np.asarray(b[:2], dtype=float)
        if self.keep_out is None or self._visible(a[None], b[None])[0]:
            return np.vstack([a, b])
        nodes = np.vstack([a, b, self._nodes])
        from scipy.sparse.csgraph import dijkstra  # on first use: a start-up cost otherwise

        dist, pred = dijkstra(self.visibility_graph(nodes), indices=0, return_predecessors=True)
        if not np.isfinite(dist[1]):
            return None
        order, k = [1], 1
        while k != 0:
            k = pred[k]
            order.append(k)
        return nodes[order[::-1]]

    def distance_to(self, goal, points: np.ndarray) -> np.ndarray:
        """Length of the shortest margin-keeping route from each point (n, 2) to ``goal`` [m]
        (the straight distance without zones; inf where no route exists)."""
        points = np.atleast_2d(np.asarray(points, dtype=float))
        g = np.asarray(goal[:2], dtype=float)
        direct = np.hypot(points[:, 0] - g[0], points[:, 1] - g[1])
        if self.keep_out is None:
            return direct
        key = (float(g[0]), float(g[1]))
        if key not in self._to_goal:  # node -> goal distances, once per goal
            nodes = np.vstack([g, self._nodes])
            from scipy.sparse.csgraph import dijkstra

            self._to_goal[key] = dijkstra(self.visibility_graph(nodes), indices=0)[1:]
        to_goal = self._to_goal[key]
        m = len(self._nodes)
        seen = self._visible(points, np.broadcast_to(g, points.shape))
        out = np.where(seen, direct, np.inf)
        hidden = points[~seen]  # where the straight line is clear it is the shortest
        if m == 0 or len(hidden) == 0:
            return out
        n = len(hidden)
        a = np.repeat(hidden, m, axis=0)
        b = np.tile(self._nodes, (n, 1))
        via = np.where(self._visible(a, b), np.hypot(*(a - b).T), np.inf).reshape(n, m)
        out[~seen] = (via + to_goal[None, :]).min(axis=1)
        return out

    def route_lengths(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Route lengths from a[i] to b[i], (n,) [m] (as ``pairwise``, pair by pair).

        Each pair's length is kept (``_pairs``): a lane layout's search prices the same leg
        ends again and again."""
        a, b = np.atleast_2d(a).astype(float), np.atleast_2d(b).astype(float)
        direct = np.hypot(*(a - b).T)
        if self.keep_out is None:
            return direct
        keys = [(*p, *q) for p, q in zip(a.tolist(), b.tolist(), strict=True)]
        known = [self._pairs.get(k) for k in keys]
        todo = np.array([i for i, v in enumerate(known) if v is None], dtype=np.intp)
        out = np.array([np.nan if v is None else v for v in known])
        if len(todo):
            found = np.where(self._visible(a[todo], b[todo]), direct[todo], np.nan)
            hidden = np.flatnonzero(np.isnan(found))
            if len(hidden):
                j = todo[hidden]
                found[hidden] = self._routed(a[j], b[j])
            out[todo] = found
            self._pairs.update(zip((keys[j] for j in todo), found.tolist(), strict=True))
        return out

    def _routed(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Route lengths from a[i] to b[i] through the route nodes, (n,) [m] (inf where
        there is none): ``pairwise``'s way round for pairs that do not see each other, by
        the same arithmetic, one pair per row instead of every pair."""
        if len(self._nodes) == 0:
            return np.full(len(a), np.inf)
        self._all_pairs()
        da, db = self._to_nodes(a), self._to_nodes(b)  # (n, k) each
        via_a = (da[:, :, None] + self._apsp[None, :, :]).min(axis=1)  # a -> u -> v
        return (via_a + db).min(axis=1)

    def _all_pairs(self) -> None:
        """The node-to-node route lengths (``_apsp``), once."""
        if self._apsp is None:
            from scipy.sparse.csgraph import dijkstra  # on first use: a start-up cost otherwise

            self._apsp = dijkstra(self.visibility_graph(self._nodes))

    def _to_nodes(self, p: np.ndarray) -> np.ndarray:
        """Straight lengths from each point of ``p`` (n, 2) to each route node it sees, inf
        where it does not, (n, k) [m]."""
        k = len(self._nodes)
        pp, nn = np.repeat(p, k, axis=0), np.tile(self._nodes, (len(p), 1))
        d = np.hypot(*(pp - nn).T)
        return np.where(self._visible(pp, nn), d, np.inf).reshape(len(p), k)

    def pairwise(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Route lengths from every point of ``a`` (n, 2) to every point of ``b`` (m, 2),
        (n, m) [m]: the straight distance where it keeps the margin, else the shortest way
        through the route nodes (inf where there is none)."""
        a, b = np.atleast_2d(a).astype(float), np.atleast_2d(b).astype(float)
        n, m = len(a), len(b)
        aa, bb = np.repeat(a, m, axis=0), np.tile(b, (n, 1))
        direct = np.hypot(*(aa - bb).T).reshape(n, m)
        if self.keep_out is None:
            return direct
        seen = self._visible(aa, bb).reshape(n, m)
        if seen.all() or len(self._nodes) == 0:
            return np.where(seen, direct, np.inf)
        self._all_pairs()
        # routed only where a pair is hidden: the rows and columns that hold one
        rows, cols = np.flatnonzero(~seen.all(axis=1)), np.flatnonzero(~seen.all(axis=0))
        da, db = self._to_nodes(a[rows]), self._to_nodes(b[cols])  # (n', k), (m', k)
        via = np.empty((len(rows), len(cols)))
        for i in range(0, len(rows), 8):  # a -> node u -> node v -> b, a few rows at a time
            via_a = (da[i : i + 8, :, None] + self._apsp[None, :, :]).min(axis=1)
            via[i : i + 8] = (via_a[:, None, :] + db[None, :, :]).min(axis=2)
        out = direct.copy()
        block = np.ix_(rows, cols)
        out[block] = np.where(seen[block], direct[block], via)
        return out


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


__all__ = ["Airspace", "build_no_fly", "build_region", "route_nodes"]
