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
from contextlib import contextmanager
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .. import dubins
from ..airspace import Airspace
from ..energy import PowerModel
from ..footprint import Footprint
from ..kinematics import load_factor
from ..params import ParameterError, Scenario, finite, optional_finite
from ..wind import ground_speed, ground_turn_radius_m, path_time_s


@dataclass(frozen=True)
class SurveySettings:
    """A survey pattern's own settings (the ``planner.*`` keys of boustrophedon and spiral).

    Attributes
    ----------
    sweep_angle_deg : lane direction of the boustrophedon, from the x axis [deg]; None
        chooses it: the direction whose layout covers the most under the budget from this
        entry to this exit (spiral ignores it).
    side_overlap_pct : how much neighbouring lanes' (or rings') footprints overlap, in per
        cent of the footprint width 2 r: the spacing is 2 r (1 - side_overlap_pct / 100) [%];
        a camera's lanes are spaced by its sidelap instead (``lane_spacing_m``).
    min_lane_m : a lane piece shorter than this across the field is not flown (its
        neighbours' footprints cover most of it) [m] (spiral ignores it).
    guidance_s : how often the follower updates its turn-rate command: the step [s].
    energy_margin : fraction of the battery a pattern keeps in reserve for tracking [-].
    remnants : after the pattern, spend what the budget still holds beyond the way home on
        flying over the uncovered remnants it left (``PatternBuilder.visit_remnants``) [-].
    """

    STEP_KEY: ClassVar[str] = "planner.guidance_s"

    sweep_angle_deg: float | None = None
    side_overlap_pct: float = 2.0
    min_lane_m: float = 50.0
    guidance_s: float = 0.5
    energy_margin: float = 0.02
    remnants: bool = True

    def __post_init__(self) -> None:
        if not self.guidance_s > 0:
            raise ParameterError(f"planner.guidance_s={self.guidance_s!r}: must be > 0 [s]")
        if not 0 <= self.energy_margin < 1:
            raise ParameterError(f"planner.energy_margin={self.energy_margin!r}: must be in [0, 1)")
        if not 0 <= self.side_overlap_pct <= 50:
            raise ParameterError(
                f"planner.side_overlap_pct={self.side_overlap_pct!r}: must be in [0, 50] [%]"
            )
        if not self.min_lane_m >= 0:
            raise ParameterError(f"planner.min_lane_m={self.min_lane_m!r}: must be >= 0 [m]")
        if self.sweep_angle_deg is not None and not abs(self.sweep_angle_deg) <= 360:
            raise ParameterError(
                f"planner.sweep_angle_deg={self.sweep_angle_deg!r}: must be in [-360, 360] "
                "[deg], or null (chosen by the coverage it yields)"
            )

    @property
    def step_s(self) -> float:
        """The follower's step: ``guidance_s`` [s]."""
        return self.guidance_s

    @property
    def shortest_step_s(self) -> float:
        """Every step is ``guidance_s`` [s]."""
        return self.guidance_s

    def lane_spacing_m(self, footprint) -> float:
        """Distance between neighbouring lanes or rings for the scenario's footprint [m]: a
        disc's 2 r (1 - side_overlap_pct / 100), a camera's swath (1 - sensor.sidelap_pct /
        100), which ``side_overlap_pct`` does not change (``footprint``)."""
        return footprint.lane_spacing_m(self.side_overlap_pct)

    @classmethod
    def from_conf(cls, node: dict) -> SurveySettings:
        """From the ``planner`` group's keys, checked."""
        return cls(
            sweep_angle_deg=optional_finite(node["sweep_angle_deg"], "planner.sweep_angle_deg"),
            side_overlap_pct=finite(node["side_overlap_pct"], "planner.side_overlap_pct"),
            min_lane_m=finite(node["min_lane_m"], "planner.min_lane_m"),
            guidance_s=finite(node["guidance_s"], "planner.guidance_s"),
            energy_margin=finite(node["energy_margin"], "planner.energy_margin"),
            remnants=bool(node["remnants"]),
        )


