"""Dubins paths: shortest paths of bounded curvature between two poses (Dubins 1957).

The six words LSL, RSR, LSR, RSL, RLR, LRL in the closed form of Shkel & Lumelsky (2001).
Poses follow eq. (1): psi from the x axis towards the y axis; "L" turns with positive
omega (towards +y), "R" with negative omega. A path is a tuple of segments (kind, length
[m]); ``sample`` turns it into poses, ``turn_rates`` into the commands the vehicle flies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TWO_PI = 2.0 * math.pi


def _mod(a: float) -> float:
    return a % TWO_PI


@dataclass(frozen=True)
class Segment:
    """One piece of a path: "L" (left arc), "R" (right arc) or "S" (straight), length [m]."""

    kind: str
    length_m: float


@dataclass(frozen=True)
class DubinsPath:
    """A Dubins path from ``start`` with turn radius ``radius_m``."""

    start: tuple[float, float, float]
    radius_m: float
    segments: tuple[Segment, ...]

    @property
    def length_m(self) -> float:
        return float(sum(s.length_m for s in self.segments))

    @property
    def word(self) -> str:
        return "".join(s.kind for s in self.segments)


def _words(alpha: float, beta: float, d: float):
    """(word, t, p, q) in normalised units for every feasible word."""
    sa, sb, ca, cb = math.sin(alpha), math.sin(beta), math.cos(alpha), math.cos(beta)
    cab = math.cos(alpha - beta)
    out = []
    p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb)
    if p2 >= 0:
        tmp = math.atan2(cb - ca, d + sa - sb)
        out.append(("LSL", _mod(-alpha + tmp), math.sqrt(p2), _mod(beta - tmp)))
    p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa)
    if p2 >= 0:
        tmp = math.atan2(ca - cb, d - sa + sb)
        out.append(("RSR", _mod(alpha - tmp), math.sqrt(p2), _mod(-beta + tmp)))
    p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        out.append(("LSR", _mod(-alpha + tmp), p, _mod(-_mod(beta) + tmp)))
    p2 = d * d - 2 + 2 * cab - 2 * d * (sa + sb)
    if p2 >= 0:
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        out.append(("RSL", _mod(alpha - tmp), p, _mod(beta - tmp)))
    tmp = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8
    if abs(tmp) <= 1:
        p = _mod(TWO_PI - math.acos(tmp))
        t = _mod(alpha - math.atan2(ca - cb, d - sa + sb) + p / 2)
        out.append(("RLR", t, p, _mod(alpha - beta - t + p)))
    tmp = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8
    if abs(tmp) <= 1:
        p = _mod(TWO_PI - math.acos(tmp))
        t = _mod(-alpha - math.atan2(ca - cb, d + sa - sb) + p / 2)
        out.append(("LRL", t, p, _mod(_mod(beta) - alpha - t + p)))
    return out


def _scaled(start, goal, radius_m: float):
    """(word, segment lengths [m]) of every feasible word, in ``_words``' order."""
    x0, y0, th0 = start
    x1, y1, th1 = goal
    dx, dy = (x1 - x0) / radius_m, (y1 - y0) / radius_m
    d = math.hypot(dx, dy)
    theta = math.atan2(dy, dx) if d > 0 else 0.0
    alpha, beta = _mod(th0 - theta), _mod(th1 - theta)
    return [
        (word, (t * radius_m, p * radius_m, q * radius_m))
        for word, t, p, q in _words(alpha, beta, d)
    ]


def all_paths(start, goal, radius_m: float) -> list[DubinsPath]:
    """Every feasible Dubins path from pose ``start`` to pose ``goal``, shortest first."""
    x0, y0, th0 = start
    paths = [
        DubinsPath((x0, y0, th0), radius_m, tuple(map(Segment, word, lengths)))
        for word, lengths in _scaled(start, goal, radius_m)
    ]
    return sorted(paths, key=lambda p: p.length_m)


def shortest(start, goal, radius_m: float) -> DubinsPath:
    """The shortest Dubins path from ``start`` to ``goal`` with turn radius ``radius_m``."""
    return all_paths(start, goal, radius_m)[0]


