"""The way home of the receding-horizon planner: margin-keeping routes to the exit round
no-fly zones and round what lies outside a non-convex region (``way_home``, ``WayHome``),
and the route's corners rounded at a turn radius (``corner``, ``round_corners``): what the
exit reserve prices and, with ``exit_reserve=dubins``, what rhc flies home.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from .. import dubins
from ..airspace import Airspace
from ..params import Scenario
from ..regions import boundary_tolerance_m
from .survey import SAMPLE_M

FIRST_LEG_BATCH = 16
"""How many of the shortest routes ``WayHome.first_leg`` tests for sight at a time: the
answer is the shortest one in sight, usually among the first few."""


class WayHome:
    """Shortest margin-keeping routes to one goal from many points on ``space``'s route
    graph (an ``Airspace``): each route's first leg and the length of the rest, so that a
    route's length is ``space.distance_to``'s. The nodes' lengths on are computed once; a
    point's route then takes one visibility test per node."""

    def __init__(self, space: Airspace, goal: tuple[float, float]) -> None:
        self.space = space
        self.goal = (float(goal[0]), float(goal[1]))
        nodes = space.nodes
        rest = space.distance_to(self.goal, nodes)
        on = np.isfinite(rest)  # nodes from which the goal can be reached
        self.nodes, self.rest = nodes[on], rest[on]
        self._next: np.ndarray | None = None  # each node's next on its route (-1: the goal)
        self._arcs: np.ndarray | None = None  # the rounded corners' arcs after each node [m]

    def first_leg(self, point: tuple[float, float]) -> tuple[tuple[float, float], float] | None:
        """Where the shortest route from ``point`` to the goal first turns (the goal if it is
        in sight) and the route's length from there [m]; None if there is no route."""
        (x, y), (gx, gy) = point, self.goal
        if self.space.clear(np.array([x, gx]), np.array([y, gy])):
            return self.goal, 0.0
        if not len(self.nodes):
            return None
        length = np.hypot(self.nodes[:, 0] - x, self.nodes[:, 1] - y) + self.rest
        order = np.argsort(length, kind="stable")
        for lo in range(0, len(order), FIRST_LEG_BATCH):  # the shortest routes tested first
            batch = order[lo : lo + FIRST_LEG_BATCH]
            legs = np.stack([np.broadcast_to((x, y), (len(batch), 2)), self.nodes[batch]], axis=1)
            seen = np.flatnonzero(self.space.clear_many(legs))
            if len(seen):
                j = batch[seen[0]]
                return (float(self.nodes[j, 0]), float(self.nodes[j, 1])), float(self.rest[j])
        return None

    def first_legs(
        self, point: tuple[float, float], count: int
    ) -> list[tuple[tuple[float, float], float]]:
        """``first_leg``'s alternatives: up to ``count`` first legs in sight of ``point``
        (the goal, if in sight, first), each with the length of its route's rest [m],
        shortest route first."""
        (x, y), (gx, gy) = point, self.goal
        legs: list[tuple[tuple[float, float], float]] = []
        if self.space.clear(np.array([x, gx]), np.array([y, gy])):
            legs.append((self.goal, 0.0))
        if not len(self.nodes):
            return legs
        length = np.hypot(self.nodes[:, 0] - x, self.nodes[:, 1] - y) + self.rest
        order = np.argsort(length, kind="stable")
        for lo in range(0, len(order), FIRST_LEG_BATCH):
            if len(legs) >= count:
                break
            batch = order[lo : lo + FIRST_LEG_BATCH]
            seen = self.space.clear_many(
                np.stack([np.broadcast_to((x, y), (len(batch), 2)), self.nodes[batch]], axis=1)
            )
            for j in batch[np.flatnonzero(seen)]:
                legs.append(
                    ((float(self.nodes[j, 0]), float(self.nodes[j, 1])), float(self.rest[j]))
                )
        return legs[:count]

    def _hops(self) -> np.ndarray:
        if self._next is None:  # the route graph's shortest-path tree to the goal, once
            graph = self.space.visibility_graph(np.vstack([self.goal, self.nodes]))
            from scipy.sparse.csgraph import dijkstra  # on first use, as in airspace

            _, pred = dijkstra(graph, indices=0, return_predecessors=True)
            self._next = pred[1:] - 1
        return self._next

    def _node(self, point: tuple[float, float]) -> int:
        return int(np.argmin(np.hypot(self.nodes[:, 0] - point[0], self.nodes[:, 1] - point[1])))

    def route_from(self, node: tuple[float, float]) -> np.ndarray:
        """The route's points from ``node`` (a first leg's end, the goal or a node) to the
        goal, both included, (k, 2) [m]: its length is ``first_leg``'s rest."""
        if node == self.goal:
            return np.array([self.goal])
        hops, j, points = self._hops(), self._node(node), []
        while j >= 0:
            points.append(self.nodes[j])
            j = int(hops[j])
        return np.vstack([*points, self.goal])

    def after(self, node: tuple[float, float]) -> tuple[float, float]:
        """The route's point after ``node`` (a node or the goal)."""
        j = int(self._hops()[self._node(node)])
        return self.goal if j < 0 else (float(self.nodes[j, 0]), float(self.nodes[j, 1]))

    def corner_arcs_m(self, node: tuple[float, float], radius_m: float) -> float:
        """Length of the arcs that round the route's corners after ``node`` (``round_corners``
        at ``radius_m``, the same for every call) [m]: what the way home flies at the rate
        bound past its first node."""
        hops = self._hops()
        if self._arcs is None:  # every node's corners after it, once
            arcs = np.full(len(self.nodes), np.nan)

            def after(j: int) -> float:
                chain = [j]
                while chain[-1] >= 0 and np.isnan(arcs[chain[-1]]):
                    chain.append(int(hops[chain[-1]]))
                total = 0.0 if chain[-1] < 0 else float(arcs[chain[-1]])
                for a in reversed(chain[:-1]):
                    b = int(hops[a])
                    if b >= 0:
                        c = self.nodes[hops[b]] if hops[b] >= 0 else self.goal
                        total += corner(self.nodes[a], self.nodes[b], c, radius_m)[2]
                    arcs[a] = total
                return total

            for j in range(len(self.nodes)):
                after(j)
            self._arcs = arcs
        return float(self._arcs[self._node(node)])