REMNANT_MIN_FRACTION = 0.002
"""An uncovered piece smaller than this fraction of the region is not worth a visit (0.2 %:
2,000 m^2 of a 1 km^2 field, a quarter of the disc's footprint) [-]."""
REMNANT_VISITS = 8
"""At most this many remnant visits after a pattern."""
REMNANT_CANDIDATES = 4
"""The largest this many uncovered pieces are priced for each visit."""

IN_FLIGHT_RESERVE = 0.5
"""A re-plan in flight keeps ``energy_margin`` of what is still to fly, but never less than
this fraction of the plan's reserve (``Budget.flown_to``): the 6-DOF's overhead over the
last few per cent of a flight, turns home included, swings by a few per cent of that rest
around the mean the re-plan prices it at, and a reserve that shrinks with the rest to
nothing would leave nothing for that swing. Half the plan's reserve: with none, two of 34
benchmark runs ran dry 3 and 10 m short of the capture circle; half still lets the final
re-plan spend all but about 1 % of the budget [-]. In a wind it is the whole plan's reserve
(the overhead so far depends on the headings flown, so it does not price the rest)."""

WIND_TURN_AUTHORITY = 0.9
"""In a wind (wind-aware), the share of the turn-rate bound a pattern's turns are laid out
for: at the whole bound the turn asks for all of it where the wind is behind, the follower
has none left to correct the 6-DOF's drift, and a boustrophedon turn in 7.12 m/s from 315
deg flew 21.9 m into the no-fly margin of za_barley_farmstead (1.5 m into the zone)."""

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


def polyline_omega(x, y, psi, speed):
    """Turn rate along a sampled path from its heading changes [rad/s]."""
    ds = np.hypot(np.diff(x), np.diff(y))
    dpsi = np.angle(np.exp(1j * np.diff(psi)))
    w = np.where(ds > 1e-9, dpsi * speed / np.maximum(ds, 1e-9), 0.0)
    return np.concatenate((w, [0.0]))