def shortest_segments(start, goal, radius_m: float) -> tuple[str, tuple[float, float, float]]:
    """``shortest``'s word and segment lengths [m], without building the path (for pricing
    many candidate paths)."""
    return min(_scaled(start, goal, radius_m), key=lambda wl: sum(wl[1]))


def shortest_lengths(starts: np.ndarray, goals: np.ndarray, radius_m: float):
    """``shortest_segments`` of many pose pairs at once ((n, 3) each): the shortest word's
    turning and straight lengths [m], (n,) each, by the same closed forms (the first of
    equally short words in ``_words``' order, as there)."""
    starts, goals = np.atleast_2d(starts).astype(float), np.atleast_2d(goals).astype(float)
    dx, dy = (goals[:, 0] - starts[:, 0]) / radius_m, (goals[:, 1] - starts[:, 1]) / radius_m
    d = np.hypot(dx, dy)
    theta = np.where(d > 0, np.arctan2(dy, dx), 0.0)
    alpha, beta = np.mod(starts[:, 2] - theta, TWO_PI), np.mod(goals[:, 2] - theta, TWO_PI)
    sa, sb, ca, cb = np.sin(alpha), np.sin(beta), np.cos(alpha), np.cos(beta)
    cab = np.cos(alpha - beta)
    inf = np.full_like(d, np.inf)
    turn, straight = [], []  # per word: its turning and straight lengths (normalised)
    with np.errstate(invalid="ignore"):
        p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb)  # LSL
        tmp = np.arctan2(cb - ca, d + sa - sb)
        turn.append(np.mod(-alpha + tmp, TWO_PI) + np.mod(beta - tmp, TWO_PI))
        straight.append(np.where(p2 >= 0, np.sqrt(p2), inf))
        p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa)  # RSR
        tmp = np.arctan2(ca - cb, d - sa + sb)
        turn.append(np.mod(alpha - tmp, TWO_PI) + np.mod(-beta + tmp, TWO_PI))
        straight.append(np.where(p2 >= 0, np.sqrt(p2), inf))
        p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb)  # LSR
        p = np.sqrt(np.maximum(p2, 0.0))
        tmp = np.arctan2(-ca - cb, d + sa + sb) - np.arctan2(-2.0, p)
        turn.append(np.mod(-alpha + tmp, TWO_PI) + np.mod(-np.mod(beta, TWO_PI) + tmp, TWO_PI))
        straight.append(np.where(p2 >= 0, p, inf))
        p2 = d * d - 2 + 2 * cab - 2 * d * (sa + sb)  # RSL
        p = np.sqrt(np.maximum(p2, 0.0))
        tmp = np.arctan2(ca + cb, d - sa - sb) - np.arctan2(2.0, p)
        turn.append(np.mod(alpha - tmp, TWO_PI) + np.mod(beta - tmp, TWO_PI))
        straight.append(np.where(p2 >= 0, p, inf))
        tmp = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8  # RLR
        p = np.mod(TWO_PI - np.arccos(np.clip(tmp, -1, 1)), TWO_PI)
        t = np.mod(alpha - np.arctan2(ca - cb, d - sa + sb) + p / 2, TWO_PI)
        turn.append(np.where(np.abs(tmp) <= 1, t + p + np.mod(alpha - beta - t + p, TWO_PI), inf))
        straight.append(np.zeros_like(d))
        tmp = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8  # LRL
        p = np.mod(TWO_PI - np.arccos(np.clip(tmp, -1, 1)), TWO_PI)
        t = np.mod(-alpha - np.arctan2(ca - cb, d + sa - sb) + p / 2, TWO_PI)
        turn.append(
            np.where(
                np.abs(tmp) <= 1, t + p + np.mod(np.mod(beta, TWO_PI) - alpha - t + p, TWO_PI), inf
            )
        )
        straight.append(np.zeros_like(d))
    turn, straight = np.array(turn), np.array(straight)
    best = np.argmin(turn + straight, axis=0)  # the first of equal minima
    k = np.arange(len(d))
    return turn[best, k] * radius_m, straight[best, k] * radius_m


