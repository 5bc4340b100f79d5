"""The boustrophedon's lane layout: lanes, cells, the tour through them, and what to fly
when the budget cannot pay for everything.

For one lane direction the allowed area (``survey.allowed_area``) is cut by lines across it,
spaced by ``SurveySettings.spacing_m`` and spread evenly so the outer ones sit r inside its
extent. Each line's pieces inside the area are lane pieces; a piece shorter than
``min_lane_m`` is left to its neighbours' footprints. Pieces on neighbouring lanes that
share a strip of the area between them, side by side for at least ``LINK_SHARE`` of the
longer, are linked, and a run of lanes whose pieces link one to one is a *cell* (the
boustrophedon decomposition of Choset (2000) at the resolution of the lanes): it is flown
back and forth in one go. A cell can be flown from any of its four
corners; the order of the cells and the corner of each are chosen to make the transits from
the entry, between the cells and to the exit shortest (every order for a few cells,
nearest neighbour and 2-opt for many, the corners by dynamic programming for each order).

When the whole layout does not fit the budget, the ways to spend it are compared by the area
their lanes cover: every lane shortened by the same length (the shortest lanes drop out
first, and the tour still ends at the exit), the tour cut where the budget runs out, and,
where both leave more than a tenth of it unspent, one cell flown only in part with the rest
of the tour whole (``SPARE_SHARE``).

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
    with that segment. A convex part's is the convex hull of its two end copies; any other
    part's is the union of the end copies and every edge's parallelogram between them."""
    if geom.is_empty or reach_m <= 0:
        return geom
    dx, dy = reach_m * math.cos(angle_rad), reach_m * math.sin(angle_rad)
    parts = shapely.get_parts(geom)
    convex = np.abs(shapely.area(shapely.convex_hull(parts)) - shapely.area(parts)) <= (
        CONVEX_TOLERANCE * shapely.area(parts)
    )
    hulls = [
        shapely.convex_hull(
            shapely.union(affinity.translate(p, -dx, -dy), affinity.translate(p, dx, dy))
        )
        for p in parts[convex]
    ]
    if convex.all():
        return shapely.union_all(hulls)
    return shapely.union_all([*hulls, _swept_edges(shapely.union_all(parts[~convex]), dx, dy)])


CONVEX_TOLERANCE = 1e-9
"""A part counts as convex (``swept``) when its convex hull is larger by at most this
fraction of its area (a buffered rectangle or circle is, up to rounding)."""


def _swept_edges(geom: BaseGeometry, dx: float, dy: float) -> BaseGeometry:
    """``geom`` swept by the segment from -(dx, dy) to +(dx, dy): the two end copies and
    every edge's parallelogram between them (any shape, holes too)."""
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


LINK_SHARE = 0.5
"""Lane pieces on neighbouring lines are one cell only where they run side by side for at
least this share of the longer one. A long lane beside a short piece (where a field's arm
meets another, or a lane passes the end of a zone) would otherwise be flown back and forth
as one cell: the turn at the short piece's end leaves the long lane's rest to be reached by
a detour, and the tour cannot fly the two apart (on an L of 100 m wide arms it flew one arm
and went home with 43 % of the battery; as two cells, 66.0 % covered, 3.3 % left)."""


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
                shared = min(a1, b1) - max(a0, b0)
                if shared <= 0 or shared < LINK_SHARE * max(a1 - a0, b1 - b0):
                    continue  # apart, or one far longer: a cell of its own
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
        flights = [c.flight(o) for c in cells for o in range(4)]
        starts = np.array([[f[0].x0, f[0].y0] for f in flights])
        ends = np.array([[f[-1].x1, f[-1].y1] for f in flights])
        dist = airspace.pairwise(np.vstack([ends, [entry[:2]]]), np.vstack([starts, [exit_xy]]))
        self.d = dist  # rows: cell-option ends, then the entry; columns: starts, then the exit
        self.n = n
        self.inside = np.array([prices.legs(f) for f in flights])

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
        pairs = [(i, j) for i in range(n - 1) for j in range(i + 1, n)]
        improved = True
        while improved:  # 2-opt, first improvement, each pass in (i, j) order
            improved, start = False, 0
            while start < len(pairs):
                # every reversal left in this pass priced at once; the first that improves
                # is taken and the pass goes on from the next pair, as one by one would
                ahead = pairs[start:]
                cands = np.array(
                    [order[:i] + order[i : j + 1][::-1] + order[j + 1 :] for i, j in ahead],
                    dtype=np.intp,
                )
                better = np.flatnonzero(self._totals(cands) < cost - 1e-9)
                if not len(better):
                    break
                k = int(better[0])
                order, improved, start = cands[k].tolist(), True, start + k + 1
                cost = self.cost(order)[0]
        return order, self.cost(order)[1]