def headings(x, y):
    """Heading of a sampled path at each sample, unwrapped (the last repeats) [rad]."""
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
        self.total = total  # what the mission has [J or s]
        self.margin = energy_margin
        self.limit = total * (1.0 - energy_margin)  # what a plan may spend
        self.scale = 1.0  # what flying costs over the prices below (``priced_at``)
        self.wind = scenario.planning_wind_ne_m_s  # (0, 0) in calm air or when unaware
        self.in_wind = not scenario.wind.calm  # the air moves, planned for or not

    @contextmanager
    def priced_at(self, scale: float):
        """Price paths at ``scale`` times their model's cost inside the block: a re-plan in
        flight prices the rest at the overhead the executor has shown over the plan."""
        before, self.scale = self.scale, float(scale)
        try:
            yield self
        finally:
            self.scale = before

    @contextmanager
    def flown_to(self, spent: float, scale: float):
        """Re-plan in flight inside the block, with ``spent`` of the budget used [J or s]:
        the rest priced at ``scale`` times its model's cost (the overhead the executor has
        shown, ``priced_at``) and the reserve ``energy_margin`` of what is still to fly
        (but at least ``IN_FLIGHT_RESERVE`` of the plan's), not of the whole budget.
        Before take-off the margin is a guess at the executor's overhead over the whole
        flight; in flight the overhead is measured and priced in, so the reserve need only
        cover its drift over the rest, and keeping the whole budget's margin to the end
        would leave it unspent at the exit. In a wind the reserve stays the plan's."""
        before = self.limit
        # in a wind the overhead so far depends on the headings flown so far, so it does
        # not say what the rest will cost: the reserve stays the plan's
        floor = 1.0 if self.in_wind else IN_FLIGHT_RESERVE
        reserve = self.margin * max(self.total - spent, floor * self.total)
        self.limit = max(before, self.total - reserve)
        try:
            with self.priced_at(scale):
                yield self
        finally:
            self.limit = before

    def per_metre(self, lanes_rad: float | None = None) -> tuple[float, float]:
        """What a metre of straight flight and of a turn at the bound cost [J/m or s/m].

        In a wind (wind-aware) a metre takes 1 / ground speed: the straight price is the
        mean of flying it both ways along ``lanes_rad`` (lanes are flown back and forth), or
        over every direction without one; a turn's over every direction."""
        if self.wind == (0.0, 0.0):
            if not self.energy:
                return self.scale / self.speed, self.scale / self.speed
            level = float(self.power.power_w(1.0))
            turn = float(self.power.power_w(load_factor(self.bound, self.speed)))
            return self.scale * level / self.speed, self.scale * turn / self.speed
        every = np.linspace(0.0, 2.0 * np.pi, 72, endpoint=False)
        around = float(np.mean(1.0 / ground_speed(self.speed, self.wind, every)))
        straight = around
        if lanes_rad is not None:
            both = ground_speed(self.speed, self.wind, np.array([lanes_rad, lanes_rad + np.pi]))
            straight = float(np.mean(1.0 / both))
        per_s = (straight, around)
        if not self.energy:
            return self.scale * per_s[0], self.scale * per_s[1]
        level = float(self.power.power_w(1.0))
        turn = float(self.power.power_w(load_factor(self.bound, self.speed)))
        return self.scale * level * per_s[0], self.scale * turn * per_s[1]

    def segment_costs(self, x, y, omega) -> np.ndarray:
        """What flying each segment of the sampled path (x, y) with turn rates ``omega``
        costs [J or s]: its time (length over the airspeed; in a wind, wind-aware, over the
        ground speed along it, ``wind.path_time_s``) at the power of its turn."""
        if self.wind == (0.0, 0.0):
            ds = np.hypot(np.diff(x), np.diff(y))
            if not self.energy:
                return self.scale * ds / self.speed
            # a corner sharper than the bound is flown as a turn at the bound
            w = np.clip(omega[:-1], -self.bound, self.bound)
            p = self.power.power_w(load_factor(w, self.speed))
            return self.scale * p * ds / self.speed
        t = path_time_s(np.asarray(x), np.asarray(y), self.speed, self.wind)
        if not self.energy:
            return self.scale * t
        w = np.clip(omega[:-1], -self.bound, self.bound)
        return self.scale * self.power.power_w(load_factor(w, self.speed)) * t

    def cost(self, x, y, omega) -> float:
        """What flying the sampled path (x, y) with turn rates ``omega`` costs [J or s]."""
        return float(np.sum(self.segment_costs(x, y, omega)))


