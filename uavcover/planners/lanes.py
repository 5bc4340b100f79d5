"""The boustrophedon's lane layout: lanes, cells, the tour through them, and what to fly
when the budget cannot pay for everything.

For one lane direction the allowed area (``survey.allowed_area``) is cut by lines across it,
spaced by ``SurveySettings.spacing_m`` and spread evenly so the outer ones sit r inside its
extent. Each line's pieces inside the area are lane pieces; a piece shorter than
``min_lane_m`` is left to its neighbours' footprints. Pieces on neighbouring lanes that
share a strip of the area between them are linked, and a run of lanes whose pieces link one
to one is a *cell* (the boustrophedon decomposition of Choset (2000) at the resolution of
the lanes): it is flown back and forth in one go. A cell can be flown from any of its four
corners; the order of the cells and the corner of each are chosen to make the transits from
the entry, between the cells and to the exit shortest (every order for a few cells,
nearest neighbour and 2-opt for many, the corners by dynamic programming for each order).

When the whole layout does not fit the budget, two ways to spend it are compared by the area
their lanes cover: every lane shortened by the same length (the shortest lanes drop out
first, and the tour still ends at the exit), or the tour cut where the budget runs out.

Costs are the budget's (:class:`survey.Budget`): straight flight and turns at the bound
priced by the power model; a Dubins path's cost is exact, a transit around no-fly zones is
its route length plus the Dubins turning of its ends. The planner then samples the chosen
layout with zone-keeping connections and checks the sampled cost (``BoustrophedonPlanner``).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace

import numpy as np
import shapely
from shapely import affinity
from shapely.geometry.base import BaseGeometry

from .. import dubins
from ..airspace import Airspace

EXHAUSTIVE_CELLS = 6
"""Up to this many cells every order is tried; more get nearest neighbour and 2-opt."""


@dataclass(frozen=True)
class Leg:
    """One lane piece as flown: from (x0, y0) to (x1, y1) [m], in the world frame."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def length_m(self) -> float:
        return math.hypot(self.x1 - self.x0, self.y1 - self.y0)

    @property
    def heading(self) -> float:
        return math.atan2(self.y1 - self.y0, self.x1 - self.x0)

    @property
    def start(self) -> tuple[float, float, float]:
        return (self.x0, self.y0, self.heading)

    @property
    def end(self) -> tuple[float, float, float]:
        return (self.x1, self.y1, self.heading)

    def shortened(self, d: float) -> Leg | None:
        """The leg less d / 2 at each end; None when nothing is left."""
        n = self.length_m
        if n <= d:
            return None
        f = 0.5 * d / n if n > 0 else 0.0
        dx, dy = self.x1 - self.x0, self.y1 - self.y0
        return Leg(self.x0 + f * dx, self.y0 + f * dy, self.x1 - f * dx, self.y1 - f * dy)

    def reversed(self) -> Leg:
        return Leg(self.x1, self.y1, self.x0, self.y0)


@dataclass(frozen=True)
class Cell:
    """A run of neighbouring lane pieces flown back and forth, in lane order, each left to
    right in the rotated frame (``Leg`` from its low-x end to its high-x end)."""

    legs: tuple[Leg, ...]

    def flight(self, option: int) -> list[Leg]:
        """The cell's legs as flown from one of its four corners: option bit 0 reverses the
        lane order, bit 1 starts right to left; the legs then alternate direction."""
        order = self.legs[::-1] if option & 1 else self.legs
        first_reversed = bool(option & 2)
        return [
            leg.reversed() if (i % 2 == 0) == first_reversed else leg for i, leg in enumerate(order)
        ]


@dataclass(frozen=True)
class Prices:
    """What a metre costs against the budget: straight, and turning at the bound."""

    straight: float
    turning: float
    radius_m: float

    def dubins(self, a, b) -> float:
        word, lengths = dubins.shortest_segments(a, b, self.radius_m)
        return sum(
            length * (self.straight if kind == "S" else self.turning)
            for kind, length in zip(word, lengths, strict=True)
        )

    def legs(self, legs: list[Leg]) -> float:
        """Legs flown one after another with Dubins turns between them."""
        cost = sum(leg.length_m for leg in legs) * self.straight
        for a, b in zip(legs[:-1], legs[1:], strict=True):
            cost += self.dubins(a.end, b.start)
        return cost


