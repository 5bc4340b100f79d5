"""The survey machinery the pattern planners share: their settings, the reference path,
the budget, and the builder that joins legs into a path under the budget.

Each pattern is built once as a reference path from the entry pose: a sequence of legs
(lanes or rings, from the pattern's own module) joined by Dubins paths at the turn radius,
and closed by a Dubins leg to the exit. Legs are added while the whole path, the exit leg
included, fits the budget under the project's power model (energy constraint) or the time
limit (time constraint), keeping ``energy_margin`` in reserve for tracking; the last leg is
shortened to fit. No-fly zones are kept out of the lanes and rings (by the turn radius) and
out of every connection; a connection that cannot avoid one is not taken. The vehicle then
follows the path with :mod:`.follower`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .. import dubins
from ..energy import PowerModel
from ..kinematics import load_factor
from ..params import ParameterError, Scenario, finite, optional_finite


@dataclass(frozen=True)
class SurveySettings:
    """A survey pattern's own settings (the ``planner.*`` keys of boustrophedon and spiral).

    Attributes
    ----------
    sweep_angle_deg : lane direction of the boustrophedon, from the x axis [deg]; None
        picks the one with the fewest lanes (spiral ignores it).
    guidance_s : how often the follower updates its turn-rate command: the step [s].
    energy_margin : fraction of the battery a pattern keeps in reserve for tracking [-].
    """

    STEP_KEY: ClassVar[str] = "planner.guidance_s"

    sweep_angle_deg: float | None = None
    guidance_s: float = 0.5
    energy_margin: float = 0.03

    def __post_init__(self) -> None:
        if not self.guidance_s > 0:
            raise ParameterError(f"planner.guidance_s={self.guidance_s!r}: must be > 0 [s]")
        if not 0 <= self.energy_margin < 1:
            raise ParameterError(f"planner.energy_margin={self.energy_margin!r}: must be in [0, 1)")

    @property
    def step_s(self) -> float:
        """The follower's step: ``guidance_s`` [s]."""
        return self.guidance_s

    @classmethod
    def from_conf(cls, node: dict) -> SurveySettings:
        """From the ``planner`` group's keys, checked."""
        return cls(
            sweep_angle_deg=optional_finite(node["sweep_angle_deg"], "planner.sweep_angle_deg"),
            guidance_s=finite(node["guidance_s"], "planner.guidance_s"),
            energy_margin=finite(node["energy_margin"], "planner.energy_margin"),
        )


SAMPLE_M = 1.0
"""Spacing of the reference path's samples [m]."""


@dataclass
class RefPath:
    """A sampled reference path: positions, headings, turn rates and where the exit leg starts."""

    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    omega: np.ndarray
    exit_start: int
    legs: int

    @property
    def s(self) -> np.ndarray:
        return np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(self.x), np.diff(self.y)))))


def _polyline_omega(x, y, psi, speed):
    """Turn rate along a sampled path from its heading changes [rad/s]."""
    ds = np.hypot(np.diff(x), np.diff(y))
    dpsi = np.angle(np.exp(1j * np.diff(psi)))
    w = np.where(ds > 1e-9, dpsi * speed / np.maximum(ds, 1e-9), 0.0)
    return np.concatenate((w, [0.0]))


def _headings(x, y):
    dx, dy = np.diff(x), np.diff(y)
    h = np.arctan2(dy, dx)
    return np.unwrap(np.concatenate((h, h[-1:])))


class Budget:
    """What a stretch of path costs against the mission's budget (energy [J] or time [s])."""

    def __init__(self, scenario: Scenario, energy_margin: float) -> None:
        s = scenario.settings
        self.speed = scenario.vehicle.speed_m_s
        self.bound = scenario.omega_bound_rad_s
        self.power = PowerModel.build(scenario.vehicle, scenario.battery, s.power_mode, s.power_law)
        self.energy = s.constraint == "energy"
        total = scenario.battery.usable_energy_j if self.energy else s.duration_s
        if not self.energy:  # the battery also bounds a time-constrained pattern
            total = min(total, scenario.battery.usable_energy_j / self.power.power_w(1.0))
        self.limit = total * (1.0 - energy_margin)

    def cost(self, x, y, omega) -> float:
        ds = np.hypot(np.diff(x), np.diff(y))
        if not self.energy:
            return float(ds.sum() / self.speed)
        # a corner sharper than the bound is flown as a turn at the bound
        w = np.clip(omega[:-1], -self.bound, self.bound)
        p = self.power.power_w(load_factor(w, self.speed))
        return float(np.sum(p * ds / self.speed))