def advance(pose, kind: str, s: np.ndarray | float, radius_m: float):
    """Poses after arc length ``s`` along one segment from ``pose``."""
    x, y, th = pose
    s = np.asarray(s, dtype=float)
    if kind == "S":
        return x + s * math.cos(th), y + s * math.sin(th), np.full_like(s, th)
    sign = 1.0 if kind == "L" else -1.0
    th1 = th + sign * s / radius_m
    return (
        x + sign * radius_m * (np.sin(th1) - math.sin(th)),
        y - sign * radius_m * (np.cos(th1) - math.cos(th)),
        th1,
    )


def sample(path_or_segments, start=None, radius_m=None, step_m: float = 1.0):
    """Poses every ``step_m`` along a path (its end included): arrays x, y, psi."""
    if isinstance(path_or_segments, DubinsPath):
        start, radius_m, segs = (
            path_or_segments.start,
            path_or_segments.radius_m,
            path_or_segments.segments,
        )
    else:
        segs = path_or_segments
    xs, ys, ps = [np.array([start[0]])], [np.array([start[1]])], [np.array([start[2]])]
    pose = start
    for seg in segs:
        if seg.length_m <= 0:
            continue
        n = max(1, int(math.ceil(seg.length_m / step_m)))
        s = np.linspace(seg.length_m / n, seg.length_m, n)
        x, y, p = advance(pose, seg.kind, s, radius_m)
        xs.append(x)
        ys.append(y)
        ps.append(p)
        pose = (float(x[-1]), float(y[-1]), float(p[-1]))
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(ps)


def end_pose(segments, start, radius_m: float) -> tuple[float, float, float]:
    """The pose at the end of a sequence of segments."""
    pose = start
    for seg in segments:
        x, y, p = advance(pose, seg.kind, seg.length_m, radius_m)
        pose = (float(x), float(y), float(p))
    return pose


def to_point(pose, point, radius_m: float) -> DubinsPath | None:
    """The shortest bounded-curvature path from ``pose`` to a point, any arrival heading: a
    turn towards it, then straight (CS; Dubins 1957, free final heading); None if the point
    lies inside both turning circles (close beside the vehicle), where no CS path exists."""
    paths = to_point_paths(pose, point, radius_m)
    return paths[0] if paths else None


def to_point_paths(pose, point, radius_m: float) -> list[DubinsPath]:
    """``to_point``'s candidates, shortest first: the left turn then straight and the right
    turn then straight, each where the point lies outside its turning circle."""
    x, y, psi = pose
    px, py = point
    s, c = math.sin(psi), math.cos(psi)
    paths = []
    for sign, kind in ((1.0, "L"), (-1.0, "R")):  # left (omega > 0, towards +y), right
        cx, cy = x - sign * radius_m * s, y + sign * radius_m * c
        d = math.hypot(px - cx, py - cy)
        if d < radius_m:
            continue
        a0 = math.atan2(y - cy, x - cx)
        at = math.atan2(py - cy, px - cx) - sign * math.acos(radius_m / d)
        arc = ((at - a0) * sign) % TWO_PI
        if arc > TWO_PI - 1e-9:  # a point dead ahead: no turn, not a full circle
            arc = 0.0
        paths.append(
            DubinsPath(
                (x, y, psi),
                radius_m,
                (
                    Segment(kind, radius_m * arc),
                    Segment("S", math.sqrt(d * d - radius_m * radius_m)),
                ),
            )
        )
    return sorted(paths, key=lambda p: p.length_m)  # stable: the left turn first on a tie


def to_point_length(pose, point, radius_m: float) -> float:
    """Length of ``to_point``'s path: a turn towards the point, then straight [m].

    If the point lies inside both turning circles (close beside the vehicle), a CS path
    does not exist; a full circle plus the distance is returned as a safe upper bound.
    """
    path = to_point(pose, point, radius_m)
    if path is None:
        return TWO_PI * radius_m + math.hypot(point[0] - pose[0], point[1] - pose[1])
    return path.length_m