def swept(geom: BaseGeometry, angle_rad: float, reach_m: float) -> BaseGeometry:
    """``geom`` swept ``reach_m`` both ways along direction ``angle_rad``: its Minkowski sum
    with that segment (the two end copies and every edge's parallelogram between them)."""
    if geom.is_empty or reach_m <= 0:
        return geom
    dx, dy = reach_m * math.cos(angle_rad), reach_m * math.sin(angle_rad)
    quads = []
    for ring in shapely.get_rings(shapely.get_parts(geom)):
        v = shapely.get_coordinates(ring)
        p, q = v[:-1], v[1:]
        quads.append(
            np.stack([p - (dx, dy), q - (dx, dy), q + (dx, dy), p + (dx, dy), p - (dx, dy)], 1)
        )
    edges = shapely.polygons(np.concatenate(quads))  # parallelograms, or flat along the sweep
    edges = edges[shapely.area(edges) > 0]
    ends = [affinity.translate(geom, -dx, -dy), affinity.translate(geom, dx, dy)]
    return shapely.union_all([*ends, *edges])


def lane_cells(
    area: BaseGeometry,
    angle_rad: float,
    radius_m: float,
    spacing_m: float,
    min_lane_m: float,
    inset_m: float | None = None,
) -> list[Cell]:
    """The cells of the lanes in direction ``angle_rad`` (from the x axis) across ``area``.

    Each lane piece stops ``inset_m`` short of the area's edge, by default sqrt(r^2 -
    (s/2)^2), where a disc still reaches the edge across the whole strip of width s it is
    responsible for (a camera's: half its footprint's length, ``footprint.Rectangle``).
    """
    deg = math.degrees(angle_rad)
    rot = affinity.rotate(area, -deg, origin=(0, 0))
    minx, miny, maxx, maxy = rot.bounds
    height = maxy - miny
    n = (
        1
        if height <= 2 * radius_m
        else int(math.ceil((height - 2 * radius_m) / spacing_m - 1e-9)) + 1
    )
    ys = [0.5 * (miny + maxy)] if n == 1 else list(np.linspace(miny + radius_m, maxy - radius_m, n))
    inset = (
        math.sqrt(max(radius_m**2 - (0.5 * spacing_m) ** 2, 0.0)) if inset_m is None else inset_m
    )
    lines = shapely.linestrings([[(minx - 1.0, y), (maxx + 1.0, y)] for y in ys])
    cuts = shapely.intersection(rot, lines)
    pieces: list[list[tuple[float, float]]] = []
    for cut in cuts:
        spans = []
        for g in getattr(cut, "geoms", [cut]):
            if g.geom_type == "LineString" and g.length > 0:
                b = g.bounds
                spans.append((b[0], b[2]))
        spans.sort()
        pieces.append([s for s in spans if s[1] - s[0] >= min_lane_m])
    # pieces on neighbouring lanes are linked when one strip of the area touches both
    links: dict[tuple[int, int], list[int]] = {}
    back: dict[tuple[int, int], list[int]] = {}
    for i in range(len(ys) - 1):
        if not pieces[i] or not pieces[i + 1]:
            continue
        strip = rot.intersection(shapely.box(minx - 1.0, ys[i], maxx + 1.0, ys[i + 1]))
        parts = [g for g in getattr(strip, "geoms", [strip]) if g.area > 0]
        for j, (a0, a1) in enumerate(pieces[i]):
            seg_a = shapely.LineString([(a0, ys[i]), (a1, ys[i])])
            for k, (b0, b1) in enumerate(pieces[i + 1]):
                if min(a1, b1) - max(a0, b0) <= 0:
                    continue
                seg_b = shapely.LineString([(b0, ys[i + 1]), (b1, ys[i + 1])])
                if any(p.intersects(seg_a) and p.intersects(seg_b) for p in parts):
                    links.setdefault((i, j), []).append(k)
                    back.setdefault((i + 1, k), []).append(j)
    seen: set[tuple[int, int]] = set()
    cells = []

    def leg(i: int, span: tuple[float, float]) -> Leg:
        x0, x1 = span[0] + inset, span[1] - inset
        if x1 - x0 < 1.0:  # a piece too short to inset: a 1 m leg at its middle
            mid = 0.5 * (span[0] + span[1])
            x0, x1 = mid - 0.5, mid + 0.5
        c, s = math.cos(angle_rad), math.sin(angle_rad)
        y = ys[i]
        return Leg(x0 * c - y * s, x0 * s + y * c, x1 * c - y * s, x1 * s + y * c)

    for i in range(len(ys)):
        for j in range(len(pieces[i])):
            if (i, j) in seen:
                continue
            run = [(i, j)]
            seen.add((i, j))
            while True:
                li, lj = run[-1]
                nxt = links.get((li, lj), [])
                if len(nxt) != 1 or len(back.get((li + 1, nxt[0]), [])) != 1:
                    break
                if (li + 1, nxt[0]) in seen:
                    break
                run.append((li + 1, nxt[0]))
                seen.add(run[-1])
            cells.append(Cell(tuple(leg(a, pieces[a][b]) for a, b in run)))
    return cells