class PatternBuilder:
    """Builds the reference path of a pattern: Dubins connections that keep the no-fly
    margin, legs joined under the budget, the leg home."""

    def __init__(
        self,
        scenario: Scenario,
        region: BaseGeometry,
        airspace: Airspace,
        footprint: Footprint,
        energy_margin: float = SurveySettings.energy_margin,
        remnants: bool = SurveySettings.remnants,
    ) -> None:
        self.scenario = scenario
        self.remnants = remnants
        self.footprint = footprint
        self.speed = scenario.vehicle.speed_m_s
        # the tightest turn over the ground: at the bound, or in a wind (wind-aware) the one
        # WIND_TURN_AUTHORITY of the bound still flies all the way round
        # (``wind.ground_turn_radius_m``), the rest left to the follower's corrections
        wind = math.hypot(*scenario.planning_wind_ne_m_s)
        rate = scenario.omega_bound_rad_s * (WIND_TURN_AUTHORITY if wind > 0 else 1.0)
        self.radius_m = ground_turn_radius_m(self.speed, wind, rate)
        self.region = region
        self.airspace = airspace
        self.budget = Budget(scenario, energy_margin)
        ex, ey = scenario.exit_xy
        self.exit = (ex, ey)

    # -- connections -------------------------------------------------------------------------
    def _clear(self, x, y) -> bool:
        return self.airspace.clear(x, y)

    def _sampled(self, path: dubins.DubinsPath):
        """A Dubins path's samples with the turn rate of each: x, y, psi, omega."""
        x, y, p = dubins.sample(path, step_m=SAMPLE_M)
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

    def connect(self, start, goal, capture_m: float | None = None):
        """The shortest Dubins path from ``start`` to ``goal`` that keeps the no-fly margin,
        sampled (x, y, psi, omega); if every word enters the keep-out, Dubins paths through
        the nodes of the shortest route round the zones (each node passed along the
        route's bisector); None if that too enters it. With ``capture_m`` the path ends
        where it comes within that distance of the goal (and only that much must be clear)."""
        leg = self._dubins(start, goal, capture_m)
        if leg is not None or self.airspace.empty:
            return leg
        return self._routed(start, goal, capture_m)

    def _routed(self, start, goal, capture_m: float | None = None):
        pts = self.airspace.route(start[:2], goal[:2])
        if pts is None:
            return None
        poses = [tuple(start)]
        for i in range(1, len(pts) - 1):
            d_in, d_out = pts[i] - pts[i - 1], pts[i + 1] - pts[i]
            u = d_in / max(np.hypot(*d_in), 1e-9) + d_out / max(np.hypot(*d_out), 1e-9)
            poses.append((float(pts[i][0]), float(pts[i][1]), math.atan2(u[1], u[0])))
        if len(goal) < 3:  # a free arrival heading: along the route's last segment
            d = pts[-1] - pts[-2]
            goal = (float(goal[0]), float(goal[1]), math.atan2(d[1], d[0]))
        poses.append(tuple(goal))
        pieces = []
        for i, (p0, p1) in enumerate(zip(poses[:-1], poses[1:], strict=True)):
            piece = self._dubins(p0, p1, capture_m if i == len(poses) - 2 else None, goal[:2])
            if piece is None:
                return None
            pieces.append(piece if not pieces else tuple(a[1:] for a in piece))
        return tuple(np.concatenate([p[i] for p in pieces]) for i in range(4))

    def _dubins(self, start, goal, capture_m: float | None = None, target=None):
        tx, ty = (goal[0], goal[1]) if target is None else target
        for path in dubins.all_paths(start, goal, self.radius_m):
            leg = self._sampled(path)
            if capture_m is not None:
                leg = self._cut_at(leg, capture_m, (tx, ty))
            if self._clear(leg[0], leg[1]):
                return leg
        return None

    def _cut_at(self, leg, capture_m: float, target=None):
        """A sampled leg up to where it first comes within ``capture_m`` of ``target``
        (default the exit)."""
        tx, ty = self.exit if target is None else target
        d = np.hypot(leg[0] - tx, leg[1] - ty)
        inside = np.flatnonzero(d <= capture_m)
        cut = int(inside[0]) + 1 if inside.size else len(d)
        return tuple(a[: max(cut, 2)] for a in leg)

    def exit_leg(self, pose):
        """The shortest clear leg from ``pose`` to the exit, cut where it enters the capture
        radius (the mission ends there, so the budget stops there too): the turn towards the
        exit and straight on (the shortest path with a free arrival heading, Dubins 1957),
        or else the shortest clear Dubins path over 16 arrival headings, or else round the
        zones."""
        capture = self.scenario.capture_radius_m
        for path in dubins.to_point_paths(pose, self.exit, self.radius_m):
            leg = self._cut_at(self._sampled(path), capture)
            if self._clear(leg[0], leg[1]):
                return leg
        best = None
        for h in np.linspace(0, 2 * math.pi, 16, endpoint=False):
            leg = self._dubins(pose, (*self.exit, h), capture)
            if leg is not None and (best is None or len(leg[0]) < len(best[0])):
                best = leg
        if best is None and not self.airspace.empty:
            best = self._routed(pose, self.exit, capture)
        return best

    # -- assembly ----------------------------------------------------------------------------
    def assemble(
        self, legs, pose=None, spent: float = 0.0, uncovered: BaseGeometry | None = None
    ) -> tuple[RefPath, list]:
        """Join legs in the order of their keys (lanes across the area, rings inwards); among
        legs of the same key the nearest first, each flown from its nearer end; energy-aware.

        Starts at ``pose`` (default the entry) with ``spent`` of the budget used and
        ``uncovered`` (default: the whole region) still to see; returns the path and the
        legs (or rest of a shortened leg) it leaves for later."""
        spent_before = spent
        if pose is None:
            e = self.scenario.entry
            pose = (e.x_m, e.y_m, e.psi_rad)
        parts: list[tuple] = []
        remaining = list(legs)
        n_legs = 0
        while remaining:
            choice = self._next_leg(pose, remaining)
            if choice is None:  # no leg of this key is reachable from here: the next key
                first = min(leg[2] for leg in remaining)
                remaining = [leg for leg in remaining if leg[2] != first]
                continue
            idx, conn, (lx, ly, _) = choice
            lp = headings(lx, ly)
            lw = polyline_omega(lx, ly, lp, self.speed)
            c_cost = self.budget.cost(conn[0], conn[1], conn[3])
            full = self.fits(spent + c_cost, lx, ly, lp, lw, len(lx))
            if full is None:  # too far to start and still get home: try the others
                remaining.pop(idx)
                continue
            keep = full
            parts += [conn, (lx[:keep], ly[:keep], lp[:keep], lw[:keep])]
            spent += c_cost + self.budget.cost(lx[:keep], ly[:keep], lw[:keep])
            pose = (float(lx[keep - 1]), float(ly[keep - 1]), float(lp[keep - 1]))
            key = remaining.pop(idx)[2]
            n_legs += 1
            if keep < len(lx):
                remaining.append((lx[keep - 1 :], ly[keep - 1 :], key))  # the rest, for later
                break
        return self.finish(parts, pose, n_legs, spent_before, uncovered), remaining

    def finish(
        self,
        parts: list[tuple],
        pose,
        n_legs: int,
        spent: float = 0.0,
        uncovered: BaseGeometry | None = None,
        remnants: bool | None = None,
    ) -> RefPath:
        """The reference path of sampled pieces (x, y, psi, omega each) ending at ``pose``,
        then the remnant visits the budget pays for (``remnants``, default the builder's;
        ``spent`` of the budget used before the pieces, ``uncovered`` still to see before
        them, default the region), closed by the leg home; ``ParameterError`` if there is
        no way home."""
        if (self.remnants if remnants is None else remnants) and parts:
            parts, pose = self.visit_remnants(list(parts), pose, spent, uncovered)
        home = self.exit_leg(pose)
        if home is None:
            raise ParameterError(no_way_home(self.scenario, pose))
        body = [
            np.concatenate([p[i] for p in parts]) if parts else np.array([(*pose, 0.0)[i]])
            for i in range(4)
        ]
        exit_start = len(body[0])
        x, y, p, w = (np.concatenate((body[i], home[i])) for i in range(4))
        keep = np.concatenate(([True], np.hypot(np.diff(x), np.diff(y)) > 1e-6))
        exit_start = int(np.count_nonzero(keep[:exit_start]))
        return RefPath(x[keep], y[keep], np.unwrap(p[keep]), w[keep], exit_start, n_legs)

    def visit_remnants(
        self,
        parts: list[tuple],
        pose,
        spent: float = 0.0,
        uncovered: BaseGeometry | None = None,
        last: bool = False,
    ) -> tuple[list[tuple], tuple]:
        """Fly over what the pattern leaves uncovered while the budget pays for it.

        A pattern's lanes and rings keep a footprint's reach inside the area, so they leave
        its sharp corners, slivers between rings and lanes, and what they could not reach
        (a lane too short, a piece cut off); a pattern that fits the field with budget to
        spare goes home with it unused. Here, after the pattern, the largest uncovered
        pieces of the region (of at least ``REMNANT_MIN_FRACTION`` of it) are candidates:
        the vehicle flies a Dubins path that keeps the no-fly margin to the centre of a
        piece's largest inscribed circle, heading away from where it is; each visit is
        the one that covers the most per unit of budget among those whose cost and the
        way home from their end fit the budget; up to ``REMNANT_VISITS`` visits. What the
        path sees is its footprint's sweep, as the mission scores it. ``spent``: the budget
        used before ``parts``; ``uncovered``: what was still to see before them.

        With ``last`` (the final re-plan in flight: every leg flown, the battery really
        left known), once no whole visit fits, one more is flown part of the way
        (``_part_visit``): otherwise what a whole visit costs more than is left goes home
        unspent. Before then a part visit would spend what later legs may still use.
        In a wind the follower asks for none: the overhead measured so far depends on the
        headings flown, and a visit cut to the budget's limit ran dry 0.4 m short.
        """
        spent += sum(self.budget.cost(p[0], p[1], p[3]) for p in parts)
        left = self.region if uncovered is None else uncovered
        if parts:
            body = [np.concatenate([p[i] for p in parts]) for i in range(3)]
            left = shapely.difference(left, self.footprint.sweep(*body))
        keep_out = None if self.airspace.empty else self.airspace.keep_out
        least = REMNANT_MIN_FRACTION * self.region.area
        level, _ = self.budget.per_metre()
        for _ in range(REMNANT_VISITS):
            pieces = [g for g in shapely.get_parts(left) if g.area >= least]
            pieces = sorted(pieces, key=lambda g: -g.area)[:REMNANT_CANDIDATES]
            options, reachable = [], []
            for piece in pieces:
                tx, ty = shapely.get_coordinates(shapely.maximum_inscribed_circle(piece))[0]
                if keep_out is not None and shapely.intersects_xy(keep_out, tx, ty):
                    continue
                h = math.atan2(ty - pose[1], tx - pose[0])
                leg = self.connect(pose, (float(tx), float(ty), h))
                if leg is None:
                    continue
                reachable.append(leg)
                cost = self.budget.cost(leg[0], leg[1], leg[3])
                home_least = level * math.hypot(tx - self.exit[0], ty - self.exit[1])
                if spent + cost + home_least > self.budget.limit:
                    continue  # not even the straight line home fits
                seen = shapely.intersection(self.footprint.sweep(leg[0], leg[1], leg[2]), left)
                if seen.area >= 0.5 * least:
                    options.append((seen.area / max(cost, 1e-9), leg, cost))
            chosen = None
            for _, leg, cost in sorted(options, key=lambda o: -o[0]):
                end = (float(leg[0][-1]), float(leg[1][-1]), float(leg[2][-1]))
                home = self.exit_leg(end)
                if home is not None and (
                    spent + cost + self.budget.cost(home[0], home[1], home[3]) <= self.budget.limit
                ):
                    chosen = leg, cost, end
                    break
            if chosen is None:  # no whole visit fits: at the very end, one part of the way
                cut = self._part_visit(reachable, spent, left, 0.5 * least) if last else None
                if cut is not None:
                    parts.append(cut)
                    pose = (float(cut[0][-1]), float(cut[1][-1]), float(cut[2][-1]))
                break
            leg, cost, pose = chosen
            parts.append(leg)
            spent += cost
            left = shapely.difference(left, self.footprint.sweep(leg[0], leg[1], leg[2]))
        return parts, pose

    def _part_visit(self, legs: list[tuple], spent: float, left, least_m2: float):
        """Of the remnant visits ``legs`` (x, y, psi, omega each) that do not fit the budget
        whole, the one whose part that still leaves the way home (``fits``) sees the most of
        ``left``, cut there; None if none sees ``least_m2`` [m^2]. The last lane or ring is
        shortened to fit and so is the last visit: a visit priced whole would leave the
        budget a whole visit cannot use unspent at the exit."""
        best, best_seen = None, least_m2
        for leg in legs:
            keep = self.fits(spent, *leg, len(leg[0]))
            if keep is None or keep < 2:
                continue
            cut = tuple(a[:keep] for a in leg)
            seen = shapely.intersection(self.footprint.sweep(cut[0], cut[1], cut[2]), left).area
            if seen >= best_seen:
                best, best_seen = cut, seen
        return best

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

    def fits(self, spent, lx, ly, lp, lw, n) -> int | None:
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