@dataclass(frozen=True)
class Estimate:
    """The estimated cost of flying a layout from the entry to the exit (the budget's
    prices): its legs, the Dubins turns between them, the transits' detours round the
    zones and the leg home. The flight splits into one step per leg (from the end of the
    previous leg, or the entry, to this leg's end) and the leg home from where it stops, so
    a tour cut after any leg is priced from one pass (``steps`` and ``homes``)."""

    entry: tuple
    exit_xy: tuple
    prices: Prices
    airspace: Airspace

    def __call__(self, layout: Layout) -> float:
        return self.of_legs(layout.legs())

    def of_legs(self, legs: list[Leg]) -> float:
        if not legs:
            direct = self.airspace.distance_to(self.exit_xy, np.asarray([self.entry[:2]]))[0]
            return self.prices.straight * float(direct)
        return float(self.steps(legs).sum() + self.homes(legs[-1:])[0])

    def steps(self, legs: list[Leg]) -> np.ndarray:
        """Each leg's step: the turn and transit to it from the previous leg's end (or the
        entry) and the leg itself, (n,)."""
        p = self.prices
        starts = np.array([[leg.x0, leg.y0] for leg in legs])
        ends = np.array([[leg.x1, leg.y1] for leg in legs])
        a = np.vstack([[self.entry[:2]], ends[:-1]])
        straight = np.hypot(*(a - starts).T)
        detour = self.airspace.route_lengths(a, starts) - straight  # inf where no route
        heading = np.array([leg.heading for leg in legs])
        poses_from = np.vstack([self.entry, np.column_stack([ends[:-1], heading[:-1]])])
        turning, flat = dubins.shortest_lengths(
            poses_from, np.column_stack([starts, heading]), p.radius_m
        )
        lengths = np.array([leg.length_m for leg in legs])
        return p.turning * turning + p.straight * (flat + detour + lengths)

    def homes(self, legs: list[Leg]) -> np.ndarray:
        """The leg home from each leg's end: the turn towards the exit, then straight or
        routed round the zones, (n,)."""
        p = self.prices
        ends = np.array([[leg.x1, leg.y1] for leg in legs])
        straight = np.hypot(ends[:, 0] - self.exit_xy[0], ends[:, 1] - self.exit_xy[1])
        routed = self.airspace.distance_to(self.exit_xy, ends)  # the exit's routes kept
        turn = np.array([dubins.to_point_length(leg.end, self.exit_xy, p.radius_m) for leg in legs])
        return p.turning * (turn - straight) + p.straight * routed


def covered_m2(legs: list[Leg], radius_m: float, region: BaseGeometry) -> float:
    """Area of the region the legs' footprints cover [m^2] (the turns not counted)."""
    if not legs:
        return 0.0
    lines = shapely.multilinestrings([[(g.x0, g.y0), (g.x1, g.y1)] for g in legs])
    return float(shapely.intersection(shapely.buffer(lines, radius_m, quad_segs=4), region).area)


CUT_STEPS = 8
"""``_cut`` finds how much of the last leg fits on ``CUT_ROUNDS`` nested grids of this many
steps each: to 1 / 8^4 = 1 / 4096 of the leg, as twelve bisections would, in four priced
batches of seven fractions instead of twelve single calls (a call costs about as much as
ten fractions in it)."""
CUT_ROUNDS = 4
"""How many nested grids ``_cut`` searches (``CUT_STEPS``)."""

SHORTEN_TOLERANCE_M = 1.0
"""How close ``fit`` finds the shortening that spends the budget [m of each lane] (the
sampled path is refitted to the budget after; ``BoustrophedonPlanner._fitted``)."""