@dataclass
class Layout:
    """Cells in flying order with the corner each is flown from, and the legs that gives."""

    cells: list[Cell]
    options: list[int]
    shortened_m: float = 0.0
    cut: int | None = None  # legs flown when the tour is cut short (None: all)
    cut_fraction: float = 1.0  # of the last of them

    def legs(self) -> list[Leg]:
        out: list[Leg] = []
        for cell, option in zip(self.cells, self.options, strict=True):
            legs = [leg.shortened(self.shortened_m) for leg in cell.flight(option)]
            out += [leg for leg in legs if leg is not None]
        if self.cut is not None:
            out = out[: self.cut]
            if out and self.cut_fraction < 1.0:
                last = out[-1]
                f = self.cut_fraction
                out[-1] = Leg(
                    last.x0,
                    last.y0,
                    last.x0 + f * (last.x1 - last.x0),
                    last.y0 + f * (last.y1 - last.y0),
                )
        return out


class Tour:
    """Orders cells from an entry pose to an exit point with the fewest transit metres."""

    def __init__(self, cells: list[Cell], entry, exit_xy, prices: Prices, airspace: Airspace):
        self.cells = cells
        self.prices = prices
        n = len(cells)
        # the four corners: option o enters at flight(o)[0].start, leaves at flight(o)[-1].end
        starts = np.array([[c.flight(o)[0].x0, c.flight(o)[0].y0] for c in cells for o in range(4)])
        ends = np.array([[c.flight(o)[-1].x1, c.flight(o)[-1].y1] for c in cells for o in range(4)])
        dist = airspace.pairwise(np.vstack([ends, [entry[:2]]]), np.vstack([starts, [exit_xy]]))
        self.d = dist  # rows: cell-option ends, then the entry; columns: starts, then the exit
        self.n = n
        self.inside = np.array([prices.legs(c.flight(o)) for c in cells for o in range(4)])

    def cost(self, order: list[int]) -> tuple[float, list[int]]:
        """Transit metres x the straight price plus the cells' own cost, for the best
        corners of an order (dynamic programming over the four of each cell)."""
        d, s = self.d, self.prices.straight
        first = order[0]
        f = d[4 * self.n, 4 * first : 4 * first + 4] * s + self.inside[4 * first : 4 * first + 4]
        choice = []
        for prev, cur in zip(order[:-1], order[1:], strict=True):
            t = d[4 * prev : 4 * prev + 4, 4 * cur : 4 * cur + 4] * s + f[:, None]
            choice.append(np.argmin(t, axis=0))
            f = t.min(axis=0) + self.inside[4 * cur : 4 * cur + 4]
        last = order[-1]
        f = f + d[4 * last : 4 * last + 4, 4 * self.n] * s
        o = int(np.argmin(f))
        total = float(f[o])
        options = [o]
        for c in reversed(choice):
            o = int(c[o])
            options.append(o)
        return total, options[::-1]

    def _totals(self, orders: np.ndarray) -> np.ndarray:
        """``cost``'s totals of many orders at once ((k, n) cell indices), (k,), by the same
        arithmetic."""
        d, s = self.d, self.prices.straight
        idx = 4 * orders[:, :, None] + np.arange(4)  # (k, n, 4): each cell's four corners
        f = d[4 * self.n, idx[:, 0]] * s + self.inside[idx[:, 0]]
        for j in range(1, orders.shape[1]):
            t = d[idx[:, j - 1, :, None], idx[:, j, None, :]] * s + f[:, :, None]
            f = t.min(axis=1) + self.inside[idx[:, j]]
        return (f + d[idx[:, -1], 4 * self.n] * s).min(axis=1)

    def best(self) -> tuple[list[int], list[int]]:
        """The order of the cells and the corner of each."""
        n = self.n
        if n <= EXHAUSTIVE_CELLS:
            orders = np.array(list(itertools.permutations(range(n))), dtype=np.intp)
            best = orders[int(np.argmin(self._totals(orders)))].tolist()  # the first of the best
            return best, self.cost(best)[1]
        # nearest neighbour from the entry, then 2-opt on the order
        d = self.d
        order, pos, left = [], 4 * n, set(range(n))
        while left:
            nxt = min(left, key=lambda c: d[pos, 4 * c : 4 * c + 4].min())
            o = int(np.argmin(d[pos, 4 * nxt : 4 * nxt + 4]))
            order.append(nxt)
            left.remove(nxt)
            pos = 4 * nxt + o
        cost = self.cost(order)[0]
        improved = True
        while improved:
            improved = False
            for i in range(n - 1):
                for j in range(i + 1, n):
                    cand = order[:i] + order[i : j + 1][::-1] + order[j + 1 :]
                    c = self.cost(cand)[0]
                    if c < cost - 1e-9:
                        order, cost, improved = cand, c, True
        return order, self.cost(order)[1]


