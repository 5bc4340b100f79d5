"""The wind the aircraft flies in: the wind triangle of a steady wind, and the wind field
an executor samples along a mission (the mean plus, with ``wind=dryden``, the turbulence of
``dryden.py``).

The aircraft flies through the air mass at its airspeed v, heading psi_a (the direction of
its velocity through the air); over the ground it moves at air velocity + wind. Frames as
eq. (1): x north, y east, angles from north towards east; the wind's vertical component is
positive down (NED).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .params import Wind


def ground_speed(
    speed_m_s: float, wind_ne_m_s: tuple[float, float], course_rad: float | np.ndarray
) -> float | np.ndarray:
    """Ground speed along ``course_rad`` of an aircraft flying at airspeed v that crabs to
    hold that course over the ground [m/s]: the wind along the course plus
    sqrt(v^2 - (wind across it)^2). NaN where the crosswind exceeds v (no heading holds it)."""
    wn, we = wind_ne_m_s
    c, s = np.cos(course_rad), np.sin(course_rad)
    along = wn * c + we * s
    across = -wn * s + we * c
    root = speed_m_s * speed_m_s - across * across
    with np.errstate(invalid="ignore"):
        return along + np.where(root >= 0.0, np.sqrt(np.maximum(root, 0.0)), np.nan)


def air_heading(speed_m_s: float, wind_ne_m_s: tuple[float, float], course_rad: float) -> float:
    """The heading through the air [rad] that holds ``course_rad`` over the ground: the
    course less the crab angle asin(crosswind / v) (the crosswind clipped to v)."""
    wn, we = wind_ne_m_s
    across = -wn * math.sin(course_rad) + we * math.cos(course_rad)
    return course_rad - math.asin(max(-1.0, min(1.0, across / speed_m_s)))


def ground_course(
    speed_m_s: float, wind_ne_m_s: tuple[float, float], heading_rad: np.ndarray
) -> np.ndarray:
    """The course over the ground [rad] of an aircraft heading ``heading_rad`` through the air
    at v: the heading plus the drift angle, unwrapped next to the heading. The wind is one
    (north, east) pair, or arrays of them, one per heading (gusts)."""
    wn, we = wind_ne_m_s
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    along = speed_m_s + wn * c + we * s
    across = -wn * s + we * c
    return heading_rad + np.arctan2(across, along)


def path_time_s(
    x_m: np.ndarray, y_m: np.ndarray, speed_m_s: float, wind_ne_m_s: tuple[float, float]
) -> np.ndarray:
    """How long each segment of the ground path (x, y) takes at airspeed v in a steady wind,
    crabbing along it [s] (length over :func:`ground_speed` along the segment)."""
    dx, dy = np.diff(x_m), np.diff(y_m)
    ds = np.hypot(dx, dy)
    if wind_ne_m_s == (0.0, 0.0):
        return ds / speed_m_s
    g = ground_speed(speed_m_s, wind_ne_m_s, np.arctan2(dy, dx))
    return ds / g


def ground_turn_radius_m(speed_m_s: float, wind_m_s: float, rate_rad_s: float) -> float:
    """The tightest ground circle a turn at ``rate_rad_s`` through the air can follow all the
    way round in a steady wind [m]: (v + w)^2 / (v rate). Following a ground curve of
    curvature k takes the air turn rate k g^2 / sqrt(v^2 - w_across^2) (``air_turn_rate``),
    largest with the wind behind (g = v + w); v / rate in calm air."""
    if wind_m_s == 0.0:
        return speed_m_s / rate_rad_s
    return (speed_m_s + wind_m_s) ** 2 / (speed_m_s * rate_rad_s)


def air_turn_rate(
    curvature_per_m: float, speed_m_s: float, wind_ne_m_s: tuple[float, float], course_rad: float
) -> float:
    """The turn rate through the air [rad/s] that follows a ground curve of curvature
    ``curvature_per_m`` [1/m] on course ``course_rad`` in a steady wind: the course turns at
    k g, and the crab angle asin(w_across / v) changes with it, so the heading through the air
    turns at k g^2 / sqrt(v^2 - w_across^2) (k v in calm air)."""
    wn, we = wind_ne_m_s
    across = -wn * math.sin(course_rad) + we * math.cos(course_rad)
    g = float(ground_speed(speed_m_s, wind_ne_m_s, course_rad))
    return curvature_per_m * g * g / math.sqrt(max(speed_m_s**2 - across**2, 1e-9))


@dataclass
class WindField:
    """The wind along one mission, in time [m/s] (north, east, down): the mean wind, plus
    the seeded Dryden realisation with ``wind=dryden`` (``dryden.DrydenTurbulence``, its
    longitudinal gust along the wind's direction, towards ``from_deg`` + 180, even when the
    mean is 0), sampled at its own interval and interpolated linearly in time between
    samples.

    Built once per mission (``WindField.build``) and handed to the executor; the planners
    know only the mean (``Wind.mean_ne_m_s``).
    """

    mean_ne_m_s: tuple[float, float] = (0.0, 0.0)
    turbulence: object | None = None  # dryden.DrydenTurbulence
    axis_rad: float = 0.0  # direction of the gusts' longitudinal axis, from north
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def build(cls, wind: Wind, speed_m_s: float, altitude_m: float) -> WindField:
        """The mission's wind field: calm, the steady mean, or the mean with turbulence at
        ``altitude_m``, frozen in the air mass the aircraft crosses at ``speed_m_s``."""
        mean = wind.mean_ne_m_s
        if wind.kind != "dryden":
            return cls(mean)
        from .dryden import DrydenTurbulence

        gusts = DrydenTurbulence.at_altitude(
            altitude_m, wind.intensity, speed_m_s, dt_s=TURBULENCE_DT_S, seed=wind.seed
        )
        axis = math.radians(wind.from_deg) + math.pi  # where the wind blows, even at 0 m/s
        return cls(mean, gusts, axis)

    @property
    def calm(self) -> bool:
        """No wind at any time (the calm paper setting: executors skip the wind entirely)."""
        return self.turbulence is None and self.mean_ne_m_s == (0.0, 0.0)

    def at(self, t_s: np.ndarray) -> np.ndarray:
        """The wind at the times ``t_s`` since take-off, (len(t_s), 3) NED [m/s]."""
        t = np.asarray(t_s, dtype=float)
        out = np.zeros((t.size, 3))
        out[:, 0], out[:, 1] = self.mean_ne_m_s
        if self.turbulence is None or not t.size:
            return out
        dt = self.turbulence.dt_s
        k = t / dt
        n = int(math.ceil(float(k.max()))) + 2
        gusts = self._series(n)
        i = np.clip(np.floor(k).astype(int), 0, n - 2)
        f = (k - i)[:, None]
        g = gusts[i] * (1.0 - f) + gusts[i + 1] * f  # (along, across, down)
        c, s = math.cos(self.axis_rad), math.sin(self.axis_rad)
        out[:, 0] += g[:, 0] * c - g[:, 1] * s
        out[:, 1] += g[:, 0] * s + g[:, 1] * c
        out[:, 2] += g[:, 2]
        return out

    def _series(self, n: int) -> np.ndarray:
        have = self._cache.get("series")
        if have is None or len(have) < n:
            # grow in whole minutes of samples so a mission asks the generator a few times
            chunk = int(60.0 / self.turbulence.dt_s)
            have = self.turbulence.series(int(math.ceil(n / chunk)) * chunk)
            self._cache["series"] = have
        return have


TURBULENCE_DT_S = 0.01
"""Interval of the turbulence's samples [s]: the 6-DOF's integration step, so each RK4 step
sees the realisation's own samples at its ends."""


__all__ = [
    "TURBULENCE_DT_S",
    "WindField",
    "air_heading",
    "air_turn_rate",
    "ground_turn_radius_m",
    "ground_course",
    "ground_speed",
    "path_time_s",
]