def no_way_home(scenario: Scenario, pose) -> str:
    """The message of a survey that finds no way to the exit that keeps the no-fly margin;
    from the entry itself (no leg could be reached either), the entry's heading is named:
    a heading into a zone close ahead leaves no turn that keeps the margin."""
    ex, ey = scenario.exit_xy
    e = scenario.entry
    if math.hypot(pose[0] - e.x_m, pose[1] - e.y_m) < 1e-6:
        heading = math.degrees(e.psi_rad) % 360.0  # x north, y east: clockwise from north
        return (
            f"mission.entry=({e.x_m:g}, {e.y_m:g}) heading {heading:.0f} deg: no path from "
            f"the entry keeps mission.no_fly_margin_m={scenario.no_fly_margin_m:g} m off the "
            "no-fly zones with turns of "
            f"{scenario.vehicle.speed_m_s / scenario.omega_bound_rad_s:.0f} m radius, to a "
            "lane or to the exit; allowed: an entry heading away from the zones "
            "(mission.entry.heading_deg) or farther from them (or a smaller margin)"
        )
    return (
        f"mission.exit=({ex:g}, {ey:g}): no path from ({pose[0]:.0f}, {pose[1]:.0f}) keeps "
        f"mission.no_fly_margin_m={scenario.no_fly_margin_m:g} m off the no-fly zones with "
        f"turns of {scenario.vehicle.speed_m_s / scenario.omega_bound_rad_s:.0f} m radius; "
        "allowed: an entry and exit with room to turn clear of the zones (or a smaller margin)"
    )