def layout_cost(layout: Layout, entry, exit_xy, prices: Prices, airspace: Airspace) -> float:
    """The estimated cost of flying a layout from the entry to the exit."""
    legs = layout.legs()
    if not legs:
        return prices.straight * float(airspace.pairwise([entry[:2]], [exit_xy])[0, 0])
    cost = prices.legs(legs)
    ends = np.array([[leg.x1, leg.y1] for leg in legs])
    starts = np.array([[leg.x0, leg.y0] for leg in legs])
    # transits between cells (where consecutive legs are not a turn inside a cell)
    a = np.vstack([[entry[:2]], ends])
    b = np.vstack([starts, [exit_xy]])
    straight = np.hypot(*(a - b).T)
    routed = airspace.route_lengths(a, b)
    detour = np.where(np.isfinite(routed), routed - straight, np.inf)
    cost += prices.dubins(entry, legs[0].start) + prices.straight * float(detour[0])
    cost += prices.straight * float(detour[1:-1].sum())
    home = dubins.to_point_length(legs[-1].end, exit_xy, prices.radius_m)
    cost += prices.turning * (home - straight[-1]) + prices.straight * (straight[-1] + detour[-1])
    return float(cost)


def covered_m2(legs: list[Leg], radius_m: float, region: BaseGeometry) -> float:
    """Area of the region the legs' footprints cover [m^2] (the turns not counted)."""
    if not legs:
        return 0.0
    lines = shapely.multilinestrings([[(g.x0, g.y0), (g.x1, g.y1)] for g in legs])
    return float(shapely.intersection(shapely.buffer(lines, radius_m, quad_segs=4), region).area)


def fit(layout: Layout, limit: float, cost, region, radius_m: float) -> Layout:
    """What of a layout to fly within ``limit``: all of it, every lane shortened by the same
    length, or the tour cut short; the one whose lanes cover the most. ``cost(layout)`` is
    the estimate of the whole flight."""
    if cost(layout) <= limit:
        return layout
    choices = []
    longest = max((leg.length_m for c in layout.cells for leg in c.legs), default=0.0)
    lo, hi = 0.0, longest
    if cost(replace(layout, shortened_m=hi)) <= limit:
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if cost(replace(layout, shortened_m=mid)) <= limit else (mid, hi)
            if hi - lo < 0.5:
                break
        choices.append(replace(layout, shortened_m=hi))
    n = len(layout.legs())
    k_lo, k_hi = 0, n  # the most whole legs that fit, then the fraction of the next
    while k_hi - k_lo > 1:
        mid = (k_lo + k_hi) // 2
        k_lo, k_hi = (mid, k_hi) if cost(replace(layout, cut=mid)) <= limit else (k_lo, mid)
    if k_lo >= 0:
        f_lo, f_hi = 0.0, 1.0
        for _ in range(12):
            mid = 0.5 * (f_lo + f_hi)
            ok = cost(replace(layout, cut=k_lo + 1, cut_fraction=mid)) <= limit
            f_lo, f_hi = (mid, f_hi) if ok else (f_lo, mid)
        if k_lo + 1 <= n and f_lo > 0:
            choices.append(replace(layout, cut=k_lo + 1, cut_fraction=f_lo))
        elif k_lo > 0:
            choices.append(replace(layout, cut=k_lo))
    if not choices:
        return replace(layout, cut=0)
    return max(choices, key=lambda lay: covered_m2(lay.legs(), radius_m, region))


__all__ = [
    "Cell",
    "Layout",
    "Leg",
    "Prices",
    "Tour",
    "covered_m2",
    "fit",
    "lane_cells",
    "layout_cost",
    "swept",
]