def corner(a, b, c, radius_m: float) -> tuple[float, float, float]:
    """The arc that rounds the corner b of the polyline a-b-c: how far before and after b
    it touches the legs, its radius (``radius_m``, less where half the shorter leg cannot
    hold it) and its length [m]."""
    d_in = np.subtract(b, a)
    d_out = np.subtract(c, b)
    l_in, l_out = float(np.hypot(*d_in)), float(np.hypot(*d_out))
    if l_in < 1e-9 or l_out < 1e-9:
        return 0.0, 0.0, 0.0
    turn = abs(
        math.remainder(math.atan2(d_out[1], d_out[0]) - math.atan2(d_in[1], d_in[0]), 2 * math.pi)
    )
    half = math.tan(0.5 * turn)
    if half < 1e-9:
        return 0.0, 0.0, 0.0
    tangent = min(radius_m * half, 0.5 * min(l_in, l_out))
    r = tangent / half
    return tangent, r, r * turn


def round_corners(points: np.ndarray, radius_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The polyline ``points`` (k, 2) with each inner corner rounded by ``corner``'s arc,
    sampled every ``survey.SAMPLE_M`` (its ends included) [m]."""
    xs, ys = [points[:1, 0]], [points[:1, 1]]
    here = points[0]
    for k in range(1, len(points)):
        b = points[k]
        if k == len(points) - 1:
            tangent = 0.0
        else:
            tangent, r, length = corner(points[k - 1], b, points[k + 1], radius_m)
        u_in = (b - points[k - 1]) / max(float(np.hypot(*(b - points[k - 1]))), 1e-9)
        to = b - tangent * u_in  # the straight runs to the arc
        n = max(1, int(math.ceil(float(np.hypot(*(to - here))) / SAMPLE_M)))
        f = np.linspace(1.0 / n, 1.0, n)
        xs.append(here[0] + f * (to[0] - here[0]))
        ys.append(here[1] + f * (to[1] - here[1]))
        here = to
        if tangent > 0.0:
            u_out = (points[k + 1] - b) / float(np.hypot(*(points[k + 1] - b)))
            sign = 1.0 if u_in[0] * u_out[1] - u_in[1] * u_out[0] > 0 else -1.0
            h0 = math.atan2(u_in[1], u_in[0])
            m = max(1, int(math.ceil(length / SAMPLE_M)))
            ax, ay, _ = dubins.advance(
                (float(to[0]), float(to[1]), h0),
                "L" if sign > 0 else "R",
                np.linspace(length / m, length, m),
                r,
            )
            xs.append(ax)
            ys.append(ay)
            here = np.array([ax[-1], ay[-1]])
    return np.concatenate(xs), np.concatenate(ys)


def way_home(region, airspace: Airspace, scenario: Scenario) -> WayHome | None:
    """The routes home of ``RecedingHorizonPlanner.home``: None where a straight line serves
    (a convex region without zones); around the zones' keep-out where only they are in
    the way (the region is convex with them filled in); else also around everything
    outside the region, where a step may not end (eqs. (6a)-(6b)), but for the exit's
    capture circle, where the mission ends.

    "Outside" lies beyond the region grown by ``regions.boundary_tolerance_m``, so that the
    boundary, where an exit usually is, is free; routes pass its corners a turn radius
    off, as they pass the zones'.
    """
    tol = boundary_tolerance_m(region)
    filled = region if airspace.empty else shapely.union(region, airspace.no_fly)
    if shapely.contains(shapely.buffer(filled, tol), shapely.convex_hull(filled)):
        return None if airspace.empty else WayHome(airspace, scenario.exit_xy)
    home = shapely.Point(scenario.exit_xy).buffer(scenario.capture_radius_m)
    free = shapely.buffer(shapely.union(region, home), tol)
    frame = shapely.box(*shapely.buffer(free, airspace.turn_radius_m).bounds)
    outside = shapely.difference(frame, free)
    if not airspace.empty:
        outside = shapely.union(outside, airspace.keep_out)
    return WayHome(Airspace(outside, 0.0, airspace.turn_radius_m), scenario.exit_xy)


__all__ = ["WayHome", "corner", "round_corners", "way_home"]