SPEND_TOLERANCE = 1e-3
"""``fit`` stops shortening once the estimate spends the limit to within this fraction."""


def fit(layout: Layout, limit: float, estimate: Estimate, region, radius_m: float) -> Layout:
    """What of a layout to fly within ``limit``: all of it, every lane shortened by the same
    length, or the tour cut short, and where those leave much of the budget unspent one cell
    flown only in part (``_truncated``); the one whose lanes cover the most.
    ``estimate(layout)`` is the estimate of the whole flight."""
    if estimate(layout) <= limit:
        return layout
    choices = []
    shortened = _shortening(layout, limit, estimate)
    if shortened is not None:
        choices.append(replace(layout, shortened_m=shortened))
    cut = _cut(layout, limit, estimate)
    if cut is not None:
        choices.append(cut)

    def covered(lay: Layout) -> float:
        return covered_m2(lay.legs(), radius_m, region)

    best = max(choices, key=covered) if choices else None
    if best is None or estimate(best) < SPARE_SHARE * limit:
        choices += _truncated(layout, limit, estimate)
    if not choices:
        return replace(layout, cut=0)
    return max(choices, key=covered)


SPARE_SHARE = 0.9
"""When the better of shortening every lane and cutting the tour spends less than this share
of the limit, ``fit`` also tries flying one cell only in part (``_truncated``)."""


def _truncated(layout: Layout, limit: float, estimate: Estimate) -> list[Layout]:
    """For each cell of the tour and each corner it can be entered at, the layout that flies
    only as many of that cell's lanes from there as fit ``limit``, the rest of the tour whole.

    Shortening every lane saves a lane's length per lane, but a cell of short lanes costs
    mostly turns: on an L of 100 m wide arms, lanes along one arm cross the other in 80 m
    pieces, each with a 150 m turn, and the shortening that fits drops them all, leaving
    two fifths of the budget unspent. Cutting the tour saves only what lies after the cut,
    and the tour ends at the exit. Here the cell with the costly lanes is flown part of
    the way, and the rest of the tour still is."""
    out = []
    for i, cell in enumerate(layout.cells):
        n = len(cell.legs)
        if n < 2:
            continue
        for corner in range(4):  # the part flown from each corner the cell can be entered at

            def flying(k: int, i=i, cell=cell, corner=corner, n=n) -> Layout:
                # the first k lanes flown from the corner: its first k, or its last k reversed
                lanes = cell.legs[:k] if not corner & 1 else cell.legs[n - k :]
                return replace(
                    layout,
                    cells=[*layout.cells[:i], Cell(lanes), *layout.cells[i + 1 :]],
                    options=[*layout.options[:i], corner, *layout.options[i + 1 :]],
                )

            if corner == 0 and estimate(flying(0)) > limit:
                break  # without this cell the rest does not fit either
            lo, hi = 0, n  # flying(lo) fits; the whole cell does not (fit checked)
            while hi - lo > 1:
                mid = (lo + hi) // 2
                lo, hi = (mid, hi) if estimate(flying(mid)) <= limit else (lo, mid)
            if lo > 0:
                out.append(flying(lo))
    return out