class PatternBuilder:
    """Builds the reference path of a pattern from a list of candidate legs."""

    def __init__(
        self,
        scenario: Scenario,
        region: BaseGeometry,
        no_fly: BaseGeometry,
        energy_margin: float = 0.03,
    ) -> None:
        self.scenario = scenario
        self.speed = scenario.vehicle.speed_m_s
        self.radius_m = self.speed / scenario.omega_bound_rad_s  # tightest allowed turn
        self.region = region
        self.no_fly = None if no_fly.is_empty else no_fly
        if self.no_fly is not None:
            # connections keep a quarter turn radius off the zones (room for tracking error);
            # routes around them run on the corners of the zones grown by 0.6 turn radius
            self.keep_out = no_fly.buffer(0.25 * self.radius_m)
            shapely.prepare(self.keep_out)
            grown = no_fly.buffer(0.6 * self.radius_m, join_style="mitre").simplify(1.0)
            self.corners = shapely.get_coordinates(grown.boundary)
        self.budget = Budget(scenario, energy_margin)
        ex, ey = scenario.exit_xy
        self.exit = (ex, ey)

    # -- connections -------------------------------------------------------------------------
    def _clear(self, x, y) -> bool:
        if self.no_fly is None:
            return True
        return not shapely.intersects(self.keep_out, shapely.LineString(np.column_stack([x, y])))

    def route(self, a, b) -> np.ndarray | None:
        """Shortest polyline from ``a`` to ``b`` around the no-fly zones (visibility graph)."""
        from scipy.sparse.csgraph import dijkstra

        nodes = np.vstack([a, b, self.corners])
        n = len(nodes)
        segs = shapely.linestrings(
            np.stack([np.repeat(nodes, n, axis=0), np.tile(nodes, (n, 1))], axis=1)
        )
        free = ~shapely.intersects(self.keep_out, segs)
        length = np.hypot(*(np.repeat(nodes, n, axis=0) - np.tile(nodes, (n, 1))).T)
        graph = np.where(free & (length > 0), length, 0.0).reshape(n, n)
        dist, pred = dijkstra(graph, indices=0, return_predecessors=True)
        if not np.isfinite(dist[1]):
            return None
        order, k = [1], 1
        while k != 0:
            k = pred[k]
            order.append(k)
        return nodes[order[::-1]]

    def connect(self, start, goal):
        """The shortest Dubins path from ``start`` to ``goal`` clear of no-fly zones, sampled;
        if every word crosses one, the shortest route around them (the follower rounds its
        corners)."""
        leg = self._dubins(start, goal)
        if leg is not None or self.no_fly is None:
            return leg
        pts = self.route(start[:2], goal[:2])
        if pts is None:
            return None
        line = shapely.LineString(pts)
        k = max(2, int(math.ceil(line.length / SAMPLE_M)) + 1)
        xy = shapely.get_coordinates(
            shapely.line_interpolate_point(line, np.linspace(0, line.length, k))
        )
        psi = _headings(xy[:, 0], xy[:, 1])
        return xy[:, 0], xy[:, 1], psi, _polyline_omega(xy[:, 0], xy[:, 1], psi, self.speed)

    def _dubins(self, start, goal):
        for path in dubins.all_paths(start, goal, self.radius_m):
            x, y, p = dubins.sample(path, step_m=SAMPLE_M)
            if self._clear(x, y):
                sign = {"L": 1.0, "R": -1.0, "S": 0.0}
                w = np.concatenate(
                    [
                        np.full(
                            max(1, math.ceil(seg.length_m / SAMPLE_M)),
                            sign[seg.kind] * self.speed / self.radius_m,
                        )
                        for seg in path.segments
                        if seg.length_m > 0
                    ]
                    + [[0.0]]
                )
                w = w[: len(x)] if len(w) >= len(x) else np.pad(w, (0, len(x) - len(w)))
                return x, y, p, w
        return None

    def exit_leg(self, pose):
        """The shortest clear leg from ``pose`` to the exit over 16 arrival headings, cut where
        it enters the capture radius (the mission ends there, so the budget stops there too)."""
        best = None
        for h in np.linspace(0, 2 * math.pi, 16, endpoint=False):
            leg = self.connect(pose, (*self.exit, h))
            if leg is None:
                continue
            d = np.hypot(leg[0] - self.exit[0], leg[1] - self.exit[1])
            inside = np.flatnonzero(d <= self.scenario.capture_radius_m)
            cut = int(inside[0]) + 1 if inside.size else len(d)
            leg = tuple(a[: max(cut, 2)] for a in leg)
            if best is None or len(leg[0]) < len(best[0]):
                best = leg
        return best

    # -- assembly ----------------------------------------------------------------------------
    def assemble(self, legs, pose=None, spent: float = 0.0) -> tuple[RefPath, list]:
        """Join legs in the order of their keys (lanes across the area, rings inwards); among
        legs of the same key the nearest first, each flown from its nearer end; energy-aware.

        Starts at ``pose`` (default the entry) with ``spent`` of the budget used; returns the
        path and the legs (or rest of a shortened leg) it leaves for later."""
        if pose is None:
            e = self.scenario.entry
            pose = (e.x_m, e.y_m, e.psi_rad)
        parts: list[tuple] = []
        remaining = list(legs)
        n_legs = 0
        while remaining:
            choice = self._next_leg(pose, remaining)
            if choice is None:
                break
            idx, conn, (lx, ly, _) = choice
            lp = _headings(lx, ly)
            lw = _polyline_omega(lx, ly, lp, self.speed)
            c_cost = self.budget.cost(conn[0], conn[1], conn[3])
            full = self._fits(spent + c_cost, lx, ly, lp, lw, len(lx))
            if full is None:
                break
            keep = full
            parts += [conn, (lx[:keep], ly[:keep], lp[:keep], lw[:keep])]
            spent += c_cost + self.budget.cost(lx[:keep], ly[:keep], lw[:keep])
            pose = (float(lx[keep - 1]), float(ly[keep - 1]), float(lp[keep - 1]))
            key = remaining.pop(idx)[2]
            n_legs += 1
            if keep < len(lx):
                remaining.append((lx[keep - 1 :], ly[keep - 1 :], key))  # the rest, for later
                break
        home = self.exit_leg(pose)
        if home is None:  # no clear Dubins leg: head straight for the exit and let L1 steer
            home = (
                np.array([pose[0], self.exit[0]]),
                np.array([pose[1], self.exit[1]]),
                np.array([pose[2], pose[2]]),
                np.zeros(2),
            )
        body = [
            np.concatenate([p[i] for p in parts]) if parts else np.array([(*pose, 0.0)[i]])
            for i in range(4)
        ]
        exit_start = len(body[0])
        x, y, p, w = (np.concatenate((body[i], home[i])) for i in range(4))
        keep = np.concatenate(([True], np.hypot(np.diff(x), np.diff(y)) > 1e-6))
        exit_start = int(np.count_nonzero(keep[:exit_start]))
        path = RefPath(x[keep], y[keep], np.unwrap(p[keep]), w[keep], exit_start, n_legs)
        return path, remaining

    def _next_leg(self, pose, legs):
        """The leg (and direction) whose clear connection from ``pose`` is shortest."""
        best = None
        first = min(leg[2] for leg in legs)
        for i, (lx, ly, key) in enumerate(legs):
            if key != first:
                continue
            closed = len(lx) > 2 and math.hypot(lx[0] - lx[-1], ly[0] - ly[-1]) < 1e-6
            if closed:
                lx, ly = _rotate_ring_to((lx, ly), pose[0], pose[1])
            for fx, fy in ((lx, ly), (lx[::-1], ly[::-1])):
                if len(fx) < 2:
                    continue
                h = math.atan2(fy[1] - fy[0], fx[1] - fx[0])
                conn = self.connect(pose, (fx[0], fy[0], h))
                if conn is None:
                    continue
                if best is None or len(conn[0]) < len(best[1][0]):
                    best = (i, conn, (fx, fy, key))
        return best

    def _fits(self, spent, lx, ly, lp, lw, n) -> int | None:
        """The most samples of a leg that still leave the exit leg within the budget."""

        def ok(k: int) -> bool:
            home = self.exit_leg((float(lx[k - 1]), float(ly[k - 1]), float(lp[k - 1])))
            if home is None:
                return False
            total = (
                spent
                + self.budget.cost(lx[:k], ly[:k], lw[:k])
                + self.budget.cost(home[0], home[1], home[3])
            )
            return total <= self.budget.limit

        if ok(n):
            return n
        lo, hi = 1, n
        if not ok(lo + 1):
            return None
        while hi - lo > 1:
            mid = (lo + hi) // 2
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        return lo


def allowed_area(region: BaseGeometry, no_fly: BaseGeometry, clearance_m: float):
    """Where a pattern may lay its legs: the region less the no-fly zones grown by a turn radius."""
    if no_fly.is_empty:
        return region
    return region.difference(no_fly.buffer(clearance_m))


def _rotate_ring_to(leg, x, y):
    """A closed ring started at its point nearest (x, y)."""
    lx, ly = leg[0], leg[1]
    i = int(np.argmin(np.hypot(lx - x, ly - y)))
    return np.concatenate((lx[i:], lx[1 : i + 1])), np.concatenate((ly[i:], ly[1 : i + 1]))