HOLE_FILL_FRACTION = 0.1
"""Holes of the region smaller than this fraction of its area are flown over by the lanes and
rings (they need no coverage but are no obstacle); larger ones are laid around."""


def allowed_area(
    region: BaseGeometry,
    airspace: Airspace,
    clearance_m: float,
    fill_fraction: float = HOLE_FILL_FRACTION,
):
    """Where a pattern may lay its legs: the region with its holes smaller than
    ``fill_fraction`` of its area filled (flown over), less the no-fly zones grown by the
    margin and a turn radius (``clearance_m``), so a leg's end leaves room to turn clear."""
    parts = []
    for poly in getattr(region, "geoms", [region]):
        holes = [
            h for h in poly.interiors if shapely.Polygon(h).area >= fill_fraction * region.area
        ]
        parts.append(shapely.Polygon(poly.exterior, holes))
    area = shapely.union_all(parts)
    if not airspace.empty:
        area = area.difference(airspace.no_fly.buffer(airspace.margin_m + clearance_m))
    return area


def _rotate_ring_to(leg, x, y):
    """A closed ring started at its point nearest (x, y)."""
    lx, ly = leg[0], leg[1]
    i = int(np.argmin(np.hypot(lx - x, ly - y)))
    return np.concatenate((lx[i:], lx[1 : i + 1])), np.concatenate((ly[i:], ly[1 : i + 1]))
