"""The uncovered area as intervals on rows, and what a disc's sweep would newly cover of it:
the area the planner scores each candidate by (docs/reproduction.md, reading 10).

``RowCover`` keeps the uncovered area as the intervals it leaves on horizontal lines
``ROW_M`` apart (row j at y0 + (j + 1/2) ROW_M). The sweep of a disc of radius r along a
polyline is the union of its segments' capsules (each segment buffered by r); each capsule
meets a row in one interval, found in closed form. An area is the midpoint rule over the
rows of exact interval lengths: exact along x, sampled across. A 50 m disc's area comes out
between 0.11 % short of pi r^2 and 0.03 % over, as it sits between rows (the 16-segment
buffer the reported coverage is measured with is 0.16 % short), and a path's score moves
with its turn rate by steps of up to ~20 m^2 where an edge of its sweep lies along a row
(docs/reproduction.md, reading 10). Compiled with numba: a candidate costs ~35 us against
~250 us for a buffer and an intersection in GEOS.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from numba import njit

ROW_M = 1.0
"""Spacing of the rows the uncovered area is held on [m] (chosen: a score costs in proportion
to 1 / ROW_M; at 0.5 and 0.25 m its steps as the turn rate varies were as large, so finer
rows bought no smoother score)."""

SCALLOP_M = 0.01
"""A segment counts by its end discs alone when the scallop it leaves between them,
r - sqrt(r^2 - (L/2)^2) ~ L^2 / (8 r), is at most this deep [m] (L <= 1 m at r = 50 m,
a disc's sweep sampled at 0.1 s leaves 5 mm), and by its capsule when longer: discs cost a
square root a row, a capsule several."""

_EMPTY_LO, _EMPTY_HI = 1.0, -1.0


@njit(cache=True)
def _capsule_row(ax, ay, bx, by, r, yr):
    """The interval (lo, hi) where the row y = yr meets the segment A-B buffered by r; lo > hi
    when it misses. The capsule is convex: the union of the end discs' and the band's
    intervals is one interval."""
    lo, hi = _EMPTY_LO, _EMPTY_HI
    r2 = r * r
    d = yr - ay
    if d * d <= r2:
        h = math.sqrt(r2 - d * d)
        lo, hi = ax - h, ax + h
    d = yr - by
    if d * d <= r2:
        h = math.sqrt(r2 - d * d)
        if lo > hi:
            lo, hi = bx - h, bx + h
        else:
            lo, hi = min(lo, bx - h), max(hi, bx + h)
    dx, dy = bx - ax, by - ay
    length = math.hypot(dx, dy)
    if length <= 0.0:
        return lo, hi
    ux, uy = dx / length, dy / length
    # the band: 0 <= (P - A).u <= L and |(P - A).n| <= r with n = (-uy, ux), on y = yr
    blo, bhi = -math.inf, math.inf
    ey = yr - ay
    # along: (x - ax) ux + ey uy in [0, L]
    if ux != 0.0:
        t0 = (0.0 - ey * uy) / ux + ax
        t1 = (length - ey * uy) / ux + ax
        blo, bhi = max(blo, min(t0, t1)), min(bhi, max(t0, t1))
    elif not (0.0 <= ey * uy <= length):
        return lo, hi
    # across: -(x - ax) uy + ey ux in [-r, r]
    if uy != 0.0:
        s0 = (ey * ux - r) / uy + ax
        s1 = (ey * ux + r) / uy + ax
        blo, bhi = max(blo, min(s0, s1)), min(bhi, max(s0, s1))
    elif abs(ey * ux) > r:
        return lo, hi
    if blo <= bhi:
        if lo > hi:
            lo, hi = blo, bhi
        else:
            lo, hi = min(lo, blo), max(hi, bhi)
    return lo, hi


@njit(cache=True)
def _row_runs(x, y, r, yr, short, run_lo, run_hi):
    """The sweep's intervals on the row y = yr, sorted and disjoint, into run_lo/run_hi
    (room for len(x) of them); returns how many. A segment no longer than ``short`` counts
    by its end discs alone (the scallop between them is at most ``SCALLOP_M`` deep), a
    longer one by its capsule. Consecutive pieces that meet on the row are chained into one
    run, then the runs are sorted and merged."""
    n = len(x)
    m = 0
    cur_lo, cur_hi = _EMPTY_LO, _EMPTY_HI
    r2 = r * r
    for i in range(n):
        lo, hi = _EMPTY_LO, _EMPTY_HI
        d = yr - y[i]
        if d * d <= r2:
            h = math.sqrt(r2 - d * d)
            lo, hi = x[i] - h, x[i] + h
        if i + 1 < n and (x[i + 1] - x[i]) ** 2 + (y[i + 1] - y[i]) ** 2 > short * short:
            if not (min(y[i], y[i + 1]) - r > yr or max(y[i], y[i + 1]) + r < yr):
                clo, chi = _capsule_row(x[i], y[i], x[i + 1], y[i + 1], r, yr)
                if clo <= chi:
                    if lo > hi:
                        lo, hi = clo, chi
                    else:
                        lo, hi = min(lo, clo), max(hi, chi)
        if lo > hi:
            continue
        if cur_lo <= cur_hi and lo <= cur_hi and hi >= cur_lo:
            cur_lo, cur_hi = min(cur_lo, lo), max(cur_hi, hi)
        else:
            if cur_lo <= cur_hi:
                run_lo[m], run_hi[m] = cur_lo, cur_hi
                m += 1
            cur_lo, cur_hi = lo, hi
    if cur_lo <= cur_hi:
        run_lo[m], run_hi[m] = cur_lo, cur_hi
        m += 1
    if m < 2:
        return m
    for a in range(1, m):  # insertion sort: a row holds a handful of runs
        klo, khi = run_lo[a], run_hi[a]
        b = a - 1
        while b >= 0 and run_lo[b] > klo:
            run_lo[b + 1], run_hi[b + 1] = run_lo[b], run_hi[b]
            b -= 1
        run_lo[b + 1], run_hi[b + 1] = klo, khi
    k = 0
    for a in range(1, m):
        if run_lo[a] <= run_hi[k]:
            run_hi[k] = max(run_hi[k], run_hi[a])
        else:
            k += 1
            run_lo[k], run_hi[k] = run_lo[a], run_hi[a]
    return k + 1


@njit(cache=True)
def _row_span(y, r, y0, c, nrows):
    """The first and last row the sweep can touch, clipped to the rows held."""
    j0 = int(math.floor((y.min() - r - y0) / c - 0.5))
    j1 = int(math.ceil((y.max() + r - y0) / c - 0.5))
    return max(j0, 0), min(j1, nrows - 1)


@njit(cache=True)
def _overlap(run_lo, run_hi, m, lo, hi, cnt):
    """Length of the overlap of two sorted, disjoint interval lists."""
    total = 0.0
    a = 0
    b = 0
    while a < m and b < cnt:
        left = max(run_lo[a], lo[b])
        right = min(run_hi[a], hi[b])
        if right > left:
            total += right - left
        if run_hi[a] < hi[b]:
            a += 1
        else:
            b += 1
    return total


@njit(cache=True)
def _new_area(x, y, r, y0, c, lo, hi, cnt):
    """Area the sweep of (x, y) by r would newly cover [m^2]: the midpoint rule over the rows."""
    nrows = lo.shape[0]
    j0, j1 = _row_span(y, r, y0, c, nrows)
    run_lo = np.empty(len(x))
    run_hi = np.empty(len(x))
    short = math.sqrt(8.0 * r * SCALLOP_M)
    total = 0.0
    for j in range(j0, j1 + 1):
        if cnt[j] == 0:
            continue
        m = _row_runs(x, y, r, y0 + (j + 0.5) * c, short, run_lo, run_hi)
        if m:
            total += _overlap(run_lo, run_hi, m, lo[j], hi[j], cnt[j])
    return total * c


@njit(cache=True)
def _prefix_areas(x, y, r, y0, c, lo, hi, cnt, ends):
    """``_new_area`` of each prefix x[: e + 1], y[: e + 1] for e in ``ends``."""
    out = np.empty(len(ends))
    for k in range(len(ends)):
        e = ends[k] + 1
        out[k] = _new_area(x[:e], y[:e], r, y0, c, lo, hi, cnt)
    return out


@njit(cache=True)
def _subtract(x, y, r, y0, c, lo, hi, cnt):
    """Remove the sweep of (x, y) by r from the rows (each must have room for len(x) more
    intervals); returns the area removed [m^2]."""
    nrows, room = lo.shape
    j0, j1 = _row_span(y, r, y0, c, nrows)
    run_lo = np.empty(len(x))
    run_hi = np.empty(len(x))
    short = math.sqrt(8.0 * r * SCALLOP_M)
    out_lo = np.empty(room)
    out_hi = np.empty(room)
    removed = 0.0
    for j in range(j0, j1 + 1):
        if cnt[j] == 0:
            continue
        m = _row_runs(x, y, r, y0 + (j + 0.5) * c, short, run_lo, run_hi)
        if m == 0:
            continue
        removed += _overlap(run_lo, run_hi, m, lo[j], hi[j], cnt[j])
        k = 0
        a = 0
        for b in range(cnt[j]):  # each uncovered interval less the runs
            left, right = lo[j, b], hi[j, b]
            while a < m and run_hi[a] <= left:
                a += 1
            q = a
            while q < m and run_lo[q] < right:
                if run_lo[q] > left:
                    out_lo[k], out_hi[k] = left, run_lo[q]
                    k += 1
                left = max(left, run_hi[q])
                if left >= right:
                    break
                q += 1
            if left < right:
                out_lo[k], out_hi[k] = left, right
                k += 1
        for b in range(k):
            lo[j, b], hi[j, b] = out_lo[b], out_hi[b]
        cnt[j] = k
    return removed * c


@njit(cache=True)
def _fill(ex0, ey0, ex1, ey1, y0, c, lo, hi, cnt):
    """Fill the rows with where they lie inside the rings' edges (even-odd: valid polygons
    and their holes); edges crossed at y1 <= y < y2, so a vertex on a row counts once."""
    nrows, room = lo.shape
    xs = np.empty(len(ex0))
    for j in range(nrows):
        yr = y0 + (j + 0.5) * c
        m = 0
        for e in range(len(ex0)):
            a, b = ey0[e], ey1[e]
            if (a <= yr < b) or (b <= yr < a):
                xs[m] = ex0[e] + (yr - a) * (ex1[e] - ex0[e]) / (b - a)
                m += 1
        xs_row = np.sort(xs[:m])
        k = 0
        for p in range(0, m - 1, 2):
            if xs_row[p + 1] > xs_row[p] and k < room:
                lo[j, k], hi[j, k] = xs_row[p], xs_row[p + 1]
                k += 1
        cnt[j] = k


class RowCover:
    """A region's uncovered area on rows ``row_m`` apart, and the sweeps of a disc on it."""

    def __init__(self, region, row_m: float = ROW_M) -> None:
        minx, miny, maxx, maxy = region.bounds
        self.row_m = float(row_m)
        self.y0 = float(miny)
        nrows = max(1, int(math.ceil((maxy - miny) / self.row_m)))
        rings = shapely.get_rings(shapely.get_parts(region))
        ex0, ey0, ex1, ey1 = [], [], [], []
        for ring in rings:
            xy = shapely.get_coordinates(ring)
            ex0.append(xy[:-1, 0])
            ey0.append(xy[:-1, 1])
            ex1.append(xy[1:, 0])
            ey1.append(xy[1:, 1])
        ex0, ey0, ex1, ey1 = (np.concatenate(v) for v in (ex0, ey0, ex1, ey1))
        room = len(ex0) // 2 + 16
        self.lo = np.zeros((nrows, room))
        self.hi = np.zeros((nrows, room))
        self.cnt = np.zeros(nrows, dtype=np.int64)
        _fill(ex0, ey0, ex1, ey1, self.y0, self.row_m, self.lo, self.hi, self.cnt)

    @property
    def area_m2(self) -> float:
        """The uncovered area by the midpoint rule over the rows [m^2]."""
        rows = np.arange(self.lo.shape[1]) < self.cnt[:, None]
        return float(np.where(rows, self.hi - self.lo, 0.0).sum() * self.row_m)

    def new_area(self, x_m: np.ndarray, y_m: np.ndarray, radius_m: float) -> float:
        """Area the disc of ``radius_m`` would newly see along the polyline (x, y) [m^2]."""
        x, y = _as_path(x_m, y_m)
        return float(_new_area(x, y, radius_m, self.y0, self.row_m, self.lo, self.hi, self.cnt))

    def prefix_new_areas(
        self, x_m: np.ndarray, y_m: np.ndarray, radius_m: float, ends: np.ndarray
    ) -> np.ndarray:
        """``new_area`` of each prefix of the path that ends at a sample of ``ends`` [m^2]."""
        x, y = _as_path(x_m, y_m)
        ends = np.asarray(ends, dtype=np.int64)
        return _prefix_areas(x, y, radius_m, self.y0, self.row_m, self.lo, self.hi, self.cnt, ends)

    def add(self, x_m: np.ndarray, y_m: np.ndarray, radius_m: float) -> float:
        """Remove what the disc sees along (x, y) from the uncovered rows; the area [m^2]."""
        x, y = _as_path(x_m, y_m)
        need = int(self.cnt.max(initial=0)) + len(x)
        if need > self.lo.shape[1]:  # room for every run the path can leave on a row
            rows, held = self.lo.shape
            room = max(need, 2 * held)
            for name in ("lo", "hi"):
                grown = np.zeros((rows, room))
                grown[:, :held] = getattr(self, name)
                setattr(self, name, grown)
        return float(_subtract(x, y, radius_m, self.y0, self.row_m, self.lo, self.hi, self.cnt))


def _as_path(x_m, y_m) -> tuple[np.ndarray, np.ndarray]:
    return (
        np.ascontiguousarray(x_m, dtype=np.float64),
        np.ascontiguousarray(y_m, dtype=np.float64),
    )


__all__ = ["ROW_M", "RowCover"]