def _shortening(layout: Layout, limit: float, estimate: Estimate) -> float | None:
    """The least shortening of every lane that fits ``limit`` [m]: to within
    ``SHORTEN_TOLERANCE_M``, or once the flight spends the limit to within
    ``SPEND_TOLERANCE``; None if even the longest lane's length does not fit.

    The cost falls with the shortening about linearly (each leg saves its straight metres)
    and steps down where a lane drops out with its turns. The bracket starts from that
    slope's line and its secant past it, then closes by the Illinois variant of false
    position (a bracket that keeps the answer inside), bisecting where a step stalls it."""
    longest = max((leg.length_m for c in layout.cells for leg in c.legs), default=0.0)

    def excess(d: float) -> float:
        return estimate(replace(layout, shortened_m=d)) - limit

    lo, f_lo = 0.0, excess(0.0)  # > 0 (fit checked)
    hi, f_hi = longest, None
    legs = sum(len(c.legs) for c in layout.cells)
    d = f_lo / max(legs * estimate.prices.straight, 1e-12) if np.isfinite(f_lo) else longest
    for _ in range(2):  # the slope's line, then the secant through it (1.5x, to get past)
        if not lo < d < hi:
            break
        f_d = excess(d)
        if f_d <= 0:
            hi, f_hi = d, f_d
            break
        d_next = d + 1.5 * (d - lo) * f_d / max(f_lo - f_d, 1e-12) if f_lo > f_d else hi
        lo, f_lo, d = d, f_d, d_next
    if f_hi is None:
        f_hi = excess(hi)
        if f_hi > 0:
            return None
    w_lo, w_hi, kept = f_lo, f_hi, 0  # the ends' weights for the next secant
    for _ in range(40):
        if hi - lo < SHORTEN_TOLERANCE_M or -f_hi <= SPEND_TOLERANCE * limit:
            break
        if kept == 2 or not np.isfinite(w_lo) or w_lo == w_hi:
            mid, kept = 0.5 * (lo + hi), 0  # a stalled secant (a step in the cost): bisect
        else:
            mid = (lo * w_hi - hi * w_lo) / (w_hi - w_lo)
            mid = min(max(mid, lo + 0.1 * SHORTEN_TOLERANCE_M), hi - 0.1 * SHORTEN_TOLERANCE_M)
        f_mid = excess(mid)
        if f_mid <= 0:
            hi, f_hi, w_hi = mid, f_mid, f_mid
            w_lo = 0.5 * w_lo if kept < 0 else w_lo
            kept = -1 if kept >= 0 else 2  # the low end kept twice: bisect next
        else:
            lo, f_lo, w_lo = mid, f_mid, f_mid
            w_hi = 0.5 * w_hi if kept > 0 and kept != 2 else w_hi
            kept = 1 if kept <= 0 else 2
    return hi


def _cut(layout: Layout, limit: float, estimate: Estimate) -> Layout | None:
    """The tour cut where the budget runs out: the most whole legs whose flight (the leg
    home included) fits ``limit``, then as much of the next leg as still fits."""
    legs = layout.legs()
    if not legs:
        return None
    steps, homes = estimate.steps(legs), estimate.homes(legs)
    totals = np.cumsum(steps) + homes  # the flight cut after each leg
    fits = np.flatnonzero(totals <= limit)
    k = int(fits[-1]) + 1 if fits.size else 0  # whole legs flown
    if k >= len(legs):
        return None  # everything fits (not reached: fit checked the whole layout)
    before = float(np.sum(steps[:k]))
    leg = legs[k]
    whole = steps[k] - estimate.prices.straight * leg.length_m  # the turn and transit to it

    def fits(fs: np.ndarray) -> np.ndarray:
        """Whether the flight cut at each fraction ``fs`` of the leg fits ``limit``."""
        parts = [
            Leg(leg.x0, leg.y0, leg.x0 + f * (leg.x1 - leg.x0), leg.y0 + f * (leg.y1 - leg.y0))
            for f in fs.tolist()
        ]
        lengths = np.array([part.length_m for part in parts])
        homes = estimate.homes(parts)
        return before + whole + estimate.prices.straight * lengths + homes <= limit

    # the largest fraction k / CUT_STEPS**CUT_ROUNDS that fits, found on CUT_ROUNDS nested
    # grids (the leg home is about monotone along the leg: a bisection's answer to that step)
    f_lo, step = 0.0, 1.0
    for _ in range(CUT_ROUNDS):
        step /= CUT_STEPS
        grid = f_lo + step * np.arange(1, CUT_STEPS)
        ok = fits(grid)
        fail = np.flatnonzero(~ok)
        last = (int(fail[0]) if fail.size else len(grid)) - 1  # before the first misfit
        if last >= 0:
            f_lo = float(grid[last])
    if f_lo > 0:
        return replace(layout, cut=k + 1, cut_fraction=f_lo)
    if k > 0:
        return replace(layout, cut=k)
    return None


__all__ = [
    "Cell",
    "Estimate",
    "Layout",
    "Leg",
    "Prices",
    "Tour",
    "covered_m2",
    "fit",
    "lane_cells",
    "swept",
]
